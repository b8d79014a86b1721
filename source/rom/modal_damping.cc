#include <flexmbd/rom/modal_damping.h>

namespace flexmbd
{
  std::vector<double>
  modal_damping_ratios(const std::vector<double> &frequencies_hz,
                       const unsigned int         n_rigid,
                       const double               ratio)
  {
    std::vector<double> damping;
    for (unsigned int k = 0; k < frequencies_hz.size(); ++k)
      {
        const double f = frequencies_hz[k];
        damping.push_back(k < n_rigid    ? 0.0
                          : ratio >= 0.0 ? ratio
                          : f < 100.0    ? 0.01
                          : f < 1000.0   ? 0.1
                                         : 1.0);
      }
    return damping;
  }
} // namespace flexmbd
