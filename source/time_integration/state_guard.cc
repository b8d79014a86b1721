#include <flexmbd/time_integration/state_guard.h>

#include <cmath>
#include <cstdlib>
#include <limits>

namespace flexmbd
{
  std::string
  non_finite_state(
      const std::initializer_list<std::pair<const char *, const dealii::Vector<double> *>> fields)
  {
    for (const auto &[name, values] : fields)
      for (unsigned int i = 0; i < values->size(); ++i)
        if (!std::isfinite((*values)[i]))
          return std::string("the ") + name + " is not finite at DoF " + std::to_string(i);
    return "";
  }

  bool
  poison_for_test(const double time, dealii::Vector<double> &candidate)
  {
    static const double at = []() {
      const char *hook = std::getenv("FLEXMBD_TEST_NON_FINITE_AT_TIME");
      return hook ? std::strtod(hook, nullptr) : std::numeric_limits<double>::infinity();
    }();
    static bool poisoned = false;
    if (poisoned || time < at || candidate.size() == 0)
      return false;
    candidate[0] = std::numeric_limits<double>::quiet_NaN();
    poisoned     = true;
    return true;
  }
} // namespace flexmbd
