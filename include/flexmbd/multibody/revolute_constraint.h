#pragma once

#include <flexmbd/loads/amplitude.h>
#include <flexmbd/multibody/floating_frame_body.h>

#include <memory>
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
   * small modal rotation: the kinematics of each face's InterfaceMarker. A motion driver (an Adams
   * MOTION) adds a sixth, rheonomic equation: the rotation theta of face a relative to face b about
   * the axis (angle()) follows theta_p(t) = value x A(t), w_a(h) . (-sin theta_p w_b(h) + cos
   * theta_p w_b(k)) = sin(theta - theta_p) = 0, smooth through any number of turns (doc/theory.md
   * Eq. 38). The Jacobian B of all equations, with respect to the virtual displacements (dR, dpi,
   * deta) of each body, is exact.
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

    /** The most equations of a joint: 3 point, 2 axis, 1 driver. */
    static constexpr unsigned int max_equations = 6;
    /** Index of the driver's equation among the joint's. */
    static constexpr unsigned int drive_equation = 5;

    /** Make the joint a motion driver: theta_p(t) = @p value (rad) x @p amplitude(t). */
    void
    drive(double value, std::shared_ptr<const Amplitude> amplitude);
    bool
    is_driven() const
    {
      return amplitude != nullptr;
    }
    /** 5, or 6 for a driven joint. */
    unsigned int
    n_equations() const
    {
      return is_driven() ? 6 : 5;
    }
    /** theta_p(t) (rad; 0 for a joint without a driver). */
    double
    driven_angle(double t) const;
    /** theta_p'(t) and theta_p''(t), by differences of the amplitude (central, steps 1e-6 s
     *  and 1e-5 s, the second with Richardson's extrapolation: exact for an amplitude that
     *  is only C^2 at a corner, as the smooth step at its ends). */
    void
    driven_rates(double t, double &rate, double &acceleration) const;

    /** Phi (n_equations()) at time @p t and its Jacobian rows, written at @p row of @p B
     *  (columns: velocities). */
    void
    evaluate(double                                t,
             const std::vector<FloatingFrameBody> &bodies,
             const std::vector<BodyPose>          &poses,
             const std::vector<unsigned int>      &offsets,
             double                               *phi,
             FullMatrix<double>                   &B,
             unsigned int                          row) const
    {
      evaluate_at_angle(driven_angle(t), bodies, poses, offsets, phi, B, row);
    }
    /** The same at a given driven angle @p theta_p. Since Phi_6 is linear in
     *  (sin theta_p, cos theta_p), its derivative in theta_p is Phi_6 at theta_p + pi/2 (and
     *  the second derivative -Phi_6): the drivers' time derivatives at fixed q are exact. */
    void
    evaluate_at_angle(double                                theta_p,
                      const std::vector<FloatingFrameBody> &bodies,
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

    /**
     * The gradients of the joint's equations with respect to the small rotation theta (frame
     * axes) of each face, which enters the vectors a face carries as w(c) = A (c + theta x c):
     * rows 3 .. n_equations() - 1 of @p on_a and @p on_b (rows 0..2, the point equations, do
     * not depend on theta: 0). @p on_b is 0 for the ground.
     */
    void
    rotation_gradients(double                                t,
                       const std::vector<FloatingFrameBody> &bodies,
                       const std::vector<BodyPose>          &poses,
                       std::vector<Tensor<1, 3>>            &on_a,
                       std::vector<Tensor<1, 3>>            &on_b) const;

  private:
    /** The vectors face b carries now: w_b(h), w_b(k), the ground's h and k. */
    void
    carried_by_b(const std::vector<FloatingFrameBody> &bodies,
                 const std::vector<BodyPose>          &poses,
                 Tensor<1, 3>                         &wh,
                 Tensor<1, 3>                         &wk) const;

    std::string                      joint_name;
    End                              a, b;
    Tensor<1, 3>                     e, h, k, ground;
    double                           driven_rotation = 0.0;
    std::shared_ptr<const Amplitude> amplitude; ///< null: no driver
  };

} // namespace flexmbd
