#pragma once

#include <deal.II/lac/la_parallel_vector.h>
#include <deal.II/lac/solver_control.h>
#include <deal.II/lac/sparse_direct.h>
#include <deal.II/lac/sparse_matrix.h>
#include <deal.II/lac/trilinos_precondition.h>
#include <deal.II/lac/trilinos_solver.h>
#include <deal.II/lac/trilinos_sparse_matrix.h>
#include <deal.II/lac/vector.h>

#include <memory>
#include <string>

namespace flexmbd
{
  /**
   * Solves with the system tangent: a sparse direct factorization (Trilinos' KLU through
   * Amesos, default; MUMPS through Amesos; or UMFPACK through deal.II) or CG preconditioned by
   * Trilinos ML AMG. factorize() once per tangent, then solve() as often as needed with the kept
   * factors.
   */
  class LinearSolver
  {
  public:
    struct Parameters
    {
      std::string  type               = "KLU"; ///< KLU | MUMPS | UMFPACK | CG+AMG
      double       relative_tolerance = 1e-10; ///< for CG+AMG
      unsigned int max_iterations     = 5000;  ///< for CG+AMG
    };

    explicit LinearSolver(const Parameters &parameters);

    /** Factorize (direct) or build the preconditioner (CG+AMG) for @p matrix. */
    void
    factorize(const dealii::SparseMatrix<double> &matrix);

    /** x = A^-1 b with the matrix last factorized. */
    void
    solve(dealii::Vector<double> &x, const dealii::Vector<double> &b);

    unsigned int
    n_factorizations() const
    {
      return factorization_count;
    }
    /** CG iterations of the last solve (0 for the direct solvers). */
    unsigned int
    last_iterations() const
    {
      return iterations;
    }

  private:
    void
                                           factorize_matrix(const dealii::SparseMatrix<double> &A);
    Parameters                             parameters;
    const dealii::SparseMatrix<double>    *matrix = nullptr;
    dealii::SparseDirectUMFPACK            umfpack;
    dealii::TrilinosWrappers::SparseMatrix trilinos_matrix;
    std::unique_ptr<dealii::TrilinosWrappers::PreconditionAMG> amg;
    dealii::SolverControl                                      direct_control;
    std::unique_ptr<dealii::TrilinosWrappers::SolverDirect> amesos; ///< KLU or MUMPS, factors kept
    dealii::LinearAlgebra::distributed::Vector<double>      amesos_x, amesos_b;
    unsigned int                                            factorization_count = 0;
    unsigned int                                            iterations          = 0;
  };
} // namespace flexmbd
