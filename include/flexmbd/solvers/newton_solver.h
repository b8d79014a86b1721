#pragma once

#include <deal.II/lac/vector.h>

#include <flexmbd/base/field_vector.h>
#include <flexmbd/solvers/krylov_correction.h>
#include <flexmbd/solvers/tangent_renewal.h>

#include <functional>
#include <ostream>

namespace flexmbd
{
  /**
   * Full Newton–Raphson for R(u) = 0 with the tests Abaqus uses: the residual, normalized by a
   * force scale the caller supplies, and the correction, normalized by the size of the
   * increment (doc/theory.md, Sec. 4). Both must pass; a residual or a correction at
   * round-off level alone also counts as converged.
   */
  class NewtonSolver
  {
  public:
    struct Parameters
    {
      double       residual_tolerance   = 1e-6; ///< |R| / force scale
      double       correction_tolerance = 1e-6; ///< |du| / |increment|
      unsigned int max_iterations       = 15;
      bool         verbose              = false; ///< print the iteration table
      /** true: a new tangent every iteration (full Newton). false: keep the factorized tangent,
       *  also across increments, while the residual contracts by at least
       *  contraction_for_reuse per iteration; refresh it when it does not (modified Newton). */
      bool   full_newton           = true;
      double contraction_for_reuse = 0.25;
      /** With full_newton false: Krylov-accelerated modified Newton. Each correction after
       *  the first at a kept factorization is solved by GMRES on the current tangent
       *  (KrylovCorrection), preconditioned by that factorization; a problem's
       *  TangentRenewal decides by cost when to renew it. */
      bool krylov = false;
      /** GMRES's relative tolerance (the forcing term) is
       *  krylov_forcing * residual_tolerance / |R|/scale, within [1e-6, 0.1]: tight while the
       *  residual is far from converged. Where it would be 0.1 (the residual converged, the
       *  correction still to be checked) the kept factorization's correction is taken as it
       *  is, without GMRES. */
      double       krylov_forcing        = 0.5;
      unsigned int krylov_max_iterations = 20; ///< beyond: renew the factorization here
      /** A renewal's cost in Krylov iterations for TangentRenewal; 0: measured in the run. */
      double krylov_renewal_cost = 0.0;
      /** Krylov: the kept factorization preconditions with each body's nodal vectors turned
       *  by the body's rotation since it was formed (z = Q K_0^-1 Q^T r, doc/theory.md
       *  Sec. 4.4); false: as it was formed (z = K_0^-1 r). Read by the problem's owner (the
       *  integrator), which applies the preconditioner. */
      bool krylov_corotated = true;
    };

    /** What a caller's own convergence test decides after a residual evaluation. */
    enum class Verdict
    {
      converged,
      iterate,
      failed
    };

    /** What the caller provides for one solve, over the caller's vector type (a serial
     *  dealii::Vector for the multibody solver, a distributed FieldVector for the FE model). */
    template <typename VectorType>
    struct ProblemOver
    {
      /** Evaluate the residual at the current iterate (and assemble the tangent if asked);
       *  return the force scale the residual is measured against. */
      std::function<double(VectorType &residual, bool assemble_tangent)> residual;
      /** du = -K^-1 R with the tangent assembled by the last residual call. */
      std::function<void(VectorType &du, const VectorType &residual)> solve;
      /** u += du and whatever depends on it. */
      std::function<void(const VectorType &du)> update;
      /** Size of the current increment, to normalize corrections. */
      std::function<double()> increment_norm;
      /** Corrections to make before convergence may be declared (1: a prescribed jump). */
      unsigned int min_iterations = 0;
      /**
       * Optional: the caller's convergence test in place of the normalized residual and
       * correction tests (an integrator with its own, such as the multibody HHT's error
       * estimate). Called after each residual evaluation with the iteration number, the
       * residual and the last correction (zero at iteration 0).
       */
      std::function<
          Verdict(unsigned int iteration, const VectorType &residual, const VectorType &correction)>
          test;
      /** Modified Newton: renew a kept tangent when the residual contracts poorly. false: keep
       *  it for the whole solve (the caller renews it between solves). */
      bool renew_kept_tangent = true;

      /** Krylov acceleration (Parameters::krylov): the scratch residual, the kept
       *  factorization as preconditioner and |u| (KrylovCorrection), and the renewal rule
       *  that lasts over the solves. Without a renewal the corrections are direct. */
      typename KrylovCorrection<VectorType>::Problem krylov;
      TangentRenewal                                *renewal = nullptr;
      /** The first correction moves prescribed DoFs (solve() puts the jump in): direct. */
      bool prescribed_first_correction = false;
    };
    using Problem      = ProblemOver<dealii::Vector<double>>;
    using FieldProblem = ProblemOver<FieldVector>;

    struct Result
    {
      bool         converged         = false;
      unsigned int iterations        = 0;
      unsigned int tangents          = 0;   ///< tangents assembled
      unsigned int krylov_iterations = 0;   ///< GMRES iterations of the Krylov corrections
      double       residual          = 0.0; ///< last normalized residual
    };

    NewtonSolver(const Parameters &parameters, std::ostream &out);

    /**
     * @param layout       a vector of the problem's size and parallel layout (values unused)
     * @param have_tangent whether a factorized tangent valid for this problem's coefficients
     *                     already exists (modified Newton may start from it)
     */
    template <typename VectorType>
    Result
    solve(const ProblemOver<VectorType> &problem,
          const VectorType              &layout,
          bool                           have_tangent = false) const;

  private:
    Parameters    parameters;
    std::ostream &out;
  };
} // namespace flexmbd
