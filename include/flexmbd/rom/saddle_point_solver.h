#pragma once

#include <deal.II/lac/sparse_direct.h>
#include <deal.II/lac/sparse_matrix.h>
#include <deal.II/lac/sparsity_pattern.h>
#include <deal.II/lac/vector.h>

#include <flexmbd/rom/interface_coordinates.h>

#include <vector>

namespace flexmbd
{
  using dealii::Vector;

  /**
   * Solves [A C^T; C 0] [x; mu] = [f; g] by one UMFPACK factorization: A an n x n sparse
   * matrix, C the rows of linear constraints C x = g (interface coordinates), mu their
   * multipliers. DoFs marked excluded (other bodies, prescribed) are removed: their rows and
   * columns of A are replaced by a scaled identity and their entries of x are zero.
   */
  class SaddlePointSolver
  {
  public:
    /** The structure that is factorized. */
    enum class Pattern
    {
      /** A's whole pattern, the excluded rows' and columns' zeros too. */
      whole,
      /** The entries between DoFs that are not excluded (and the excluded diagonal): the same
       *  system, and for a body of a multibody model, whose other bodies are excluded, a
       *  factorization and solves that cost about a third (three bodies). */
      free_dofs
    };

    SaddlePointSolver(const dealii::SparseMatrix<double> &A,
                      const std::vector<SparseRow>       &constraints,
                      const std::vector<bool>            &excluded,
                      Pattern                             pattern = Pattern::whole);

    /** x (size n) and, if given, mu (one per constraint) for right-hand sides f and g. */
    void
    solve(const Vector<double> &f,
          const Vector<double> &g,
          Vector<double>       &x,
          Vector<double>       *mu = nullptr) const;

    /** x = the constrained inverse applied to f (g = 0): what shift-invert eigensolvers call. */
    void
    vmult(Vector<double> &x, const Vector<double> &f) const;

  private:
    unsigned int                 n, n_constraints;
    double                       scale = 1.0; ///< of the constraint rows
    std::vector<bool>            excluded;
    dealii::SparsityPattern      pattern;
    dealii::SparseMatrix<double> matrix;
    dealii::SparseDirectUMFPACK  factorization;
  };
} // namespace flexmbd
