#pragma once

#include <string>

namespace flexmbd
{
  class Checkpoint;

  /**
   * Owns simulated time, the current increment and when output is due (Lethe's
   * SimulationControl). The main loop reads `while (!time_control.is_finished()) ...`.
   *
   * Output is due at every multiple of the output interval; an increment that would step over
   * one is shortened to land on it, so history rows fall on the requested times exactly.
   */
  class TimeControl
  {
  public:
    /**
     * @param end_time       simulated end time (s)
     * @param initial_increment first increment (s)
     * @param output_interval time between output rows (s); 0: every increment
     */
    TimeControl(double end_time, double initial_increment, double output_interval);

    double
    time() const
    {
      return current_time;
    }
    bool
    is_finished() const;

    /** The increment to try next: the wanted one, cut to land on output times and the end. */
    double
    next_increment() const;

    /** The increment the integrator would like next time (after growth or cutback). */
    void
    set_wanted_increment(double dt)
    {
      wanted_increment = dt;
    }
    double
    wanted() const
    {
      return wanted_increment;
    }

    /** Accept an increment of @p dt; returns true when output is due at the new time. */
    bool
    advance(double dt);

    unsigned int
    n_increments() const
    {
      return increment_count;
    }

    /** Time, increment count, wanted increment and output times, under @p prefix. The end time
     *  is the input's: a restart may go on to a later one. */
    void
    save(Checkpoint &checkpoint, const std::string &prefix) const;
    void
    load(const Checkpoint &checkpoint, const std::string &prefix);

  private:
    double       end_time;
    double       wanted_increment;
    double       output_interval;
    double       current_time    = 0.0;
    double       next_output     = 0.0;
    unsigned int output_count    = 1; ///< next_output = output_count * interval, no drift
    unsigned int increment_count = 0;
  };
} // namespace flexmbd
