#include <flexmbd/base/interruption.h>
#include <flexmbd/base/root_process.h>

#include <csignal>

namespace flexmbd
{
  namespace
  {
    volatile std::sig_atomic_t received = 0;
    struct sigaction           previous_int, previous_term;

    extern "C" void
    note_signal(const int signal)
    {
      if (received != 0)
        {
          // The second signal: the default action, at once (async-signal-safe calls only).
          struct sigaction action = {};
          action.sa_handler       = SIG_DFL;
          sigemptyset(&action.sa_mask);
          sigaction(signal, &action, nullptr);
          raise(signal);
          return;
        }
      received = signal;
    }
  } // namespace

  InterruptionGuard::InterruptionGuard()
  {
    received                = 0;
    struct sigaction action = {};
    action.sa_handler       = note_signal;
    sigemptyset(&action.sa_mask);
    sigaction(SIGINT, &action, &previous_int);
    sigaction(SIGTERM, &action, &previous_term);
  }

  InterruptionGuard::~InterruptionGuard()
  {
    sigaction(SIGINT, &previous_int, nullptr);
    sigaction(SIGTERM, &previous_term, nullptr);
  }

  int
  InterruptionGuard::pending()
  {
    // mpirun passes a signal to every rank, at slightly different times: the ranks agree on
    // it (collectively), so they all stop at the same increment.
    if (is_distributed(MPI_COMM_WORLD))
      return dealii::Utilities::MPI::max(static_cast<int>(received), MPI_COMM_WORLD);
    return received;
  }

  std::string
  signal_name(const int signal)
  {
    if (signal == SIGINT)
      return "SIGINT";
    if (signal == SIGTERM)
      return "SIGTERM";
    return "signal " + std::to_string(signal);
  }
} // namespace flexmbd
