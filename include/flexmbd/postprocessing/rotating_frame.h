#pragma once

#include <deal.II/base/tensor.h>

#include <functional>

namespace flexmbd
{
  using dealii::Tensor;

  /**
   * A frame that turns about a fixed axis e through a fixed centre c by a prescribed angle
   * theta_p(t): the frame of a motion-driven joint (doc/outputs.md, Rotating frame). A probe's
   * displacement seen in it (doc/theory.md, Sec. 6, "Rotating frame of a driver"),
   *
   *   u_frame = R(theta_p(t))^T (x - c) - (X - c),
   *
   * is the probe's elastic motion relative to the driven rigid rotation, with components along
   * the global axes of the reference configuration: zero for a body that turns rigidly with the
   * driver, however far (no wrapping, the angle is used as it is).
   */
  class RotatingFrame
  {
  public:
    /** @p axis is normalized here; @p angle gives theta_p(t) in rad. */
    RotatingFrame(const Tensor<1, 3>           &centre,
                  const Tensor<1, 3>           &axis,
                  std::function<double(double)> angle);

    /** u_frame of a point at @p x (current) with reference position @p X at time @p t. */
    Tensor<1, 3>
    displacement(const Tensor<1, 3> &x, const Tensor<1, 3> &X, double t) const;

    /** theta_p(t) (rad). */
    double
    angle(const double t) const
    {
      return theta(t);
    }

    /** R(phi)^T v: @p v turned by -phi about e (Rodrigues' formula). */
    Tensor<1, 3>
    rotate_back(const Tensor<1, 3> &v, double phi) const;

  private:
    Tensor<1, 3>                  c, e;
    std::function<double(double)> theta;
  };
} // namespace flexmbd
