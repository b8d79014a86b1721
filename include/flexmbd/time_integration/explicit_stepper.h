#pragma once

#include <flexmbd/time_integration/explicit_integrator.h>
#include <flexmbd/time_integration/time_stepper.h>

namespace flexmbd
{
  /**
   * Central differences as a TimeStepper: every `refresh interval` increments the stable
   * increment is estimated again at the current configuration; with automatic increments
   * the next increment follows it, with a fixed one the run stops (SolverError) when the
   * stable increment falls below it.
   */
  class ExplicitStepper : public TimeStepper
  {
  public:
    struct Parameters
    {
      bool         fixed            = false;
      double       fixed_increment  = 0.0;  ///< s, when fixed
      unsigned int refresh_interval = 5000; ///< increments; 0: never
    };

    ExplicitStepper(ExplicitIntegrator &integrator, IntegrationState &state, const Parameters &p);

    StepReport
    step(double dt, double wanted) override;
    void
    save(Checkpoint &checkpoint) const override;
    void
    load(const Checkpoint &checkpoint) override;

    unsigned int
    n_refreshes() const
    {
      return refreshes;
    }
    double
    refresh_seconds() const
    {
      return refresh_wall;
    }
    /** The smallest critical increment seen (s). */
    double
    smallest_critical_increment() const
    {
      return min_critical;
    }

  private:
    ExplicitIntegrator &integrator;
    IntegrationState   &state;
    Parameters          p;
    unsigned int        increments   = 0;
    unsigned int        refreshes    = 0;
    double              refresh_wall = 0.0;
    double              min_critical;
  };
} // namespace flexmbd
