#include <flexmbd/multibody/revolute_constraint.h>
#include <flexmbd/multibody/rotation.h>

#include <cmath>

namespace flexmbd
{
  namespace face_kinematics
  {
    namespace
    {
      Tensor<1, 3>
      modal(const FullMatrix<double> &Phi, const Vector<double> &eta)
      {
        Tensor<1, 3> r;
        for (unsigned int i = 0; i < 3; ++i)
          for (unsigned int k = 0; k < eta.size(); ++k)
            r[i] += Phi(i, k) * eta[k];
        return r;
      }
    } // namespace

    Tensor<1, 3>
    point(const FloatingFrameBody::Interface &face, const BodyPose &pose)
    {
      return pose.R + pose.A * (face.offset + modal(face.translation_modes, pose.eta));
    }

    Tensor<1, 3>
    vector(const FloatingFrameBody::Interface &face, const BodyPose &pose, const Tensor<1, 3> &c)
    {
      return pose.A * (c + cross_product_3d(modal(face.rotation_modes, pose.eta), c));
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
      // dw = -A (c + theta x c)~ dpi - A c~ Phi_r deta; the row is weight^T dw.
      const Tensor<1, 3> c1 = c + cross_product_3d(modal(face.rotation_modes, pose.eta), c);
      const Tensor<1, 3> At = transpose(pose.A) * weight; // A^T weight
      // weight^T (-A c1~) dpi = -(A^T weight) . (c1 x dpi) = (c1 x A^T weight) . dpi
      const Tensor<1, 3> g = cross_product_3d(c1, At);
      for (unsigned int i = 0; i < 3; ++i)
        B(row, offset + 3 + i) += g[i];
      // weight^T (-A c~ Phi_r) deta = (c x A^T weight) . Phi_r deta
      const Tensor<1, 3> gc = cross_product_3d(c, At);
      for (unsigned int kk = 0; kk < face.rotation_modes.n(); ++kk)
        {
          double s = 0.0;
          for (unsigned int i = 0; i < 3; ++i)
            s += gc[i] * face.rotation_modes(i, kk);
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
      // dx = dR - A u~ dpi + A Phi_t deta, u = offset + Phi_t eta.
      const Tensor<1, 3> u  = face.offset + modal(face.translation_modes, pose.eta);
      const Tensor<2, 3> Au = pose.A * rotation::skew(u);
      for (unsigned int d = 0; d < 3; ++d)
        {
          B(row + d, offset + d) += sign;
          for (unsigned int i = 0; i < 3; ++i)
            B(row + d, offset + 3 + i) -= sign * Au[d][i];
          for (unsigned int kk = 0; kk < face.translation_modes.n(); ++kk)
            {
              double s = 0.0;
              for (unsigned int i = 0; i < 3; ++i)
                s += pose.A[d][i] * face.translation_modes(i, kk);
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
  RevoluteConstraint::evaluate(const std::vector<FloatingFrameBody> &bodies,
                               const std::vector<BodyPose>          &poses,
                               const std::vector<unsigned int>      &offsets,
                               double                               *phi,
                               FullMatrix<double>                   &B,
                               const unsigned int                    row) const
  {
    using namespace face_kinematics;
    const auto  &fa = bodies[a.body].interfaces()[a.face];
    const auto  &pa = poses[a.body];
    Tensor<1, 3> xb = ground, wh = h, wk = k;
    if (b.body >= 0)
      {
        const auto &fb = bodies[b.body].interfaces()[b.face];
        xb             = point(fb, poses[b.body]);
        wh             = vector(fb, poses[b.body], h);
        wk             = vector(fb, poses[b.body], k);
      }
    const Tensor<1, 3> gap_vector = point(fa, pa) - xb;
    const Tensor<1, 3> we         = vector(fa, pa, e);
    for (unsigned int d = 0; d < 3; ++d)
      phi[d] = gap_vector[d];
    phi[3] = we * wh;
    phi[4] = we * wk;

    for (unsigned int r = 0; r < n_equations; ++r)
      for (unsigned int c = 0; c < B.n(); ++c)
        B(row + r, c) = 0.0;
    add_point_jacobian(fa, pa, 1.0, B, row, offsets[a.body]);
    add_vector_jacobian(fa, pa, e, wh, B, row + 3, offsets[a.body]);
    add_vector_jacobian(fa, pa, e, wk, B, row + 4, offsets[a.body]);
    if (b.body >= 0)
      {
        const auto &fb = bodies[b.body].interfaces()[b.face];
        add_point_jacobian(fb, poses[b.body], -1.0, B, row, offsets[b.body]);
        add_vector_jacobian(fb, poses[b.body], h, we, B, row + 3, offsets[b.body]);
        add_vector_jacobian(fb, poses[b.body], k, we, B, row + 4, offsets[b.body]);
      }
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
