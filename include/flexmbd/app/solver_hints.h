#pragma once

#include <flexmbd/base/input_error.h>

#include <map>
#include <string>

namespace flexmbd
{
  /**
   * The entries of an analysis that may cure each kind of solver failure, as the text that
   * follows the message ("(Time integration/Minimum increment ...)"). The library's errors
   * name the physics and their kind; the analysis that read the input names the entry.
   */
  using SolverHints = std::map<SolverFailure, std::string>;

  /** @p e with the input file before its message and the hint for its kind after it. */
  inline SolverError
  with_hint(const std::string &file, const SolverError &e, const SolverHints &hints)
  {
    const auto hint = hints.find(e.kind());
    return SolverError(file + ": " + e.what() + (hint == hints.end() ? "" : hint->second),
                       e.kind());
  }
} // namespace flexmbd
