#pragma once

// Minimal checks for the unit tests: print every compared quantity, count failures.

#include <cmath>
#include <iostream>
#include <string>

namespace test
{
  inline int failures = 0;

  /** |value - expected| <= tolerance * max(|expected|, floor); prints either way. */
  inline void
  check_close(const std::string &what,
              double             value,
              double             expected,
              double             relative_tolerance,
              double             floor = 1e-300)
  {
    const double error = std::abs(value - expected) / std::max(std::abs(expected), floor);
    const bool   ok    = error <= relative_tolerance && std::isfinite(value);
    std::cout << (ok ? "  ok    " : "  FAIL  ") << what << ": " << value << " (expected "
              << expected << ", relative error " << error << ", tolerance " << relative_tolerance
              << ")\n";
    if (!ok)
      ++failures;
  }

  /** value <= bound. */
  inline void
  check_below(const std::string &what, double value, double bound)
  {
    const bool ok = value <= bound && std::isfinite(value);
    std::cout << (ok ? "  ok    " : "  FAIL  ") << what << ": " << value << " (bound " << bound
              << ")\n";
    if (!ok)
      ++failures;
  }

  inline int
  result()
  {
    std::cout << (failures == 0 ? "all checks passed" : "checks FAILED: ")
              << (failures ? std::to_string(failures) : "") << '\n';
    return failures == 0 ? 0 : 1;
  }
} // namespace test
