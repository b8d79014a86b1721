#pragma once

// A rotation given in degrees about an axis (normalized here), for unit tests that turn bodies.

#include <deal.II/base/tensor.h>
#include <deal.II/physics/transformations.h>

#include <cmath>

namespace test
{
  inline dealii::Tensor<2, 3>
  rotation(const double degrees, dealii::Tensor<1, 3> axis)
  {
    axis /= axis.norm();
    return dealii::Physics::Transformations::Rotations::rotation_matrix_3d(axis,
                                                                           degrees * M_PI / 180.0);
  }
} // namespace test
