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
   * What kind of failure a SolverError reports, so that the code which knows the input (app/)
   * can name the entry to change by the kind, never by the words of the message.
   */
  enum class SolverFailure
  {
    other,                 ///< nothing an entry is known to cure
    minimum_increment,     ///< a cutback would take the increment below its minimum
    unstable_increment,    ///< the explicit increment exceeds the stable one (energy, inversion)
    dependent_constraints, ///< the joint equations are dependent: none was dropped as redundant
    error_tolerance,       ///< an error-controlled integrator failed at its smallest step
  };

  /**
   * A failure of the computation itself (Newton diverged, the increment fell below its minimum,
   * the energy blew up). Reported like an InputError, with what was written kept.
   */
  class SolverError : public std::runtime_error
  {
  public:
    explicit SolverError(const std::string  &message,
                         const SolverFailure failure = SolverFailure::other)
        : std::runtime_error(message)
        , failure(failure)
    {
    }

    /** The kind of failure (SolverFailure::other unless the thrower knows better). */
    SolverFailure
    kind() const
    {
      return failure;
    }

  private:
    SolverFailure failure;
  };

  /** Throw an InputError with @p message unless @p condition holds. */
  inline void
  check_input(const bool condition, const std::string &message)
  {
    if (!condition)
      throw InputError(message);
  }
} // namespace flexmbd
