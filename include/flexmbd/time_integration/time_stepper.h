#pragma once

#include <flexmbd/base/input_error.h>

#include <string>

namespace flexmbd
{
  class Checkpoint;

  /**
   * After a cutback of a fixed-increment scheme: the increment that walks back to the fixed
   * grid t = k @p fixed, at most doubling @p current, from the time @p t reached.
   */
  double
  increment_back_to_grid(double t, double current, double fixed);

  /** What one attempted increment tells the TimeLoop. */
  struct StepReport
  {
    bool         success = true;
    std::string  failure;        ///< why the increment failed, in terms of the physics
    unsigned int iterations = 0; ///< Newton iterations of the increment (0: not iterative)
    /** On success: the increment wanted next (0: unchanged). On failure: the increment to
     *  retry with (a cutback), or 0 when no smaller increment can help. */
    double next_increment = 0.0;
    /** A failure no cutback may cure (a state that is not finite): the run stops. */
    bool fatal = false;
    /** What kind of failure, where the stepper knows (the run's error then carries it). */
    SolverFailure kind = SolverFailure::other;
  };

  /**
   * One time integrator seen by the shared TimeLoop, whatever it integrates (an FE model
   * implicitly or explicitly, a multibody model): it tries an increment and says whether it
   * succeeded. A failed increment leaves the state as it was, so the loop can cut back and
   * retry. A failure that no cutback can cure (an energy blow-up of the explicit scheme)
   * throws a SolverError.
   */
  class TimeStepper
  {
  public:
    virtual ~TimeStepper() = default;

    /**
     * Advance by @p dt. @p wanted is the increment the loop aimed at (dt is shorter when it
     * was cut to land on an output time); a stepper that controls its increment compares the
     * two before growing it.
     */
    virtual StepReport
    step(double dt, double wanted) = 0;

    /**
     * Everything the next increments depend on (the state, the integrator's history, the
     * decisions it keeps, such as the point at which its kept iteration matrix was formed),
     * so that a run restarted from it continues bit for bit (doc/outputs.md).
     */
    virtual void
    save(Checkpoint &checkpoint) const = 0;
    /** Take the state back from @p checkpoint, after the stepper was set up as for t = 0. */
    virtual void
    load(const Checkpoint &checkpoint) = 0;
  };
} // namespace flexmbd
