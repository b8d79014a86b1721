#pragma once

// Test fields shared by the unit tests: a large motion (a rotation of a stretched, sheared
// block) and a velocity field with shear.
#include <deal.II/base/function.h>
#include <deal.II/physics/transformations.h>

#include <cmath>

namespace test
{
  using dealii::Function;
  using dealii::Point;
  using dealii::Tensor;

  // A 40 degree rotation about (0, 0.6, 0.8) of a bent and stretched block (large motion).
  class LargeMotion : public Function<3>
  {
  public:
    LargeMotion()
        : Function<3>(3)
    {
    }
    double
    value(const Point<3> &X, const unsigned int c) const override
    {
      const Tensor<2, 3> R = dealii::Physics::Transformations::Rotations::rotation_matrix_3d(
          Tensor<1, 3>({0.0, 0.6, 0.8}), 40.0 * M_PI / 180.0);
      Tensor<1, 3> x = X;
      x[0] += 0.02 * X[0] + 1e-4 * X[1] * X[1];
      x[1] += 0.01 * std::sin(X[0] / 20.0) * X[2];
      return (R * x - Tensor<1, 3>(X))[c];
    }
  };

  class SomeVelocity : public Function<3>
  {
  public:
    SomeVelocity()
        : Function<3>(3)
    {
    }
    double
    value(const Point<3> &X, const unsigned int c) const override
    {
      return c == 0 ? 30.0 * std::cos(X[1] / 7.0) : (c == 1 ? 5.0 * X[2] : -2.0 * X[0]);
    }
  };
} // namespace test
