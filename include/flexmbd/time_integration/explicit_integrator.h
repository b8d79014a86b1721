#pragma once

#include <flexmbd/time_integration/integration_state.h>
#include <flexmbd/time_integration/second_order_system.h>

#include <ostream>
#include <string>
#include <vector>

namespace flexmbd
{
  class Checkpoint;

  /**
   * Explicit central differences with a lumped mass (the thesis' Table 5, Belytschko's form;
   * doc/theory.md, Sec. 7):
   *
   *   v_{n+1/2} = v_n + dt/2 a_n,   u_{n+1} = u_n + dt v_{n+1/2},
   *   a_{n+1}   = M_L^-1 (f_ext - f_int - f_d - f_bv)(t_{n+1}, u_{n+1}, v_{n+1/2}),
   *   v_{n+1}   = v_{n+1/2} + dt/2 a_{n+1},
   *
   * with the stable increment dt_crit = (2 / omega_max)(sqrt(1 + xi^2) - xi) from the system's
   * element-by-element or global estimate of omega_max, the energy account (external work,
   * bulk-viscous and Rayleigh dissipation by the trapezoidal rule over each increment), and a
   * guard that stops the run when the energy balance is lost (instability) or a value is not
   * finite.
   */
  class ExplicitIntegrator
  {
  public:
    struct Parameters
    {
      double safety_factor   = 0.9;  ///< dt = safety_factor x dt_crit
      bool   global_estimate = true; ///< global (Lanczos) or element-by-element omega_max
      double energy_guard    = 0.1;  ///< stop when |E_total| > guard x the largest energy
    };

    using State    = IntegrationState;
    using Energies = EnergyAccount;

    ExplicitIntegrator(const Parameters &parameters, SecondOrderSystem &system, std::ostream &out);

    /** a_0 = M_L^-1 (f_ext - f) at t_0, the initial energies and the first dt_crit. */
    void
    initialize(State &state);

    /** Estimate omega_max again at the current state (the configuration has changed). */
    void
    refresh_stable_increment(const State &state);

    /** The critical increment of the last estimate (s). */
    double
    critical_increment() const
    {
      return dt_critical;
    }
    /** safety_factor x critical_increment(). */
    double
    stable_increment() const
    {
      return safety * dt_critical;
    }
    const FrequencyEstimate &
    frequencies() const
    {
      return estimate;
    }

    /** Advance @p state by @p dt; throws SolverError (state unchanged) when the guard trips. */
    void
    step(State &state, double dt);

    const Energies &
    energies() const
    {
      return energy;
    }

    /** @p state and the integrator's history (forces and reactions of the last state, the
     *  energies and the guard's scales, the last stable-increment estimate). */
    void
    save(Checkpoint &checkpoint, const State &state) const;
    /** After initialize(): take them back. */
    void
    load(const Checkpoint &checkpoint, State &state);

    /** One line with the scheme and the stable increment. */
    std::string
    describe() const;

  private:
    double
    kinetic_energy(const FieldVector &v) const;
    /** f_ext - f_int - f_d - f_bv */
    void
    net_force(const SystemForces &f, FieldVector &r) const;

    SecondOrderSystem        &system;
    std::ostream             &out;
    double                    safety;
    bool                      use_global;
    double                    guard;
    FrequencyEstimate         estimate;
    double                    dt_critical   = 0.0;
    double                    damping_ratio = 0.0; ///< xi of the last estimate
    FieldVector               inverse_mass;
    SystemForces              forces_old, forces_new;
    FieldVector               reactions_old, reactions_new;
    FieldVector               v_half, net, u_new, v_new, a_new; ///< kept: no allocation per step
    std::vector<unsigned int> prescribed; ///< local indices of the owned prescribed DoFs
    Energies                  energy;
    double                    largest_energy = 0.0; ///< the guard's scale: E_0 and max |W_ext|
    double                    initial_total  = 0.0; ///< E_total at t_0 (the initial energy)
    unsigned int              n_steps        = 0;
  };
} // namespace flexmbd
