#pragma once

#include <flexmbd/base/wall_clock.h>

#include <chrono>

namespace flexmbd
{
  /**
   * Wall time this rank spends in the MPI exchanges of the FE fields: ghost updates, the
   * compress(add) of assembled forces and matrices, and the reductions of sums and maxima
   * (doc/parallel.md). It includes the wait for the slowest rank, so the difference between
   * ranks shows the load imbalance. Reported in run_info.json as communication_seconds.
   */
  class CommunicationClock
  {
  public:
    /** Adds its lifetime to the total. */
    class Scope
    {
    public:
      Scope()
          : start(std::chrono::steady_clock::now())
      {
      }
      ~Scope()
      {
        total() += seconds_since(start);
      }
      Scope(const Scope &) = delete;
      Scope &
      operator=(const Scope &) = delete;

    private:
      std::chrono::steady_clock::time_point start;
    };

    /** Seconds so far, on this rank. */
    static double
    seconds()
    {
      return total();
    }

  private:
    static double &
    total()
    {
      static double sum = 0.0;
      return sum;
    }
  };
} // namespace flexmbd
