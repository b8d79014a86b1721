#pragma once

#include <stdexcept>
#include <string>

namespace flexmbd
{
  /**
   * An error the user can cause and fix: a bad entry in a .prm file, a missing mesh, a wrong
   * name. The message names the file and the entry at fault; the program prints it and exits
   * with a non-zero code, without a stack trace.
   */
  class InputError : public std::runtime_error
  {
  public:
    explicit InputError(const std::string &message)
        : std::runtime_error(message)
    {
    }
  };

  /**
   * A failure of the computation itself (Newton diverged, the increment fell below its minimum,
   * the energy blew up). Reported like an InputError, with what was written kept.
   */
  class SolverError : public std::runtime_error
  {
  public:
    explicit SolverError(const std::string &message)
        : std::runtime_error(message)
    {
    }
  };

  /** Throw an InputError with @p message unless @p condition holds. */
  inline void
  check_input(const bool condition, const std::string &message)
  {
    if (!condition)
      throw InputError(message);
  }
} // namespace flexmbd
