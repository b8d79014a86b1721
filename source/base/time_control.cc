#include <flexmbd/base/checkpoint.h>
#include <flexmbd/base/time_control.h>

#include <algorithm>
#include <cmath>

namespace flexmbd
{
  namespace
  {
    // Times closer than this fraction of the increment count as equal.
    constexpr double time_tolerance = 1e-9;
  } // namespace

  TimeControl::TimeControl(const double end_time,
                           const double initial_increment,
                           const double output_interval)
      : end_time(end_time)
      , wanted_increment(initial_increment)
      , output_interval(output_interval)
      , next_output(output_interval)
  {
  }

  bool
  TimeControl::is_finished() const
  {
    return current_time >= end_time - time_tolerance * wanted_increment;
  }

  double
  TimeControl::next_increment() const
  {
    double dt = std::min(wanted_increment, end_time - current_time);
    if (output_interval > 0.0)
      dt = std::min(dt, next_output - current_time);
    // Avoid a sliver of an increment just before an output time: take two halves instead.
    const double to_target =
        (output_interval > 0.0 ? std::min(next_output, end_time) : end_time) - current_time;
    if (to_target > dt && to_target < dt * (1.0 + 1e-6))
      dt = to_target;
    return dt;
  }

  bool
  TimeControl::advance(const double dt)
  {
    current_time += dt;
    ++increment_count;
    const double tol = time_tolerance * std::max(dt, 1e-300);
    bool         due = output_interval <= 0.0;
    while (output_interval > 0.0 && current_time >= next_output - tol)
      {
        if (std::abs(current_time - next_output) <= tol)
          current_time = next_output;
        due         = true;
        next_output = (++output_count) * output_interval;
      }
    if (std::abs(current_time - end_time) <= tol)
      current_time = end_time;
    return due || current_time >= end_time;
  }

  void
  TimeControl::save(Checkpoint &c, const std::string &prefix) const
  {
    c.put(prefix + "time", current_time);
    c.put(prefix + "wanted_increment", wanted_increment);
    c.put(prefix + "output_interval", output_interval);
    c.put(prefix + "output_count", output_count);
    c.put(prefix + "increment_count", increment_count);
  }

  void
  TimeControl::load(const Checkpoint &c, const std::string &prefix)
  {
    current_time     = c.number(prefix + "time");
    wanted_increment = c.number(prefix + "wanted_increment");
    increment_count  = static_cast<unsigned int>(c.number(prefix + "increment_count"));
    if (output_interval > 0.0 && c.number(prefix + "output_interval") == output_interval)
      output_count = static_cast<unsigned int>(c.number(prefix + "output_count"));
    else if (output_interval > 0.0) // another output interval: its next multiple
      output_count = static_cast<unsigned int>(
          std::floor(current_time / output_interval * (1.0 + time_tolerance)) + 1);
    next_output = output_count * output_interval;
  }
} // namespace flexmbd
