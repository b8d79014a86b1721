#include <flexmbd/time_integration/implicit_stepper.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace flexmbd
{
  ImplicitStepper::ImplicitStepper(ImplicitIntegrator &integrator,
                                   IntegrationState   &state,
                                   const Parameters   &p)
      : integrator(integrator)
      , state(state)
      , p(p)
  {
  }

  StepReport
  ImplicitStepper::step(const double dt, const double wanted)
  {
    const auto result = integrator.step(
        state, dt, p.automatic ? p.error_tolerance : std::numeric_limits<double>::infinity());
    StepReport report;
    report.iterations = result.iterations;
    if (!result.non_finite.empty())
      {
        report.success = false;
        report.fatal   = true;
        report.failure = result.non_finite +
                         " in the increment to t = " + std::to_string(state.time + dt) + " s";
        return report;
      }
    if (!result.accepted)
      {
        std::ostringstream why;
        if (!result.converged)
          why << "Newton did not converge in " << result.iterations << " iterations";
        else
          why << "local error " << result.error << " > tolerance " << p.error_tolerance;
        report.success = false;
        report.failure = why.str();
        // Automatic: cut on the error or Newton; fixed: halve (the loop stops at the minimum).
        report.next_increment =
            p.automatic
                ? dt * (result.converged
                            ? std::max(0.25, 0.8 * std::cbrt(p.error_tolerance / result.error))
                            : 0.25)
                : 0.5 * dt;
        return report;
      }
    if (p.automatic && dt >= wanted * (1.0 - 1e-9))
      {
        // Aim at 0.7 of the tolerance (the error grows as dt^3): grow by at most 1.25 while
        // Newton is easy, so the increment settles instead of see-sawing.
        double       next = wanted;
        const double aim =
            0.9 * std::cbrt(p.error_tolerance / std::max(result.error, 1e-300 * p.error_tolerance));
        if (result.iterations <= 4)
          next = std::min(p.maximum_increment, std::min(1.25, aim) * wanted);
        else if (result.iterations >= 8)
          next = std::max(p.minimum_increment, 0.75 * wanted);
        report.next_increment = next;
      }
    else if (!p.automatic && wanted < p.fixed_increment * (1.0 - 1e-9))
      report.next_increment = increment_back_to_grid(state.time, wanted, p.fixed_increment);
    return report;
  }

  void
  ImplicitStepper::save(Checkpoint &checkpoint) const
  {
    integrator.save(checkpoint, state);
  }

  void
  ImplicitStepper::load(const Checkpoint &checkpoint)
  {
    integrator.load(checkpoint, state);
  }
} // namespace flexmbd
