#pragma once

#include <flexmbd/multibody/floating_frame_body.h>

#include <string>
#include <vector>

namespace flexmbd
{
  /**
   * A revolute joint of the multibody model as five holonomic constraints on the interface
   * coordinates of two bodies (or of one body and the ground), doc/theory.md Sec. 10:
   *  - the faces' mean points coincide, x_a - x_b = 0 (3 equations);
   *  - the axis e carried by face a stays normal to two in-plane vectors h, k carried by face b,
   *    w_a(e) . w_b(h) = 0 and w_a(e) . w_b(k) = 0,
   * where a face carries a vector c as w(c) = A (c + theta x c), theta = Phi_r eta the face's
   * small modal rotation: the same face functionals the FE joints and the Craig–Bampton
   * boundary coordinates use. Their Jacobian B, with respect to the virtual displacements
   * (dR, dpi, deta) of each body, is exact.
   */
  class RevoluteConstraint
  {
  public:
    /** One side: a body and one of its interfaces; body = -1 is the ground. */
    struct End
    {
      int          body = -1;
      unsigned int face = 0;
    };

    RevoluteConstraint(const std::string  &name,
                       End                 a,
                       End                 b,
                       const Tensor<1, 3> &axis,
                       const Tensor<1, 3> &ground_point);

    static constexpr unsigned int n_equations = 5;

    /** Phi (5) and its Jacobian rows, written at @p row of @p B (columns: velocities). */
    void
    evaluate(const std::vector<FloatingFrameBody> &bodies,
             const std::vector<BodyPose>          &poses,
             const std::vector<unsigned int>      &offsets,
             double                               *phi,
             FullMatrix<double>                   &B,
             unsigned int                          row) const;

    const std::string &
    name() const
    {
      return joint_name;
    }
    const End &
    end_a() const
    {
      return a;
    }
    const End &
    end_b() const
    {
      return b;
    }
    /** |x_a - x_b| */
    double
    gap(const std::vector<FloatingFrameBody> &bodies, const std::vector<BodyPose> &poses) const;
    /** |w_a(e) x w_b(e)|: the axes' misalignment (rad). */
    double
    tilt(const std::vector<FloatingFrameBody> &bodies, const std::vector<BodyPose> &poses) const;
    /** Rotation of face a relative to face b about the axis, in (-pi, pi]. */
    double
    angle(const std::vector<FloatingFrameBody> &bodies, const std::vector<BodyPose> &poses) const;

  private:
    std::string  joint_name;
    End          a, b;
    Tensor<1, 3> e, h, k, ground;
  };

  /** Face kinematics of a body: mean point and carried vectors, with their derivatives. */
  namespace face_kinematics
  {
    /** x = R + A (offset + Phi_t eta) */
    Tensor<1, 3>
    point(const FloatingFrameBody::Interface &face, const BodyPose &pose);
    /** w(c) = A (c + theta x c), theta = Phi_r eta */
    Tensor<1, 3>
    vector(const FloatingFrameBody::Interface &face, const BodyPose &pose, const Tensor<1, 3> &c);
  } // namespace face_kinematics
} // namespace flexmbd
