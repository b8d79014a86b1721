#pragma once

#include <deal.II/lac/full_matrix.h>

#include <vector>

namespace flexmbd
{
  /**
   * The orthonormalization of a reduced basis (doc/theory.md Sec. 9): K q = lambda M q for
   * symmetric @p K and @p M (LAPACK dsygv), q^T M q = 1. The eigenvalues in increasing order
   * go to @p lambda, their eigenvectors, in that order, to the columns of @p Q.
   */
  void
  orthonormal_modes(const dealii::FullMatrix<double> &K,
                    const dealii::FullMatrix<double> &M,
                    std::vector<double>              &lambda,
                    dealii::FullMatrix<double>       &Q);
} // namespace flexmbd
