#include <flexmbd/app/analysis.h>
#include <flexmbd/app/finite_element_model.h>

namespace flexmbd
{
  void
  Analysis::print_summary(std::ostream &out) const
  {
    finite_element_model().print_summary(out);
  }
} // namespace flexmbd
