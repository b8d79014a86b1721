#pragma once

namespace flexmbd
{
  /** When the next VTU frame is due: at t = 0 and every @p interval after (0: never). */
  class FrameSchedule
  {
  public:
    explicit FrameSchedule(const double interval = 0.0)
        : interval(interval)
    {
    }

    /** Whether a frame is due at @p t; if so, the next one is scheduled. */
    bool
    take(const double t)
    {
      if (interval <= 0.0 || t < next - 1e-9 * interval)
        return false;
      while (next <= t + 1e-9 * interval)
        next += interval;
      return true;
    }

    /** The time the next frame is due (s); a restart sets it back. */
    double
    next_time() const
    {
      return next;
    }
    void
    set_next_time(const double t)
    {
      next = t;
    }

  private:
    double interval;
    double next = 0.0;
  };
} // namespace flexmbd
