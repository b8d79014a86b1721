#pragma once

#include <flexmbd/time_integration/time_stepper.h>

#include <chrono>
#include <functional>
#include <ostream>
#include <string>

namespace flexmbd
{
  class Checkpoint;
  class TimeControl;

  /**
   * The time loop every transient analysis shares (doc/architecture.md): it owns simulated
   * time and the output times (TimeControl), asks a TimeStepper for one increment after the
   * other, cuts back when an increment fails and the stepper offers a smaller one, stops with
   * a SolverError when it does not or the increment falls below the minimum, writes the
   * outputs when they are due and prints the progress lines.
   *
   * It also writes the checkpoints (doc/outputs.md): every Checkpoint interval wall seconds, at
   * the end, when a run fails (the last good state) and when SIGINT or SIGTERM arrives (then it
   * throws Interrupted); and it continues a run from one.
   */
  class TimeLoop
  {
  public:
    struct Parameters
    {
      double end_time          = 1.0;
      double initial_increment = 1e-3;
      double output_interval   = 0.0; ///< 0: output after every increment
      double minimum_increment = 0.0; ///< a cutback below this ends the run
      double progress_interval = 0.0; ///< wall seconds between progress lines; 0: every output
      /** Wall seconds between checkpoints; 0: only at the end, on a failure or a signal. */
      double checkpoint_interval = 0.0;
    };

    /** Where checkpoints go and what the analysis adds to them. */
    struct Checkpointing
    {
      std::string directory; ///< the output folder
      /** The analysis' part: the model's identity and the outputs' bookkeeping. */
      std::function<void(Checkpoint &)> save;
    };

    TimeLoop(const Parameters &parameters, std::ostream &out);

    /**
     * Integrate to the end time. @p write_output writes the outputs at the stepper's current
     * state: called once at the start (not on a restart) and whenever output is due. With
     * @p checkpointing, checkpoints are written; with @p restart, the loop and the stepper
     * continue from it (the analysis has taken its outputs back from it already).
     */
    void
    run(TimeStepper                 &stepper,
        const std::function<void()> &write_output,
        const Checkpointing         *checkpointing = nullptr,
        const Checkpoint            *restart       = nullptr);

    /** Simulated time reached (s). */
    double
    time() const
    {
      return current_time;
    }
    unsigned int
    n_increments() const
    {
      return increments;
    }
    unsigned int
    n_cutbacks() const
    {
      return cutbacks;
    }
    unsigned int
    n_iterations() const
    {
      return total_iterations;
    }
    unsigned int
    max_iterations_per_increment() const
    {
      return max_iterations;
    }
    /** Wall seconds spent in the outputs and in the whole loop. */
    double
    output_seconds() const
    {
      return output_wall;
    }
    double
    loop_seconds() const
    {
      return loop_wall;
    }
    /** Checkpoints written and the wall seconds spent writing them. */
    unsigned int
    n_checkpoints() const
    {
      return checkpoints;
    }
    double
    checkpoint_seconds() const
    {
      return checkpoint_wall;
    }
    /** The last checkpoint file written ("" when none). */
    const std::string &
    last_checkpoint() const
    {
      return checkpoint_file;
    }

  private:
    void
    report_progress(double dt, const StepReport &report, bool force);
    /** Write a checkpoint of the current state. */
    void
    write_checkpoint(const TimeControl &time_control, const TimeStepper &stepper);

    Parameters                            p;
    std::ostream                         &out;
    const Checkpointing                  *checkpointing        = nullptr;
    double                                current_time         = 0.0;
    unsigned int                          increments           = 0;
    unsigned int                          cutbacks             = 0;
    unsigned int                          total_iterations     = 0;
    unsigned int                          max_iterations       = 0;
    double                                output_wall          = 0.0;
    double                                loop_wall            = 0.0;
    double                                last_progress        = 0.0;
    double                                last_checkpoint_wall = 0.0;
    double                                checkpoint_wall      = 0.0;
    unsigned int                          checkpoints          = 0;
    std::string                           checkpoint_file;
    std::chrono::steady_clock::time_point start;
  };
} // namespace flexmbd
