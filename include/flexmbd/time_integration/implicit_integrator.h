#pragma once

#include <flexmbd/solvers/newton_solver.h>
#include <flexmbd/time_integration/integration_state.h>
#include <flexmbd/time_integration/second_order_system.h>

#include <memory>
#include <ostream>
#include <string>

namespace flexmbd
{
  class Checkpoint;

  /**
   * Implicit direct integration of a SecondOrderSystem: HHT-alpha in Abaqus' convention
   * (alpha in [-1/3, 0], beta = (1 - alpha)^2 / 4, gamma = 1/2 - alpha), Newmark with free
   * (beta, gamma), and static load stepping (doc/theory.md, Sec. 5):
   *
   *   M a_{n+1} + (1 + alpha) (f_{n+1} - f_ext,{n+1}) - alpha (f_n - f_ext,n) = 0,
   *   f = f_int + f_d,
   *
   * with Newton on u_{n+1}. Also the local error estimate e = dt^2 |beta - 1/6| |a_{n+1} - a_n|
   * that automatic incrementation uses, and the energy account (external work and damping
   * dissipation by the trapezoidal rule over each increment).
   */
  class ImplicitIntegrator
  {
  public:
    enum class Scheme
    {
      hht,           ///< HHT-alpha
      newmark,       ///< Newmark with free (beta, gamma)
      static_loading ///< static load stepping (no inertia, no damping)
    };

    struct Parameters
    {
      Scheme scheme          = Scheme::hht;
      double alpha           = -0.05; ///< HHT only
      double spectral_radius = -1.0;  ///< HHT: if in [0.5, 1], sets alpha = (rho-1)/(rho+1)
      double beta            = 0.25;  ///< Newmark only
      double gamma           = 0.5;   ///< Newmark only
    };

    using State    = IntegrationState;
    using Energies = EnergyAccount;

    struct StepResult
    {
      bool         converged  = false; ///< Newton converged
      bool         accepted   = false; ///< converged and within the error tolerance
      unsigned int iterations = 0;
      double       error      = 0.0; ///< local displacement error estimate, max norm
      std::string  non_finite;       ///< the guard: what in the new state is not finite
    };

    ImplicitIntegrator(const Parameters               &parameters,
                       const NewtonSolver::Parameters &newton,
                       SecondOrderSystem              &system,
                       std::ostream                   &out);

    /** Consistent initial acceleration a_0 = M^-1 (f_ext - f) and the initial energies. */
    void
    initialize(State &state);

    /**
     * Advance @p state by @p dt. The step is accepted when Newton converges and the local
     * error estimate is at most @p error_tolerance; otherwise @p state is left as it was.
     */
    StepResult
    step(State &state, double dt, double error_tolerance);

    const Energies &
    energies() const
    {
      return energy;
    }

    /** @p state and the integrator's history (forces and reactions of the last accepted state,
     *  the energies, where the system's kept tangent was formed). */
    void
    save(Checkpoint &checkpoint, const State &state) const;
    /** After initialize(): take them back, and form the kept tangent again where it was. */
    void
    load(const Checkpoint &checkpoint, State &state);

    double
    alpha() const
    {
      return alpha_hht;
    }
    double
    beta() const
    {
      return beta_nm;
    }
    double
    gamma() const
    {
      return gamma_nm;
    }
    bool
    is_static() const
    {
      return static_analysis;
    }
    /** Krylov-accelerated modified Newton's renewals and iterations (nullptr without). */
    const TangentRenewal *
    tangent_renewal() const
    {
      return renewal.get();
    }
    /** One line with the scheme and its derived constants. */
    std::string
    describe() const;

  private:
    /** The tangent's coefficients (c_M, c_C, c_K) of an increment @p dt (static: K only). */
    TangentCoefficients
    tangent_coefficients(double dt) const;
    /** Whether the factorized tangent serves for @p coefficients (the same to round-off). */
    bool
    keeps_tangent(const TangentCoefficients &coefficients) const;
    /** Take the converged (u, v, a) at @p t_new as the state, with the energy account over
     *  the increment (trapezoidal rule, theory Eq. 20) and the forces for the next one. */
    void
    accept(State              &state,
           double              t_new,
           const FieldVector  &u,
           const FieldVector  &v,
           const FieldVector  &a,
           const SystemForces &forces);
    double
    kinetic_energy(const FieldVector &v) const;

    /** Reaction forces at prescribed DoFs: M a + f - f_ext there, zero elsewhere. */
    void
    reactions(const FieldVector &a, const SystemForces &f, FieldVector &r) const;

    SecondOrderSystem &system;
    NewtonSolver       newton;
    std::ostream      &out;
    bool               static_analysis;
    double             alpha_hht = 0.0;
    double             beta_nm   = 0.25;
    double             gamma_nm  = 0.5;

    SystemForces        forces_old;                          ///< forces at the last accepted state
    TangentCoefficients last_coefficients{-1.0, -1.0, -1.0}; ///< of the system's factorization
    FieldVector         reactions_old;
    Energies            energy;
    /** Where the system's last tangent was formed: a kept tangent (modified Newton) depends
     *  on it, so a restart forms it again there. */
    struct TangentPoint
    {
      double      time = 0.0;
      FieldVector u, v;
    } tangent_point;

    /** Krylov-accelerated modified Newton (NewtonSolver::Parameters::krylov): the renewal
     *  rule over the run, and the scratch state of the matrix-free tangent products. */
    double                          krylov_renewal_cost = -1.0; ///< < 0: not accelerated
    std::unique_ptr<TangentRenewal> renewal;
    /** The kept tangent's point and coefficients and the renewal rule as of the last accepted
     *  increment: what a checkpoint holds, so that a run stopped in an increment that failed
     *  (a non-finite state) continues from it as if that increment had not been tried. */
    TangentPoint                    accepted_tangent_point;
    TangentCoefficients             accepted_coefficients{-1.0, -1.0, -1.0};
    std::unique_ptr<TangentRenewal> accepted_renewal;
    /** Take the snapshot above of the current state. */
    void
    remember_accepted();
    /** The preconditioner turns with the bodies (NewtonSolver::Parameters::krylov_corotated). */
    bool corotated_preconditioner = false;
    struct TrialPoint
    {
      FieldVector  u, v, a, mass_term;
      SystemForces forces;
    } trial;
  };
} // namespace flexmbd
