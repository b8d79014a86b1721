#pragma once

#include <deal.II/base/tensor.h>
#include <deal.II/lac/vector.h>

namespace flexmbd
{
  using dealii::Tensor;
  using dealii::Vector;

  /** Where a body is: frame origin R (global), frame rotation A, modal coordinates eta. */
  struct BodyPose
  {
    Tensor<1, 3>   R;
    Tensor<2, 3>   A;
    Vector<double> eta;
  };
} // namespace flexmbd
