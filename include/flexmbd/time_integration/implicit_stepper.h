#pragma once

#include <flexmbd/time_integration/implicit_integrator.h>
#include <flexmbd/time_integration/time_stepper.h>

namespace flexmbd
{
  /**
   * The implicit integrator (HHT, Newmark, static) as a TimeStepper, with Abaqus-like
   * automatic increments: an increment is refused when Newton fails or the local error
   * estimate exceeds the tolerance, and the next one grows or shrinks on the error and the
   * Newton effort. With fixed increments a failed increment is halved, and after it the
   * increments walk back to the fixed grid (doubling at most per increment).
   */
  class ImplicitStepper : public TimeStepper
  {
  public:
    struct Parameters
    {
      bool   automatic         = false;
      double minimum_increment = 1e-9; ///< s
      double maximum_increment = 1e-2; ///< s
      double error_tolerance   = 1e-3; ///< on the local displacement error (length)
      double fixed_increment   = 0.0;  ///< s, the fixed increment when not automatic
    };

    ImplicitStepper(ImplicitIntegrator &integrator, IntegrationState &state, const Parameters &p);

    StepReport
    step(double dt, double wanted) override;
    void
    save(Checkpoint &checkpoint) const override;
    void
    load(const Checkpoint &checkpoint) override;

  private:
    ImplicitIntegrator &integrator;
    IntegrationState   &state;
    Parameters          p;
  };
} // namespace flexmbd
