#include <flexmbd/multibody/geometric_stiffening.h>

namespace flexmbd
{
  GeometricStiffening::GeometricStiffening(std::vector<FullMatrix<double>> cases,
                                           const bool                      second_order_kinematics,
                                           std::vector<InterfaceMarker>   &faces)
      : n(cases.empty() ? 0 : cases.front().m())
      , geometric(std::move(cases))
      , second_order_inertia(second_order_kinematics)
  {
    AssertDimension(geometric.size(), 6 + 6 * faces.size());
    for ([[maybe_unused]] const auto &Kk : geometric)
      {
        AssertDimension(Kk.m(), n);
        AssertDimension(Kk.n(), n);
      }
    for (unsigned int f = 0; f < faces.size(); ++f)
      faces[f].set_second_order(
          second_order_kinematics ? std::vector<FullMatrix<double>>(geometric.begin() + 6 + 6 * f,
                                                                    geometric.begin() + 12 + 6 * f)
                                  : std::vector<FullMatrix<double>>());
  }

  std::vector<double>
  GeometricStiffening::load_factors(const Vector<double>               &v,
                                    const unsigned int                  o,
                                    const std::vector<InterfaceMarker> &faces,
                                    const std::vector<InterfaceLoad>   &loads) const
  {
    AssertDimension(loads.size(), faces.size());
    const double        wx = v[o + 3], wy = v[o + 4], wz = v[o + 5];
    std::vector<double> s = {wx * wx, wy * wy, wz * wz, wx * wy, wx * wz, wy * wz};
    for (unsigned int f = 0; f < faces.size(); ++f)
      {
        const auto components = faces[f].load_components(loads[f]);
        s.insert(s.end(), components.begin(), components.end());
      }
    return s;
  }

  const std::vector<double> &
  GeometricStiffening::geometric_products(const Vector<double> &eta) const
  {
    if (products_at.holds(eta))
      return products;
    products.assign(geometric.size() * n, 0.0);
    for (unsigned int c = 0; c < geometric.size(); ++c)
      if (acts_as_force(c)) // the faces' second-order cases are their own (InterfaceMarker)
        for (unsigned int k = 0; k < n; ++k)
          {
            double g = 0.0;
            for (unsigned int l = 0; l < n; ++l)
              g += geometric[c](k, l) * eta[l];
            products[c * n + k] = g;
          }
    return products;
  }

  Tensor<2, 3>
  GeometricStiffening::centrifugal_inertia(const Vector<double> &eta, const double *eta_dot) const
  {
    // omega^T H omega = sum_c s_c eta^T K_c eta over s = (wx^2, wy^2, wz^2, wx wy, wx wz, wy wz):
    // H_ii = eta^T K_ii eta, H_ij = eta^T K_ij eta / 2; the rate has d(eta^T K eta) = 2 (K
    // eta).deta.
    const std::vector<double> &P = geometric_products(eta);
    double                     h[6];
    for (unsigned int c = 0; c < 6; ++c)
      {
        h[c] = 0.0;
        for (unsigned int k = 0; k < n; ++k)
          h[c] += P[c * n + k] * (eta_dot ? 2.0 * eta_dot[k] : eta[k]);
      }
    Tensor<2, 3> H;
    H[0][0] = h[0];
    H[1][1] = h[1];
    H[2][2] = h[2];
    H[0][1] = H[1][0] = 0.5 * h[3];
    H[0][2] = H[2][0] = 0.5 * h[4];
    H[1][2] = H[2][1] = 0.5 * h[5];
    return H;
  }

  void
  GeometricStiffening::add_mass_matrix(const Vector<double> &eta,
                                       FullMatrix<double>   &M,
                                       const unsigned int    o) const
  {
    if (!second_order_inertia)
      return;
    const Tensor<2, 3> H = centrifugal_inertia(eta);
    for (unsigned int i = 0; i < 3; ++i)
      for (unsigned int j = 0; j < 3; ++j)
        M(o + 3 + i, o + 3 + j) -= H[i][j];
  }

  Tensor<1, 3>
  GeometricStiffening::rotation_forces(const Vector<double> &eta,
                                       const Vector<double> &v,
                                       const unsigned int    o) const
  {
    if (!second_order_inertia)
      return Tensor<1, 3>();
    Tensor<1, 3> w;
    for (unsigned int i = 0; i < 3; ++i)
      w[i] = v[o + 3 + i];
    const Tensor<2, 3> H      = centrifugal_inertia(eta);
    const Tensor<2, 3> H_rate = centrifugal_inertia(eta, v.data() + o + 6);
    return H_rate * w + cross_product_3d(w, H * w);
  }

  void
  GeometricStiffening::add_forces(const Vector<double>               &eta,
                                  const Vector<double>               &v,
                                  const std::vector<InterfaceMarker> &faces,
                                  const std::vector<InterfaceLoad>   &loads,
                                  Vector<double>                     &Q,
                                  const unsigned int                  o) const
  {
    if (!is_active())
      return;
    // -K_g(s) eta = -sum_c s_c (K_g,c eta): the products depend on eta alone.
    const std::vector<double>  s = load_factors(v, o, faces, loads);
    const std::vector<double> &P = geometric_products(eta);
    for (unsigned int k = 0; k < n; ++k)
      {
        double f = 0.0;
        for (unsigned int c = 0; c < s.size(); ++c)
          if (acts_as_force(c))
            f += s[c] * P[c * n + k];
        Q[o + 6 + k] -= f;
      }
  }

  void
  GeometricStiffening::add_interface_forces(const Vector<double>  &eta,
                                            const unsigned int     f,
                                            const InterfaceMarker &face,
                                            const InterfaceLoad   &load,
                                            Vector<double>        &Q,
                                            const unsigned int     o) const
  {
    if (!is_active() || !acts_as_force(6 + 6 * f))
      return;
    AssertIndexRange(6 + 6 * f + 5, geometric.size());
    // The factors of face f's six cases, as load_factors() forms them.
    const auto                 s = face.load_components(load);
    const std::vector<double> &P = geometric_products(eta);
    for (unsigned int k = 0; k < n; ++k)
      {
        double g = 0.0;
        for (unsigned int c = 0; c < 6; ++c)
          g += s[c] * P[(6 + 6 * f + c) * n + k];
        Q[o + 6 + k] -= g;
      }
  }

  double
  GeometricStiffening::energy(const Vector<double>               &eta,
                              const Vector<double>               &v,
                              const std::vector<InterfaceMarker> &faces,
                              const std::vector<InterfaceLoad>   &loads,
                              const unsigned int                  o) const
  {
    if (!is_active() || second_order_inertia)
      return 0.0;
    // K_g(s) for the loads at (v, loads).
    const std::vector<double> s = load_factors(v, o, faces, loads);
    FullMatrix<double>        K(n, n);
    for (unsigned int c = 0; c < geometric.size(); ++c)
      if (s[c] != 0.0 && acts_as_force(c))
        K.add(s[c], geometric[c]);
    return 0.5 * K.matrix_norm_square(eta);
  }
} // namespace flexmbd
