#pragma once

#include <vector>

namespace flexmbd
{
  /**
   * Damping ratios of a reduced body's orthonormal modes: 0 for the first @p n_rigid (rigid)
   * modes; for the flexible ones @p ratio, or, when @p ratio < 0, Adams/Flex's default table
   * by frequency: 0.01 below 100 Hz, 0.1 up to 1000 Hz, 1 above.
   */
  std::vector<double>
  modal_damping_ratios(const std::vector<double> &frequencies_hz,
                       unsigned int               n_rigid,
                       double                     ratio);
} // namespace flexmbd
