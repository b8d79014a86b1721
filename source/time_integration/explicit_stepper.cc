#include <flexmbd/base/checkpoint.h>
#include <flexmbd/base/input_error.h>
#include <flexmbd/base/wall_clock.h>
#include <flexmbd/time_integration/explicit_stepper.h>

#include <algorithm>
#include <chrono>
#include <sstream>

namespace flexmbd
{
  ExplicitStepper::ExplicitStepper(ExplicitIntegrator &integrator,
                                   IntegrationState   &state,
                                   const Parameters   &p)
      : integrator(integrator)
      , state(state)
      , p(p)
      , min_critical(integrator.critical_increment())
  {
  }

  StepReport
  ExplicitStepper::step(const double dt, const double)
  {
    integrator.step(state, dt);
    ++increments;
    StepReport report;
    if (p.refresh_interval > 0 && increments % p.refresh_interval == 0)
      {
        const auto start = std::chrono::steady_clock::now();
        integrator.refresh_stable_increment(state);
        ++refreshes;
        refresh_wall += seconds_since(start);
        min_critical = std::min(min_critical, integrator.critical_increment());
        if (p.fixed && p.fixed_increment > integrator.critical_increment())
          {
            std::ostringstream why;
            why << "at t = " << state.time << " s the stable increment fell to "
                << integrator.critical_increment() << " s, below the fixed increment "
                << p.fixed_increment << " s";
            throw SolverError(why.str(), SolverFailure::unstable_increment);
          }
        if (!p.fixed)
          report.next_increment = integrator.stable_increment();
      }
    return report;
  }

  void
  ExplicitStepper::save(Checkpoint &checkpoint) const
  {
    integrator.save(checkpoint, state);
    checkpoint.put("explicit/stepper",
                   std::vector<double>{static_cast<double>(increments),
                                       static_cast<double>(refreshes),
                                       min_critical});
  }

  void
  ExplicitStepper::load(const Checkpoint &checkpoint)
  {
    integrator.load(checkpoint, state);
    const auto &s = checkpoint.get("explicit/stepper");
    increments    = static_cast<unsigned int>(s.at(0));
    refreshes     = static_cast<unsigned int>(s.at(1));
    min_critical  = s.at(2);
  }
} // namespace flexmbd
