#pragma once

#include <flexmbd/multibody/multibody_state.h>
#include <flexmbd/multibody/multibody_system.h>

#include <functional>

namespace flexmbd
{
  /**
   * The multibody DAE by variable-order, variable-step BDF: SUNDIALS IDA through deal.II's
   * wrapper, the analog of Adams' GSTIFF (doc/theory.md Sec. 10). IDA needs the state in a
   * vector space, so the orientations are Euler parameters p with |p| = 1 as a constraint,
   * and the DAE is the stabilized index-2 form of Gear, Gupta and Leimkuhler (GGL):
   *
   *   q' - H(q) v - Phi_q^T mu = 0,        (H: R' = v_R, p' = G^T omega / 2, eta' = v_eta)
   *   M v' - Q + B^T lambda    = 0,
   *   B v = 0,   Phi(q) = 0,   |p|^2 - 1 = 0 (its own mu),
   *
   * plus W' = P_ext and E_damp' = eta'^T D eta' so the energies are integrated to the same
   * tolerance. The multipliers are algebraic and left out of the error test. The Jacobian
   * dF/dy + alpha dF/dy' is built by differences (one residual per column) and factorized by
   * LAPACK when IDA asks for it.
   */
  class MultibodyBDF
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

    MultibodyBDF(const MultibodySystem &system, const Parameters &parameters);

    /**
     * Integrate from @p state (consistent: a and lambda from MultibodyHHT::initialize) to
     * @p end_time; @p output is called at every output interval with the interpolated state.
     * Returns the number of IDA steps (attempted, counted by new residual times); throws
     * SolverError when IDA fails.
     */
    unsigned int
    run(MultibodyState                                    &state,
        double                                             end_time,
        const std::function<void(const MultibodyState &)> &output);

    unsigned int
    n_jacobians() const
    {
      return jacobians;
    }

  private:
    const MultibodySystem &system;
    Parameters             p;
    unsigned int           jacobians = 0;
  };
} // namespace flexmbd
