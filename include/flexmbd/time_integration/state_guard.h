#pragma once

#include <deal.II/lac/vector.h>

#include <string>
#include <utility>
#include <vector>

namespace flexmbd
{
  /**
   * The NaN/Inf guard every integrator applies to a candidate state before it accepts it
   * (doc/outputs.md): "" when every value of @p fields is finite, otherwise what is not, as
   * "the velocity is not finite at DoF 17". A state that is not finite is never accepted: the
   * run stops with the last good state saved.
   *
   * Test hook: with FLEXMBD_TEST_NON_FINITE_AT_TIME = t in the environment, the first value of
   * the first field of the first candidate at or after t is made NaN.
   */
  std::string
  non_finite_state(double                                                               time,
                   const std::vector<std::pair<std::string, dealii::Vector<double> *>> &fields);
} // namespace flexmbd
