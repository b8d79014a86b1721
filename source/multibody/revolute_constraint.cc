#include <flexmbd/multibody/revolute_constraint.h>

#include <cmath>

namespace flexmbd
{
  RevoluteConstraint::RevoluteConstraint(const std::string  &name,
                                         const End           a,
                                         const End           b,
                                         const Tensor<1, 3> &axis,
                                         const Tensor<1, 3> &ground_point)
      : joint_name(name)
      , a(a)
      , b(b)
      , e(axis / axis.norm())
      , ground(ground_point)
  {
    // h, k: any two unit vectors completing e to a right-handed frame.
    Tensor<1, 3> trial;
    trial[std::abs(e[0]) < 0.9 ? 0 : 1] = 1.0;
    h                                   = trial - (trial * e) * e;
    h /= h.norm();
    k = cross_product_3d(e, h);
  }

  void
  RevoluteConstraint::drive(const double value, std::shared_ptr<const Amplitude> a)
  {
    driven_rotation = value;
    amplitude       = std::move(a);
  }

  double
  RevoluteConstraint::driven_angle(const double t) const
  {
    return is_driven() ? driven_rotation * amplitude->value(t) : 0.0;
  }

  void
  RevoluteConstraint::driven_rates(const double t, double &rate, double &acceleration) const
  {
    rate = acceleration = 0.0;
    if (!is_driven())
      return;
    // Truncation eps^2 theta_p^(3) / 6 of the first derivative; the second's round-off is
    // 1e-16 theta_p / eps^2, and 2 D(eps) - D(2 eps) cancels the first-order error that a
    // C^2 corner leaves in the central second difference D.
    const double eps1 = 1e-6, eps2 = 1e-5;
    const auto   A  = [&](const double s) { return driven_angle(s); };
    rate            = (A(t + eps1) - A(t - eps1)) / (2.0 * eps1);
    const double d1 = (A(t + eps2) - 2.0 * A(t) + A(t - eps2)) / (eps2 * eps2);
    const double d2 = (A(t + 2 * eps2) - 2.0 * A(t) + A(t - 2 * eps2)) / (4.0 * eps2 * eps2);
    acceleration    = 2.0 * d1 - d2;
  }

  void
  RevoluteConstraint::carried_by_b(const std::vector<FloatingFrameBody> &bodies,
                                   const std::vector<BodyPose>          &poses,
                                   Tensor<1, 3>                         &wh,
                                   Tensor<1, 3>                         &wk) const
  {
    wh = h;
    wk = k;
    if (b.body >= 0)
      {
        const auto &fb = bodies[b.body].interfaces()[b.face];
        wh             = fb.carried_vector(poses[b.body], h);
        wk             = fb.carried_vector(poses[b.body], k);
      }
  }

  void
  RevoluteConstraint::evaluate_at_angle(const double                          theta_p,
                                        const std::vector<FloatingFrameBody> &bodies,
                                        const std::vector<BodyPose>          &poses,
                                        const std::vector<unsigned int>      &offsets,
                                        double                               *phi,
                                        FullMatrix<double>                   &B,
                                        const unsigned int                    row) const
  {
    const auto  &fa = bodies[a.body].interfaces()[a.face];
    const auto  &pa = poses[a.body];
    Tensor<1, 3> xb = ground, wh, wk;
    carried_by_b(bodies, poses, wh, wk);
    if (b.body >= 0)
      xb = bodies[b.body].interfaces()[b.face].point(poses[b.body]);
    const Tensor<1, 3> gap_vector = fa.point(pa) - xb;
    const Tensor<1, 3> we         = fa.carried_vector(pa, e);
    for (unsigned int d = 0; d < 3; ++d)
      phi[d] = gap_vector[d];
    phi[3] = we * wh;
    phi[4] = we * wk;

    for (unsigned int r = 0; r < n_equations(); ++r)
      for (unsigned int c = 0; c < B.n(); ++c)
        B(row + r, c) = 0.0;
    fa.add_point_jacobian(pa, 1.0, B, row, offsets[a.body]);
    fa.add_carried_vector_jacobian(pa, e, wh, B, row + 3, offsets[a.body]);
    fa.add_carried_vector_jacobian(pa, e, wk, B, row + 4, offsets[a.body]);
    // The driver (Eq. 38): w_a(h) . d_b, d_b = -sin theta_p w_b(h) + cos theta_p w_b(k).
    const double       s = std::sin(theta_p), c = std::cos(theta_p);
    const Tensor<1, 3> wah = is_driven() ? fa.carried_vector(pa, h) : Tensor<1, 3>();
    if (is_driven())
      {
        phi[drive_equation] = wah * (-s * wh + c * wk);
        fa.add_carried_vector_jacobian(
            pa, h, -s * wh + c * wk, B, row + drive_equation, offsets[a.body]);
      }
    if (b.body >= 0)
      {
        const auto &fb = bodies[b.body].interfaces()[b.face];
        const auto &pb = poses[b.body];
        fb.add_point_jacobian(pb, -1.0, B, row, offsets[b.body]);
        fb.add_carried_vector_jacobian(pb, h, we, B, row + 3, offsets[b.body]);
        fb.add_carried_vector_jacobian(pb, k, we, B, row + 4, offsets[b.body]);
        if (is_driven())
          {
            fb.add_carried_vector_jacobian(
                pb, h, -s * wah, B, row + drive_equation, offsets[b.body]);
            fb.add_carried_vector_jacobian(
                pb, k, c * wah, B, row + drive_equation, offsets[b.body]);
          }
      }
  }

  void
  RevoluteConstraint::rotation_gradients(const double                          t,
                                         const std::vector<FloatingFrameBody> &bodies,
                                         const std::vector<BodyPose>          &poses,
                                         std::vector<Tensor<1, 3>>            &on_a,
                                         std::vector<Tensor<1, 3>>            &on_b) const
  {
    // d/dtheta [weight . A (c + theta x c)] = c x (A^T weight), the same rows as the dpi part
    // of add_vector_jacobian but with the carried vector c itself (a face's own rotation).
    on_a.assign(n_equations(), Tensor<1, 3>());
    on_b.assign(n_equations(), Tensor<1, 3>());
    const auto  &fa = bodies[a.body].interfaces()[a.face];
    const auto  &pa = poses[a.body];
    Tensor<1, 3> wh, wk;
    carried_by_b(bodies, poses, wh, wk);
    const Tensor<1, 3> we = fa.carried_vector(pa, e);
    const auto at = [](const BodyPose &p, const Tensor<1, 3> &w) { return transpose(p.A) * w; };
    on_a[3]       = cross_product_3d(e, at(pa, wh));
    on_a[4]       = cross_product_3d(e, at(pa, wk));
    const double       theta_p = driven_angle(t);
    const double       s = std::sin(theta_p), c = std::cos(theta_p);
    const Tensor<1, 3> wah = is_driven() ? fa.carried_vector(pa, h) : Tensor<1, 3>();
    if (is_driven())
      on_a[drive_equation] = cross_product_3d(h, at(pa, -s * wh + c * wk));
    if (b.body < 0)
      return;
    const auto &pb = poses[b.body];
    on_b[3]        = cross_product_3d(h, at(pb, we));
    on_b[4]        = cross_product_3d(k, at(pb, we));
    if (is_driven())
      on_b[drive_equation] =
          cross_product_3d(h, at(pb, -s * wah)) + cross_product_3d(k, at(pb, c * wah));
  }

  double
  RevoluteConstraint::gap(const std::vector<FloatingFrameBody> &bodies,
                          const std::vector<BodyPose>          &poses) const
  {
    const Tensor<1, 3> xb =
        b.body >= 0 ? bodies[b.body].interfaces()[b.face].point(poses[b.body]) : ground;
    return (bodies[a.body].interfaces()[a.face].point(poses[a.body]) - xb).norm();
  }

  double
  RevoluteConstraint::tilt(const std::vector<FloatingFrameBody> &bodies,
                           const std::vector<BodyPose>          &poses) const
  {
    const Tensor<1, 3> eb =
        b.body >= 0 ? bodies[b.body].interfaces()[b.face].carried_vector(poses[b.body], e) : e;
    return cross_product_3d(bodies[a.body].interfaces()[a.face].carried_vector(poses[a.body], e),
                            eb)
        .norm();
  }

  double
  RevoluteConstraint::angle(const std::vector<FloatingFrameBody> &bodies,
                            const std::vector<BodyPose>          &poses) const
  {
    const auto        &fa = bodies[a.body].interfaces()[a.face];
    const Tensor<1, 3> ha = fa.carried_vector(poses[a.body], h);
    Tensor<1, 3>       hb = h, eb = e;
    if (b.body >= 0)
      {
        const auto &fb = bodies[b.body].interfaces()[b.face];
        hb             = fb.carried_vector(poses[b.body], h);
        eb             = fb.carried_vector(poses[b.body], e);
      }
    return std::atan2(cross_product_3d(hb, ha) * eb, ha * hb);
  }
} // namespace flexmbd
