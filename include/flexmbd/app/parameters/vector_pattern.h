#pragma once

#include <deal.II/base/patterns.h>

namespace flexmbd
{
  /** The pattern of a 3-vector entry: three numbers separated by commas ("0, 0, 1"). */
  inline dealii::Patterns::List
  vector_pattern()
  {
    return dealii::Patterns::List(dealii::Patterns::Double(), 3, 3, ",");
  }
} // namespace flexmbd
