#include <flexmbd/multibody/interface_marker.h>
#include <flexmbd/multibody/rotation.h>

namespace flexmbd
{
  InterfaceMarker::InterfaceMarker(const std::string        &name,
                                   const Tensor<1, 3>       &offset,
                                   const FullMatrix<double> &Q,
                                   const unsigned int        f,
                                   const Tensor<1, 3>       &e,
                                   const Tensor<1, 3>       &e_h)
      : name(name)
      , offset(offset)
      , translation_modes(3, Q.n())
      , rotation_modes(3, Q.n())
      , e(e)
      , e_h(e_h)
  {
    const Tensor<1, 3> e_xi = cross_product_3d(e, e_h);
    for (unsigned int k = 0; k < Q.n(); ++k)
      {
        const Tensor<1, 3> theta =
            Q(6 * f + 3, k) * e + Q(6 * f + 4, k) * e_h + Q(6 * f + 5, k) * e_xi;
        for (unsigned int d = 0; d < 3; ++d)
          {
            translation_modes(d, k) = Q(6 * f + d, k);
            rotation_modes(d, k)    = theta[d];
          }
      }
  }

  void
  InterfaceMarker::fit_to_modes(const unsigned int n)
  {
    if (translation_modes.m() == 0)
      {
        translation_modes.reinit(3, n);
        rotation_modes.reinit(3, n);
        kept_at.forget();
      }
    AssertDimension(translation_modes.n(), n);
  }

  void
  InterfaceMarker::set_second_order(std::vector<FullMatrix<double>> cases)
  {
    Assert(cases.empty() || cases.size() == 6, dealii::ExcDimensionMismatch(cases.size(), 6));
    second_order = std::move(cases);
    kept_at.forget();
  }

  void
  InterfaceMarker::update(const Vector<double> &eta) const
  {
    if (kept_at.holds(eta))
      return;
    const unsigned int n_modes = eta.size();
    kept_translation_jacobian  = translation_modes;
    kept_rotation_jacobian     = rotation_modes;
    kept_translation           = Tensor<1, 3>();
    kept_rotation              = Tensor<1, 3>();
    for (unsigned int i = 0; i < 3; ++i)
      for (unsigned int k = 0; k < n_modes; ++k)
        {
          kept_translation[i] += translation_modes(i, k) * eta[k];
          kept_rotation[i] += rotation_modes(i, k) * eta[k];
        }
    if (second_order.empty())
      return;
    // Coordinate c gains -1/2 eta^T K_c eta along its axis, its derivative -(K_c eta)^T.
    const Tensor<1, 3> axes[6] = {Tensor<1, 3>({1.0, 0.0, 0.0}),
                                  Tensor<1, 3>({0.0, 1.0, 0.0}),
                                  Tensor<1, 3>({0.0, 0.0, 1.0}),
                                  e,
                                  e_h,
                                  cross_product_3d(e, e_h)};
    K_eta.reinit(n_modes, true);
    for (unsigned int c = 0; c < 6; ++c)
      {
        second_order[c].vmult(K_eta, eta);
        Tensor<1, 3>       &value    = c < 3 ? kept_translation : kept_rotation;
        FullMatrix<double> &jacobian = c < 3 ? kept_translation_jacobian : kept_rotation_jacobian;
        value -= (0.5 * (K_eta * eta)) * axes[c];
        for (unsigned int i = 0; i < 3; ++i)
          if (axes[c][i] != 0.0)
            for (unsigned int k = 0; k < n_modes; ++k)
              jacobian(i, k) -= axes[c][i] * K_eta[k];
      }
  }

  const Tensor<1, 3> &
  InterfaceMarker::translation(const Vector<double> &eta) const
  {
    update(eta);
    return kept_translation;
  }

  const Tensor<1, 3> &
  InterfaceMarker::rotation(const Vector<double> &eta) const
  {
    update(eta);
    return kept_rotation;
  }

  const FullMatrix<double> &
  InterfaceMarker::translation_jacobian(const Vector<double> &eta) const
  {
    update(eta);
    return kept_translation_jacobian;
  }

  const FullMatrix<double> &
  InterfaceMarker::rotation_jacobian(const Vector<double> &eta) const
  {
    update(eta);
    return kept_rotation_jacobian;
  }

  Tensor<1, 3>
  InterfaceMarker::point(const BodyPose &pose) const
  {
    return pose.R + pose.A * (offset + translation(pose.eta));
  }

  Tensor<1, 3>
  InterfaceMarker::carried_vector(const BodyPose &pose, const Tensor<1, 3> &c) const
  {
    return pose.A * (c + cross_product_3d(rotation(pose.eta), c));
  }

  void
  InterfaceMarker::add_carried_vector_jacobian(const BodyPose     &pose,
                                               const Tensor<1, 3> &c,
                                               const Tensor<1, 3> &weight,
                                               FullMatrix<double> &B,
                                               const unsigned int  row,
                                               const unsigned int  column) const
  {
    // dw = -A (c + theta x c)~ dpi - A c~ (dtheta/deta) deta; the row is weight^T dw.
    const Tensor<1, 3> c1 = c + cross_product_3d(rotation(pose.eta), c);
    const Tensor<1, 3> At = transpose(pose.A) * weight; // A^T weight
    // weight^T (-A c1~) dpi = -(A^T weight) . (c1 x dpi) = (c1 x A^T weight) . dpi
    const Tensor<1, 3> g = cross_product_3d(c1, At);
    for (unsigned int i = 0; i < 3; ++i)
      B(row, column + 3 + i) += g[i];
    // weight^T (-A c~ dtheta/deta) deta = (c x A^T weight) . (dtheta/deta) deta
    const Tensor<1, 3>        gc = cross_product_3d(c, At);
    const FullMatrix<double> &Jr = rotation_jacobian(pose.eta);
    for (unsigned int kk = 0; kk < Jr.n(); ++kk)
      {
        double s = 0.0;
        for (unsigned int i = 0; i < 3; ++i)
          s += gc[i] * Jr(i, kk);
        B(row, column + 6 + kk) += s;
      }
  }

  void
  InterfaceMarker::add_point_jacobian(const BodyPose     &pose,
                                      const double        sign,
                                      FullMatrix<double> &B,
                                      const unsigned int  row,
                                      const unsigned int  column) const
  {
    // dx = dR - A u~ dpi + A (du/deta) deta, u = offset + the face's translation.
    const Tensor<1, 3>        u  = offset + translation(pose.eta);
    const Tensor<2, 3>        Au = pose.A * rotation::skew(u);
    const FullMatrix<double> &Jt = translation_jacobian(pose.eta);
    for (unsigned int d = 0; d < 3; ++d)
      {
        B(row + d, column + d) += sign;
        for (unsigned int i = 0; i < 3; ++i)
          B(row + d, column + 3 + i) -= sign * Au[d][i];
        for (unsigned int kk = 0; kk < Jt.n(); ++kk)
          {
            double s = 0.0;
            for (unsigned int i = 0; i < 3; ++i)
              s += pose.A[d][i] * Jt(i, kk);
            B(row + d, column + 6 + kk) += sign * s;
          }
      }
  }

  void
  InterfaceMarker::add_moment_forces(const BodyPose     &pose,
                                     const Tensor<1, 3> &moment,
                                     Vector<double>     &Q,
                                     const unsigned int  column) const
  {
    const FullMatrix<double> &Jr = rotation_jacobian(pose.eta);
    for (unsigned int i = 0; i < 3; ++i)
      {
        Q[column + 3 + i] += moment[i];
        for (unsigned int k = 0; k < Jr.n(); ++k)
          Q[column + 6 + k] += Jr(i, k) * moment[i];
      }
  }

  std::array<double, 6>
  InterfaceMarker::load_components(const InterfaceLoad &load) const
  {
    const Tensor<1, 3> &F = load.force, &M = load.moment;
    const Tensor<1, 3>  e_xi = cross_product_3d(e, e_h);
    return {{F[0], F[1], F[2], M * e, M * e_h, M * e_xi}};
  }
} // namespace flexmbd
