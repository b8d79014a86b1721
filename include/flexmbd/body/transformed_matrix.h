#pragma once

#include <memory>

#include <Epetra_CrsMatrix.h>

namespace flexmbd
{
  /**
   * T^T K T by EpetraExt's products, in a pattern of its own: the tangent of couplings
   * condensed on a body's coordinates through its kinematics T (deal.II 9.4's mmult wrote past
   * its allocation on two ranks for a matrix with empty rows). Collective.
   */
  std::unique_ptr<Epetra_CrsMatrix>
  transformed_matrix(const Epetra_CrsMatrix &T, const Epetra_CrsMatrix &K);
} // namespace flexmbd
