#pragma once

#include <deal.II/lac/sparse_matrix.h>
#include <deal.II/lac/sparsity_pattern.h>
#include <deal.II/lac/trilinos_sparse_matrix.h>

namespace flexmbd
{
  /**
   * A deal.II copy of a Trilinos matrix that lives on one rank, for the parts that work on
   * serial matrices (UMFPACK, the eigen- and Craig–Bampton solves of the reductions). The
   * structure is copied once, the values on every update().
   */
  class SerialMatrix
  {
  public:
    explicit SerialMatrix(const dealii::TrilinosWrappers::SparseMatrix &source);

    /** Copy @p source's values (same structure as at construction). */
    void
    update(const dealii::TrilinosWrappers::SparseMatrix &source);

    const dealii::SparseMatrix<double> &
    matrix() const
    {
      return copy;
    }

  private:
    dealii::SparsityPattern      pattern;
    dealii::SparseMatrix<double> copy;
  };
} // namespace flexmbd
