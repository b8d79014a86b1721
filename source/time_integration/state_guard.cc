#include <flexmbd/time_integration/state_guard.h>

#include <cmath>
#include <cstdlib>
#include <limits>

namespace flexmbd
{
  namespace
  {
    /** The time of the test hook (infinity: off), read once. */
    double
    poison_time()
    {
      static const double t = []() {
        const char *hook = std::getenv("FLEXMBD_TEST_NON_FINITE_AT_TIME");
        return hook ? std::strtod(hook, nullptr) : std::numeric_limits<double>::infinity();
      }();
      return t;
    }
  } // namespace

  std::string
  non_finite_state(const double                                                         time,
                   const std::vector<std::pair<std::string, dealii::Vector<double> *>> &fields)
  {
    static bool poisoned = false;
    if (!poisoned && time >= poison_time() && !fields.empty() && fields[0].second->size() > 0)
      {
        (*fields[0].second)[0] = std::numeric_limits<double>::quiet_NaN();
        poisoned               = true;
      }
    for (const auto &[name, values] : fields)
      for (unsigned int i = 0; i < values->size(); ++i)
        if (!std::isfinite((*values)[i]))
          return "the " + name + " is not finite at DoF " + std::to_string(i);
    return "";
  }
} // namespace flexmbd
