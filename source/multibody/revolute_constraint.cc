#include <flexmbd/multibody/revolute_constraint.h>
#include <flexmbd/multibody/rotation.h>

#include <cmath>

namespace flexmbd
{
  namespace face_kinematics
  {
    Tensor<1, 3>
    point(const FloatingFrameBody::Interface &face, const BodyPose &pose)
    {
      return pose.R + pose.A * (face.offset + face.translation(pose.eta));
    }

    Tensor<1, 3>
    vector(const FloatingFrameBody::Interface &face, const BodyPose &pose, const Tensor<1, 3> &c)
    {
      return pose.A * (c + cross_product_3d(face.rotation(pose.eta), c));
    }

    /** d w(c) / d(dpi, deta) (3 x (3 + n)) added with @p sign into B at (row, offset + 3). */
    void
    add_vector_jacobian(const FloatingFrameBody::Interface &face,
                        const BodyPose                     &pose,
                        const Tensor<1, 3>                 &c,
                        const Tensor<1, 3>                 &weight,
                        FullMatrix<double>                 &B,
                        const unsigned int                  row,
                        const unsigned int                  offset)
    {
      // dw = -A (c + theta x c)~ dpi - A c~ (dtheta/deta) deta; the row is weight^T dw.
      const Tensor<1, 3> c1 = c + cross_product_3d(face.rotation(pose.eta), c);
      const Tensor<1, 3> At = transpose(pose.A) * weight; // A^T weight
      // weight^T (-A c1~) dpi = -(A^T weight) . (c1 x dpi) = (c1 x A^T weight) . dpi
      const Tensor<1, 3> g = cross_product_3d(c1, At);
      for (unsigned int i = 0; i < 3; ++i)
        B(row, offset + 3 + i) += g[i];
      // weight^T (-A c~ dtheta/deta) deta = (c x A^T weight) . (dtheta/deta) deta
      const Tensor<1, 3>        gc = cross_product_3d(c, At);
      const FullMatrix<double> &Jr = face.rotation_jacobian(pose.eta);
      for (unsigned int kk = 0; kk < Jr.n(); ++kk)
        {
          double s = 0.0;
          for (unsigned int i = 0; i < 3; ++i)
            s += gc[i] * Jr(i, kk);
          B(row, offset + 6 + kk) += s;
        }
    }

    /** d x / d(dR, dpi, deta) times @p sign, row d of x, into B at (row, offset). */
    void
    add_point_jacobian(const FloatingFrameBody::Interface &face,
                       const BodyPose                     &pose,
                       const double                        sign,
                       FullMatrix<double>                 &B,
                       const unsigned int                  row,
                       const unsigned int                  offset)
    {
      // dx = dR - A u~ dpi + A (du/deta) deta, u = offset + the face's translation.
      const Tensor<1, 3>        u  = face.offset + face.translation(pose.eta);
      const Tensor<2, 3>        Au = pose.A * rotation::skew(u);
      const FullMatrix<double> &Jt = face.translation_jacobian(pose.eta);
      for (unsigned int d = 0; d < 3; ++d)
        {
          B(row + d, offset + d) += sign;
          for (unsigned int i = 0; i < 3; ++i)
            B(row + d, offset + 3 + i) -= sign * Au[d][i];
          for (unsigned int kk = 0; kk < Jt.n(); ++kk)
            {
              double s = 0.0;
              for (unsigned int i = 0; i < 3; ++i)
                s += pose.A[d][i] * Jt(i, kk);
              B(row + d, offset + 6 + kk) += sign * s;
            }
        }
    }
  } // namespace face_kinematics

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
  RevoluteConstraint::evaluate(const double                          t,
                               const std::vector<FloatingFrameBody> &bodies,
                               const std::vector<BodyPose>          &poses,
                               const std::vector<unsigned int>      &offsets,
                               double                               *phi,
                               FullMatrix<double>                   &B,
                               const unsigned int                    row) const
  {
    evaluate_at_angle(driven_angle(t), bodies, poses, offsets, phi, B, row);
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
        wh             = face_kinematics::vector(fb, poses[b.body], h);
        wk             = face_kinematics::vector(fb, poses[b.body], k);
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
    using namespace face_kinematics;
    const auto  &fa = bodies[a.body].interfaces()[a.face];
    const auto  &pa = poses[a.body];
    Tensor<1, 3> xb = ground, wh, wk;
    carried_by_b(bodies, poses, wh, wk);
    if (b.body >= 0)
      xb = point(bodies[b.body].interfaces()[b.face], poses[b.body]);
    const Tensor<1, 3> gap_vector = point(fa, pa) - xb;
    const Tensor<1, 3> we         = vector(fa, pa, e);
    for (unsigned int d = 0; d < 3; ++d)
      phi[d] = gap_vector[d];
    phi[3] = we * wh;
    phi[4] = we * wk;

    for (unsigned int r = 0; r < n_equations(); ++r)
      for (unsigned int c = 0; c < B.n(); ++c)
        B(row + r, c) = 0.0;
    add_point_jacobian(fa, pa, 1.0, B, row, offsets[a.body]);
    add_vector_jacobian(fa, pa, e, wh, B, row + 3, offsets[a.body]);
    add_vector_jacobian(fa, pa, e, wk, B, row + 4, offsets[a.body]);
    // The driver (Eq. 38): w_a(h) . d_b, d_b = -sin theta_p w_b(h) + cos theta_p w_b(k).
    const double       s = std::sin(theta_p), c = std::cos(theta_p);
    const Tensor<1, 3> wah = is_driven() ? vector(fa, pa, h) : Tensor<1, 3>();
    if (is_driven())
      {
        phi[drive_equation] = wah * (-s * wh + c * wk);
        add_vector_jacobian(fa, pa, h, -s * wh + c * wk, B, row + drive_equation, offsets[a.body]);
      }
    if (b.body >= 0)
      {
        const auto &fb = bodies[b.body].interfaces()[b.face];
        const auto &pb = poses[b.body];
        add_point_jacobian(fb, pb, -1.0, B, row, offsets[b.body]);
        add_vector_jacobian(fb, pb, h, we, B, row + 3, offsets[b.body]);
        add_vector_jacobian(fb, pb, k, we, B, row + 4, offsets[b.body]);
        if (is_driven())
          {
            add_vector_jacobian(fb, pb, h, -s * wah, B, row + drive_equation, offsets[b.body]);
            add_vector_jacobian(fb, pb, k, c * wah, B, row + drive_equation, offsets[b.body]);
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
    using namespace face_kinematics;
    on_a.assign(n_equations(), Tensor<1, 3>());
    on_b.assign(n_equations(), Tensor<1, 3>());
    const auto  &fa = bodies[a.body].interfaces()[a.face];
    const auto  &pa = poses[a.body];
    Tensor<1, 3> wh, wk;
    carried_by_b(bodies, poses, wh, wk);
    const Tensor<1, 3> we = vector(fa, pa, e);
    const auto at = [](const BodyPose &p, const Tensor<1, 3> &w) { return transpose(p.A) * w; };
    on_a[3]       = cross_product_3d(e, at(pa, wh));
    on_a[4]       = cross_product_3d(e, at(pa, wk));
    const double       theta_p = driven_angle(t);
    const double       s = std::sin(theta_p), c = std::cos(theta_p);
    const Tensor<1, 3> wah = is_driven() ? vector(fa, pa, h) : Tensor<1, 3>();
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
    using namespace face_kinematics;
    const Tensor<1, 3> xb =
        b.body >= 0 ? point(bodies[b.body].interfaces()[b.face], poses[b.body]) : ground;
    return (point(bodies[a.body].interfaces()[a.face], poses[a.body]) - xb).norm();
  }

  double
  RevoluteConstraint::tilt(const std::vector<FloatingFrameBody> &bodies,
                           const std::vector<BodyPose>          &poses) const
  {
    using namespace face_kinematics;
    const Tensor<1, 3> eb =
        b.body >= 0 ? vector(bodies[b.body].interfaces()[b.face], poses[b.body], e) : e;
    return cross_product_3d(vector(bodies[a.body].interfaces()[a.face], poses[a.body], e), eb)
        .norm();
  }

  double
  RevoluteConstraint::angle(const std::vector<FloatingFrameBody> &bodies,
                            const std::vector<BodyPose>          &poses) const
  {
    using namespace face_kinematics;
    const auto        &fa = bodies[a.body].interfaces()[a.face];
    const Tensor<1, 3> ha = vector(fa, poses[a.body], h);
    Tensor<1, 3>       hb = h, eb = e;
    if (b.body >= 0)
      {
        const auto &fb = bodies[b.body].interfaces()[b.face];
        hb             = vector(fb, poses[b.body], h);
        eb             = vector(fb, poses[b.body], e);
      }
    return std::atan2(cross_product_3d(hb, ha) * eb, ha * hb);
  }
} // namespace flexmbd
