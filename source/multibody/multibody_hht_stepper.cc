#include <flexmbd/base/input_error.h>
#include <flexmbd/multibody/multibody_hht_stepper.h>

#include <cmath>

namespace flexmbd
{
  StepReport
  MultibodyHHTStepper::step(const double dt, const double)
  {
    StepReport         report;
    const unsigned int before = hht.n_iterations();
    try
      {
        hht.step(state, std::abs(dt - fixed_step) <= 1e-9 * fixed_step ? fixed_step : dt);
      }
    catch (const SolverError &e)
      {
        report.success = false;
        report.failure = e.what();
      }
    report.iterations = hht.n_iterations() - before;
    return report;
  }
} // namespace flexmbd
