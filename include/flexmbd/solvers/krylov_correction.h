#pragma once

#include <functional>

namespace flexmbd
{
  /**
   * One inexact Newton correction J du = -R by GMRES (deal.II's SolverGMRES, right
   * preconditioned so that its residual is the true one), with
   * - J, the current tangent, applied matrix-free as the directional derivative of the
   *   residual itself: J w = (R(u + h w) - R(u)) / h. It is the exact derivative of what
   *   Newton drives to zero (inertia, damping, cells, joints, follower loads alike) up to the
   *   difference's error, about sqrt(eps) relative, far below the tolerances GMRES is asked
   *   for;
   * - the kept factorization of an earlier tangent as the preconditioner, so that GMRES needs
   *   one iteration where that tangent is the current one and a few more as it ages.
   * h = sqrt(eps) (1 + rms(u)) / rms(w): each entry moves by about sqrt(eps) of the state's
   * size (doc/theory.md, Sec. 4.3).
   */
  template <typename VectorType>
  class KrylovCorrection
  {
  public:
    struct Problem
    {
      /** The residual at u + @p offset, the iterate u left as it is (a scratch evaluation). */
      std::function<void(const VectorType &offset, VectorType &residual)> trial_residual;
      /** z = P^-1 v with the kept factorization (v and z zero at prescribed DoFs). */
      std::function<void(VectorType &z, const VectorType &v)> precondition;
      /** |u|, the iterate's l2 norm, for the difference step. */
      std::function<double()> iterate_norm;
    };

    struct Result
    {
      bool         converged  = false;
      unsigned int iterations = 0;
      double       seconds    = 0.0;
    };

    /**
     * du with |J du + R| <= @p tolerance |R| in at most @p max_iterations iterations (one
     * Krylov basis, no restart). Not converged: du is the last iterate, for information.
     */
    static Result
    solve(const Problem    &problem,
          const VectorType &residual,
          VectorType       &du,
          double            tolerance,
          unsigned int      max_iterations);
  };
} // namespace flexmbd
