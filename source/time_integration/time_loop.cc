#include <flexmbd/base/checkpoint.h>
#include <flexmbd/base/input_error.h>
#include <flexmbd/base/interruption.h>
#include <flexmbd/base/test_hooks.h>
#include <flexmbd/base/time_control.h>
#include <flexmbd/base/wall_clock.h>
#include <flexmbd/time_integration/time_loop.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <sstream>
#include <string>

namespace flexmbd
{
  double
  increment_back_to_grid(const double t, const double current, const double fixed)
  {
    const double to_grid = std::ceil(t / fixed - 1e-9) * fixed - t;
    if (to_grid <= 1e-9 * fixed)
      return std::min(2.0 * current, fixed);
    return std::min(2.0 * current, to_grid);
  }

  TimeLoop::TimeLoop(const Parameters &parameters, std::ostream &out)
      : p(parameters)
      , out(out)
  {
  }

  void
  TimeLoop::write_checkpoint(const TimeControl &time_control, const TimeStepper &stepper)
  {
    if (checkpointing == nullptr)
      return;
    const auto t0 = std::chrono::steady_clock::now();
    Checkpoint c;
    time_control.save(c, "loop/");
    c.put("loop/cutbacks", cutbacks);
    c.put("loop/iterations", total_iterations);
    c.put("loop/max_iterations", max_iterations);
    stepper.save(c);
    checkpointing->save(c);
    checkpoint_file      = c.write(checkpointing->directory, time_control.n_increments());
    last_checkpoint_wall = seconds_since(start);
    checkpoint_wall += seconds_since(t0);
    ++checkpoints;
  }

  void
  TimeLoop::run(TimeStepper                 &stepper,
                const std::function<void()> &write_output,
                const Checkpointing         *checkpointing_,
                const Checkpoint            *restart)
  {
    checkpointing = checkpointing_;
    start         = std::chrono::steady_clock::now();
    const InterruptionGuard signals;
    const auto              timed_output = [&]() {
      const auto t0 = std::chrono::steady_clock::now();
      write_output();
      output_wall += seconds_since(t0);
    };
    TimeControl time_control(p.end_time, p.initial_increment, p.output_interval);
    if (restart)
      {
        time_control.load(*restart, "loop/");
        cutbacks         = static_cast<unsigned int>(restart->number("loop/cutbacks"));
        total_iterations = static_cast<unsigned int>(restart->number("loop/iterations"));
        max_iterations   = static_cast<unsigned int>(restart->number("loop/max_iterations"));
        stepper.load(*restart);
        current_time = time_control.time();
        increments   = time_control.n_increments();
        out << "  restarted at t = " << current_time << " s, increment " << increments << " (from "
            << restart->file() << ")\n";
      }
    else
      timed_output();
    // A failure, once the state is saved as the last good one, ends the run.
    const auto stop = [&](const std::string &why, const SolverFailure kind) {
      write_checkpoint(time_control, stepper);
      throw SolverError(why, kind);
    };
    while (!time_control.is_finished())
      {
        if (const int signal = InterruptionGuard::pending())
          {
            write_checkpoint(time_control, stepper);
            std::ostringstream why;
            why << "interrupted by " << signal_name(signal) << " at t = " << time_control.time()
                << " s after " << time_control.n_increments() << " increments; checkpoint "
                << checkpoint_file;
            throw Interrupted(signal, why.str());
          }
        const double dt = time_control.next_increment();
        StepReport   report;
        try
          {
            report = stepper.step(dt, time_control.wanted());
          }
        catch (const SolverError &e)
          {
            stop(e.what(), e.kind()); // the state is the last accepted one
          }
        if (!report.success)
          {
            const std::string at = "at t = " + std::to_string(time_control.time()) + " s";
            if (report.fatal || report.next_increment <= 0.0)
              stop(at + ", " + report.failure + " with an increment of " + std::to_string(dt) +
                       " s",
                   report.kind);
            ++cutbacks;
            out << "  cutback at t = " << time_control.time() << " s: " << report.failure << "; dt "
                << dt << " -> " << report.next_increment << " s\n";
            if (report.next_increment < p.minimum_increment)
              stop(at + " the increment fell below the minimum increment (" +
                       std::to_string(p.minimum_increment) + " s): " + report.failure,
                   report.kind != SolverFailure::other ? report.kind
                                                       : SolverFailure::minimum_increment);
            time_control.set_wanted_increment(report.next_increment);
            continue;
          }
        total_iterations += report.iterations;
        max_iterations = std::max(max_iterations, report.iterations);
        const bool due = time_control.advance(dt);
        current_time   = time_control.time();
        increments     = time_control.n_increments();
        if (report.next_increment > 0.0)
          time_control.set_wanted_increment(report.next_increment);
        if (due)
          {
            timed_output();
            report_progress(dt, report, time_control.is_finished());
          }
        test_hooks::after_accepted_increment(increments);
        if (p.checkpoint_interval > 0.0 &&
            seconds_since(start) - last_checkpoint_wall >= p.checkpoint_interval)
          write_checkpoint(time_control, stepper);
      }
    current_time = time_control.time();
    write_checkpoint(time_control, stepper);
    loop_wall = seconds_since(start);
  }

  void
  TimeLoop::report_progress(const double dt, const StepReport &report, const bool force)
  {
    const double wall = seconds_since(start);
    if (!force && p.progress_interval > 0.0 && wall - last_progress < p.progress_interval)
      return;
    last_progress    = wall;
    const double eta = wall * (p.end_time - current_time) / std::max(current_time, 1e-300);
    out << "  t = " << std::setw(10) << std::setprecision(5) << current_time
        << " s  dt = " << std::setw(10) << dt << "  incr " << std::setw(7) << increments;
    if (report.iterations > 0)
      out << "  Newton " << report.iterations;
    out << "  ETA " << std::setprecision(3) << eta << " s\n";
  }
} // namespace flexmbd
