// Amplitude curves against their definitions: the smooth step 10x^3 - 15x^4 + 6x^5 and the
// step 3x^2 - 2x^3 (values, flat ends), piecewise-linear tables, sums, formulas of t (a smooth
// step written out, a sine sweep, the refusal of bad formulas); and TimeControl's landing on
// output times.

#include <flexmbd/base/input_error.h>
#include <flexmbd/base/time_control.h>
#include <flexmbd/loads/amplitude.h>
#include <flexmbd/loads/function_amplitude.h>

#include <cmath>
#include <memory>

#include "check.h"

using namespace flexmbd;

int
main()
{
  const RampAmplitude smooth(RampAmplitude::Shape::smooth_step, 0.1, 0.3, 2.0, 4.0);
  const RampAmplitude cubic(RampAmplitude::Shape::cubic_step, 0.0, 1.0, 0.0, 1.0);
  test::check_close("smooth step at the midpoint", smooth.value(0.2), 3.0, 1e-15);
  {
    const double x = 0.25;
    test::check_close("smooth step at x = 1/4",
                      smooth.value(0.1 + 0.2 * x),
                      2.0 + 2.0 * (10 * std::pow(x, 3) - 15 * std::pow(x, 4) + 6 * std::pow(x, 5)),
                      1e-14);
  }
  test::check_close("smooth step before the start", smooth.value(0.0), 2.0, 0);
  test::check_close("smooth step after the end", smooth.value(1.0), 4.0, 0);
  // Zero slope and curvature at the ends: S(h) = 10 h^3 + O(h^4).
  const double h = 1e-4;
  test::check_close("smooth step near the start ~ 10 x^3",
                    (smooth.value(0.1 + 0.2 * h) - 2.0) / 2.0,
                    10 * h * h * h,
                    1e-3);
  test::check_close("cubic step at x = 0.3", cubic.value(0.3), 3 * 0.09 - 2 * 0.027, 1e-15);

  const TableAmplitude table({{0.0, 0.0}, {1.0, 2.0}, {3.0, -2.0}});
  test::check_close("table interpolation", table.value(2.0), 0.0, 0, 1.0);
  test::check_close("table at 0.25", table.value(0.25), 0.5, 1e-15);
  test::check_close("table beyond the end", table.value(5.0), -2.0, 0);

  SumAmplitude pulse;
  auto up = std::make_shared<RampAmplitude>(RampAmplitude::Shape::smooth_step, 0.0, 0.01, 0.0, 1.0);
  auto down =
      std::make_shared<RampAmplitude>(RampAmplitude::Shape::smooth_step, 0.1, 0.11, 0.0, 1.0);
  pulse.add_term(1.0, up);
  pulse.add_term(-1.0, down);
  test::check_close("three-bar pulse at 0.05 s", pulse.value(0.05), 1.0, 0);
  test::check_close("three-bar pulse at 0.105 s", pulse.value(0.105), 0.5, 1e-12);
  test::check_close("three-bar pulse at 0.2 s", pulse.value(0.2), 0.0, 0, 1.0);

  // The smooth step from 2 at t = 0.1 to 4 at t = 0.3 written as a formula equals the ramp.
  const std::string       x = "min(max((t - t0)/(t1 - t0), 0), 1)";
  const FunctionAmplitude smooth_formula("2 + 2*(10*" + x + "^3 - 15*" + x + "^4 + 6*" + x + "^5)",
                                         {{"t0", 0.1}, {"t1", 0.3}});
  for (const double t : {0.0, 0.1, 0.13, 0.2, 0.25, 0.2999, 0.3, 0.5})
    test::check_close("formula smooth step at t = " + std::to_string(t),
                      smooth_formula.value(t),
                      smooth.value(t),
                      1e-14);
  // A linear sine sweep from f0 = 10 Hz at 200 Hz/s: sin(2 pi (f0 + k t / 2) t).
  const FunctionAmplitude sweep("sin(2*pi*(f0 + 0.5*k*t)*t)", {{"f0", 10.0}, {"k", 200.0}});
  for (const double t : {0.0, 0.0125, 0.03, 0.1})
    test::check_close("sine sweep at t = " + std::to_string(t),
                      sweep.value(t),
                      std::sin(2 * M_PI * (10.0 + 100.0 * t) * t),
                      1e-14,
                      1.0);
  const FunctionAmplitude haversine("0.5*(1-cos(2*pi*t/0.1)) + 0*E", {});
  test::check_close("haversine at its peak", haversine.value(0.05), 1.0, 1e-15);
  test::check_close("the constant E", FunctionAmplitude("E", {}).value(0.0), std::exp(1.0), 1e-15);
  // Bad formulas are refused when they are read, quoting the formula.
  for (const std::string bad : {"sin(t", "2*x", "log(t)", "1/t", "t^2 +", ""})
    {
      std::string message;
      try
        {
          const FunctionAmplitude a(bad, {});
        }
      catch (const InputError &e)
        {
          message = e.what();
        }
      test::check_close("'" + bad + "' refused: " + message,
                        message.find("'" + bad + "'") != std::string::npos,
                        1,
                        0);
    }

  // Increments are cut to land on output times: 0.3 s in steps of 0.07 with output every 0.1.
  TimeControl  control(0.3, 0.07, 0.1);
  unsigned int outputs = 0;
  while (!control.is_finished())
    outputs += control.advance(control.next_increment()) ? 1 : 0;
  test::check_close("time control: end time reached exactly", control.time(), 0.3, 0);
  test::check_close("time control: one output per interval", outputs, 3, 0);
  test::check_close(
      "time control: increments (0.07, 0.03 per interval)", control.n_increments(), 6, 0);
  return test::result();
}
