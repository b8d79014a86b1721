#include <flexmbd/base/input_error.h>
#include <flexmbd/multibody/multibody_hht_stepper.h>

#include <cmath>
#include <string>

namespace flexmbd
{
  StepReport
  MultibodyHHTStepper::step(const double dt, const double wanted)
  {
    StepReport         report;
    const unsigned int before = hht.n_iterations();
    try
      {
        const double      h = std::abs(dt - fixed_step) <= 1e-9 * fixed_step ? fixed_step : dt;
        const std::string non_finite = hht.step(state, h);
        if (!non_finite.empty())
          {
            report.success = false;
            report.fatal   = true;
            report.failure =
                non_finite + " in the step to t = " + std::to_string(state.time + h) + " s";
            return report;
          }
      }
    catch (const SolverError &e)
      {
        report.success        = false;
        report.failure        = e.what();
        report.kind           = e.kind();
        report.next_increment = 0.5 * dt;
      }
    report.iterations = hht.n_iterations() - before;
    if (report.success && wanted < fixed_step * (1.0 - 1e-9))
      report.next_increment = increment_back_to_grid(state.time, wanted, fixed_step);
    return report;
  }
} // namespace flexmbd
