#include <deal.II/base/mpi.h>

#include <flexmbd/base/test_hooks.h>
#include <flexmbd/time_integration/state_guard.h>

#include <cmath>
#include <limits>

namespace flexmbd
{
  namespace
  {
    bool poisoned = false; ///< the test hook poisons one candidate only
  }                        // namespace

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

  std::string
  non_finite_state(const std::initializer_list<std::pair<const char *, const FieldVector *>> fields)
  {
    for (const auto &[name, values] : fields)
      {
        // The lowest global DoF that is not finite, over all ranks.
        const auto         first = values->get_partitioner()->local_range().first;
        unsigned long long found = std::numeric_limits<unsigned long long>::max();
        for (unsigned int i = 0; i < values->locally_owned_size(); ++i)
          if (!std::isfinite(values->local_element(i)))
            {
              found = first + i;
              break;
            }
        found = dealii::Utilities::MPI::min(found, values->get_mpi_communicator());
        if (found != std::numeric_limits<unsigned long long>::max())
          return std::string("the ") + name + " is not finite at DoF " + std::to_string(found);
      }
    return "";
  }

  bool
  poison_for_test(const double time, dealii::Vector<double> &candidate)
  {
    if (poisoned || time < test_hooks::non_finite_at_time() || candidate.size() == 0)
      return false;
    candidate[0] = std::numeric_limits<double>::quiet_NaN();
    poisoned     = true;
    return true;
  }

  bool
  poison_for_test(const double time, FieldVector &candidate)
  {
    if (poisoned || time < test_hooks::non_finite_at_time() || candidate.size() == 0)
      return false;
    if (candidate.in_local_range(0))
      candidate(0) = std::numeric_limits<double>::quiet_NaN();
    poisoned = true;
    return true;
  }
} // namespace flexmbd
