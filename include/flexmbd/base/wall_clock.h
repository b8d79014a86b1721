#pragma once

#include <chrono>

namespace flexmbd
{
  /** Wall seconds since @p start (timings in run_info.json and the progress lines). */
  inline double
  seconds_since(const std::chrono::steady_clock::time_point start)
  {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }
} // namespace flexmbd
