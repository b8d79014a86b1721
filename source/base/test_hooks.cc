#include <flexmbd/base/test_hooks.h>

#include <chrono>
#include <csignal>
#include <cstdlib>
#include <limits>
#include <string>
#include <thread>

// FLEXMBD_TEST_HOOKS is defined (0 or 1) for this file only, by the CMake option of that name:
// no other translation unit sees it, so switching it recompiles this file alone.
#ifndef FLEXMBD_TEST_HOOKS
#define FLEXMBD_TEST_HOOKS 0
#endif

namespace flexmbd
{
  namespace test_hooks
  {
    namespace
    {
      /** The value of @p name in the environment, or nullptr (always, without the hooks). */
      const char *
      variable(const char *name)
      {
        return FLEXMBD_TEST_HOOKS ? std::getenv(name) : nullptr;
      }

      /** FLEXMBD_TEST_SIGNAL_AT_INCREMENT, parsed once. */
      struct SignalHook
      {
        unsigned int increment = 0; ///< 0: off
        int          signal    = SIGTERM;
        bool         twice     = false;

        SignalHook()
        {
          const char *hook = variable("FLEXMBD_TEST_SIGNAL_AT_INCREMENT");
          if (hook == nullptr)
            return;
          const std::string h(hook);
          increment = static_cast<unsigned int>(std::strtoul(h.c_str(), nullptr, 10));
          if (h.find(":INT") != std::string::npos)
            signal = SIGINT;
          twice = h.find(":TWICE") != std::string::npos;
        }
      };

      const SignalHook &
      signal_hook()
      {
        static const SignalHook hook;
        return hook;
      }
    } // namespace

    double
    non_finite_at_time()
    {
      static const double at = []() {
        const char *hook = variable("FLEXMBD_TEST_NON_FINITE_AT_TIME");
        return hook ? std::strtod(hook, nullptr) : std::numeric_limits<double>::infinity();
      }();
      return at;
    }

    void
    after_accepted_increment(const unsigned int increment)
    {
      static const double pause = []() {
        const char *hook = variable("FLEXMBD_TEST_PAUSE_PER_INCREMENT");
        return hook ? std::strtod(hook, nullptr) : 0.0;
      }();
      if (pause > 0.0)
        std::this_thread::sleep_for(std::chrono::duration<double>(pause));
      const SignalHook &hook = signal_hook();
      if (hook.increment == 0 || hook.increment != increment)
        return;
      for (int k = 0; k < (hook.twice ? 2 : 1); ++k)
        std::raise(hook.signal);
    }
  } // namespace test_hooks
} // namespace flexmbd
