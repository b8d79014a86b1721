// Amplitude curves against their definitions: the smooth step 10x^3 - 15x^4 + 6x^5 and the
// step 3x^2 - 2x^3 (values, flat ends), piecewise-linear tables, sums; and TimeControl's
// landing on output times.

#include <flexmbd/base/time_control.h>
#include <flexmbd/loads/amplitude.h>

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
  const double x = 0.25;
  test::check_close("smooth step at x = 1/4",
                    smooth.value(0.1 + 0.2 * x),
                    2.0 + 2.0 * (10 * std::pow(x, 3) - 15 * std::pow(x, 4) + 6 * std::pow(x, 5)),
                    1e-14);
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
