#pragma once

#include <flexmbd/multibody/multibody_state.h>
#include <flexmbd/multibody/multibody_system.h>
#include <flexmbd/time_integration/time_stepper.h>

#include <memory>

namespace flexmbd
{
  /**
   * The multibody DAE by variable-order, variable-step BDF: SUNDIALS IDA, the analog of Adams'
   * GSTIFF (doc/theory.md Sec. 10). IDA needs the state in a vector space, so the orientations
   * are Euler parameters p with |p| = 1 as a constraint, and the DAE is the stabilized index-2
   * form of Gear, Gupta and Leimkuhler (GGL):
   *
   *   q' - H(q) v - Phi_q^T mu = 0,        (H: R' = v_R, p' = G^T omega / 2, eta' = v_eta)
   *   M v' - Q + B^T lambda    = 0,
   *   B v = 0,   Phi(q) = 0,   |p|^2 - 1 = 0 (its own mu),
   *
   * plus W' = P_ext and E_damp' = eta'^T D eta' so the energies are integrated to the same
   * tolerance. The multipliers are algebraic and left out of the error test. The Jacobian
   * dF/dy + alpha dF/dy' is built by differences (one residual per column) and factorized by
   * LAPACK when IDA asks for it (a linear solver that owns its matrix, for IDA).
   *
   * As a TimeStepper, one increment is one output interval: IDA takes its own steps and returns
   * the state interpolated at the output time. A checkpoint holds IDA's whole step history
   * (its divided differences, step sizes, order, coefficients and counters;
   * ida_memory_checkpoint) and the point at which the kept Jacobian was formed, so a restart
   * continues bit for bit.
   */
  class MultibodyBDF : public TimeStepper
  {
  public:
    struct Parameters
    {
      double       relative_tolerance = 1e-8;
      double       absolute_tolerance = 1e-8;
      unsigned int maximum_order      = 5;
      double       initial_step       = 1e-6;
      double       output_interval    = 1e-3;
    };

    /** Set IDA up at @p state (consistent: a and lambda from MultibodyHHT::initialize). */
    MultibodyBDF(const MultibodySystem &system,
                 const Parameters      &parameters,
                 MultibodyState        &state,
                 double                 end_time);
    ~MultibodyBDF() override;

    /** Integrate to state.time + dt (an output time or the end); IDA failing is a failure
     *  that no cutback cures (IDA has cut its steps down already). */
    StepReport
    step(double dt, double wanted) override;
    void
    save(Checkpoint &checkpoint) const override;
    void
    load(const Checkpoint &checkpoint) override;

    /** IDA's steps and Jacobians so far. */
    unsigned long
    n_steps() const;
    unsigned int
    n_jacobians() const;

    /** The SUNDIALS objects (defined with IDA's callbacks in the .cc). */
    struct Ida;

  private:
    std::unique_ptr<Ida> ida;
  };
} // namespace flexmbd
