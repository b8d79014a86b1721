#pragma once

#include <deal.II/lac/vector.h>

#include <flexmbd/base/field_vector.h>

#include <initializer_list>
#include <string>
#include <utility>

namespace flexmbd
{
  /**
   * The NaN/Inf guard every integrator applies to a candidate state before it accepts it
   * (doc/outputs.md): "" when every value of @p fields is finite, otherwise what is not, as
   * "the velocity is not finite at DoF 17". A state that is not finite is never accepted: the
   * run stops with the last good state saved.
   *
   * The distributed version is collective: every rank gets the same answer (the lowest DoF
   * that is not finite), so all ranks stop together.
   */
  std::string
  non_finite_state(
      std::initializer_list<std::pair<const char *, const dealii::Vector<double> *>> fields);
  std::string
  non_finite_state(std::initializer_list<std::pair<const char *, const FieldVector *>> fields);

  /**
   * Test hook (base/test_hooks.h, for the tests only): with FLEXMBD_TEST_NON_FINITE_AT_TIME = t
   * in the environment, the first value of @p candidate is made NaN in the first candidate at or
   * after t. Returns whether it was (on every rank alike). Without FLEXMBD_TEST_HOOKS, never.
   */
  bool
  poison_for_test(double time, dealii::Vector<double> &candidate);
  bool
  poison_for_test(double time, FieldVector &candidate);
} // namespace flexmbd
