#pragma once

#include <deal.II/lac/full_matrix.h>

#include <vector>

namespace flexmbd
{
  /**
   * The flexible modes of a Craig–Bampton body in a frame attached to one of its interfaces
   * (doc/theory.md Sec. 10, "Attached frame"): the body clamped at that interface. Over the
   * reduced matrices M^, K^ of T = [Psi Phi], the interface's six constraint modes are left
   * out; the other columns (the other interfaces' constraint modes and the fixed-interface
   * modes) all have the attached interface's coordinates at 0, so every field they span leaves
   * that face's mean point and mean rotation where the frame puts them. Their
   * orthonormalization K^_a q = lambda M^_a q, q^T M^_a q = 1 (LAPACK dsygv) has no rigid mode:
   * the six coordinates held at 0 remove them (K^_a is positive definite).
   */
  class AttachedFrameModes
  {
  public:
    /** From M^ and K^ over T (b + N square) and the index of the frame's interface. */
    AttachedFrameModes(const dealii::FullMatrix<double> &reduced_mass,
                       const dealii::FullMatrix<double> &reduced_stiffness,
                       unsigned int                      frame_interface);

    /** b + N - 6. */
    unsigned int
    n_modes() const
    {
      return lambda.size();
    }
    /** The modes' coordinates in T: (b + N) x n, rows of the frame interface's constraint
     *  modes zero, q_k^T M^ q_l = delta_kl. */
    const dealii::FullMatrix<double> &
    transformation() const
    {
      return Q;
    }
    /** Their eigenvalues lambda_k = omega_k^2 (1/s^2), ascending. */
    const std::vector<double> &
    eigenvalues() const
    {
      return lambda;
    }
    /** Their frequencies (Hz). */
    std::vector<double>
    frequencies() const;

  private:
    dealii::FullMatrix<double> Q;
    std::vector<double>        lambda;
  };
} // namespace flexmbd
