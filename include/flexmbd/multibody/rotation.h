#pragma once

#include <deal.II/base/tensor.h>

#include <array>
#include <cmath>

namespace flexmbd
{
  /**
   * Finite rotations of the multibody solver's body frames: the skew matrix, the exponential map
   * of SO(3) (Rodrigues' formula, for the Lie-group HHT update A <- A exp(theta~)) and Euler
   * parameters (for the BDF, which needs the orientation in a vector space). Conventions as in
   * Shabana, "Dynamics of Multibody Systems" (3rd ed., Ch. 7): p = (e0, e1, e2, e3), the body-
   * frame angular velocity omega = 2 G(p) p', G = [-e, -e~ + e0 I].
   */
  namespace rotation
  {
    using dealii::Tensor;

    /** a~ with a~ b = a x b. */
    inline Tensor<2, 3>
    skew(const Tensor<1, 3> &a)
    {
      Tensor<2, 3> s;
      s[0][1] = -a[2];
      s[0][2] = a[1];
      s[1][0] = a[2];
      s[1][2] = -a[0];
      s[2][0] = -a[1];
      s[2][1] = a[0];
      return s;
    }

    /** exp(theta~): the rotation by |theta| about theta. */
    inline Tensor<2, 3>
    exp(const Tensor<1, 3> &theta)
    {
      const double angle = theta.norm();
      const auto   S     = skew(theta);
      // sin(x)/x and (1 - cos x)/x^2 by their series near 0 (no cancellation).
      const double a = angle < 1e-4 ? 1.0 - angle * angle / 6.0 : std::sin(angle) / angle;
      const double b =
          angle < 1e-4 ? 0.5 - angle * angle / 24.0 : (1.0 - std::cos(angle)) / (angle * angle);
      Tensor<2, 3> R = a * S + b * (S * S);
      for (unsigned int i = 0; i < 3; ++i)
        R[i][i] += 1.0;
      return R;
    }

    /** The rotation matrix of Euler parameters p (normalized here, so any p != 0 will do). */
    inline Tensor<2, 3>
    from_euler_parameters(const std::array<double, 4> &q)
    {
      const double n  = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
      const double e0 = q[0] / n, e1 = q[1] / n, e2 = q[2] / n, e3 = q[3] / n;
      Tensor<2, 3> A;
      A[0][0] = 1 - 2 * (e2 * e2 + e3 * e3);
      A[0][1] = 2 * (e1 * e2 - e0 * e3);
      A[0][2] = 2 * (e1 * e3 + e0 * e2);
      A[1][0] = 2 * (e1 * e2 + e0 * e3);
      A[1][1] = 1 - 2 * (e1 * e1 + e3 * e3);
      A[1][2] = 2 * (e2 * e3 - e0 * e1);
      A[2][0] = 2 * (e1 * e3 - e0 * e2);
      A[2][1] = 2 * (e2 * e3 + e0 * e1);
      A[2][2] = 1 - 2 * (e1 * e1 + e2 * e2);
      return A;
    }

    /** G(p) (3 x 4), row-major: omega_body = 2 G p'. */
    inline std::array<std::array<double, 4>, 3>
    euler_parameter_G(const std::array<double, 4> &q)
    {
      const double e0 = q[0], e1 = q[1], e2 = q[2], e3 = q[3];
      return {{{{-e1, e0, e3, -e2}}, {{-e2, -e3, e0, e1}}, {{-e3, e2, -e1, e0}}}};
    }
  } // namespace rotation
} // namespace flexmbd
