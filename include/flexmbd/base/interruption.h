#pragma once

#include <stdexcept>
#include <string>

namespace flexmbd
{
  /**
   * SIGINT and SIGTERM while a time loop runs (doc/outputs.md, "Signals and exit codes"): the
   * first signal is only noted, and the loop ends its current increment, writes a checkpoint
   * and the outputs, and throws Interrupted; a second signal ends the process at once with the
   * signal's default action (every output file is still whole: rows and files are written in
   * one piece). Outside a time loop the signals keep their default action.
   */
  class InterruptionGuard
  {
  public:
    /** Catch SIGINT and SIGTERM until destroyed. */
    InterruptionGuard();
    ~InterruptionGuard();
    InterruptionGuard(const InterruptionGuard &) = delete;
    InterruptionGuard &
    operator=(const InterruptionGuard &) = delete;

    /** The signal received (0: none). */
    static int
    pending();
  };

  /** The run ended on a signal after writing a checkpoint; main exits with 128 + signal. */
  class Interrupted : public std::runtime_error
  {
  public:
    Interrupted(int signal, const std::string &message)
        : std::runtime_error(message)
        , signal(signal)
    {
    }
    int signal;
  };

  /** "SIGINT", "SIGTERM", or the number. */
  std::string
  signal_name(int signal);
} // namespace flexmbd
