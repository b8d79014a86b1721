#pragma once

#include <deal.II/base/tensor.h>

namespace flexmbd
{
  /** A load on an interface of a body: force and moment, in the body's frame axes. */
  struct InterfaceLoad
  {
    dealii::Tensor<1, 3> force, moment;
  };
} // namespace flexmbd
