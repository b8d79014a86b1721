#include <flexmbd/base/input_error.h>
#include <flexmbd/multibody/floating_frame_body.h>

#include <algorithm>

namespace flexmbd
{
  namespace
  {
    // Levi-Civita: (a x b)_c = eps_cij a_i b_j.
    constexpr unsigned int next[3] = {1, 2, 0};
    constexpr unsigned int prev[3] = {2, 0, 1};

    /** Whether a kept result of @p kept still holds for @p eta: the same values, bit for bit. */
    bool
    same_coordinates(const Vector<double> &kept, const Vector<double> &eta)
    {
      return kept.size() == eta.size() && std::equal(kept.begin(), kept.end(), eta.begin());
    }
  } // namespace

  FloatingFrameBody::FloatingFrameBody(const std::string  &name,
                                       const double        mass,
                                       const Tensor<1, 3> &centre,
                                       const Tensor<2, 3> &J)
      : body_name(name)
      , n(0)
      , m(mass)
      , X0(centre)
      , G(9, 0.0)
      , S(3, 0.0)
  {
    // J = tr(U) I - U with U = int rho u u^T, so U = tr(J)/2 I - J.
    const double half_trace = 0.5 * (J[0][0] + J[1][1] + J[2][2]);
    for (unsigned int i = 0; i < 3; ++i)
      for (unsigned int j = 0; j < 3; ++j)
        gram(0, i, 0, j) = (i == j ? half_trace : 0.0) - J[i][j];
  }

  FloatingFrameBody::FloatingFrameBody(const std::string                   &name,
                                       const Tensor<1, 3>                  &frame_origin,
                                       const dealii::SparseMatrix<double>  &mass_matrix,
                                       const std::vector<unsigned int>     &component,
                                       const std::vector<unsigned int>     &x_dof,
                                       const std::vector<bool>             &on_body,
                                       const std::vector<dealii::Point<3>> &position,
                                       const std::vector<Vector<double>>   &modes,
                                       const std::vector<double>           &eigenvalues,
                                       const std::vector<double>           &damping)
      : body_name(name)
      , n(modes.size())
      , X0(frame_origin)
      , G(9 * (n + 1) * (n + 1), 0.0)
      , S(3 * (n + 1), 0.0)
      , stiffness(eigenvalues)
  {
    AssertDimension(eigenvalues.size(), n);
    AssertDimension(damping.size(), n);
    const unsigned int n_dofs = position.size();
    // int rho f_i g_j for fields of the FE space: the scalar mass matrix between component i of
    // f and component j of g. M is block-diagonal by components with the scalar mass matrix in
    // each block, so each component's nodal values are placed on the x DoFs of their nodes.
    std::vector<std::array<Vector<double>, 3>> f(n + 1), Mf(n + 1);
    Vector<double>                             one(n_dofs);
    for (unsigned int a = 0; a <= n; ++a)
      for (unsigned int i = 0; i < 3; ++i)
        {
          f[a][i].reinit(n_dofs);
          Mf[a][i].reinit(n_dofs);
        }
    for (unsigned int d = 0; d < n_dofs; ++d)
      if (on_body[d])
        {
          const unsigned int i = component[d], x = x_dof[d];
          one[x]     = 1.0;
          f[0][i][x] = position[d][i] - X0[i];
          for (unsigned int k = 0; k < n; ++k)
            f[k + 1][i][x] = modes[k][d];
        }
    for (unsigned int a = 0; a <= n; ++a)
      for (unsigned int i = 0; i < 3; ++i)
        mass_matrix.vmult(Mf[a][i], f[a][i]);
    for (unsigned int a = 0; a <= n; ++a)
      for (unsigned int i = 0; i < 3; ++i)
        {
          S[3 * a + i] = one * Mf[a][i];
          for (unsigned int b = 0; b <= n; ++b)
            for (unsigned int j = 0; j < 3; ++j)
              gram(a, i, b, j) = f[a][i] * Mf[b][j];
        }
    Vector<double> M1(n_dofs);
    mass_matrix.vmult(M1, one);
    m = one * M1;
    check_input(m > 0.0, "body " + name + ": no mass on the mesh");
    for (unsigned int k = 0; k < n; ++k)
      damping_coefficient.push_back(2.0 * damping[k] * std::sqrt(std::max(eigenvalues[k], 0.0)));
  }

  FloatingFrameBody::Interface
  FloatingFrameBody::reduced_interface(const std::string        &name,
                                       const Tensor<1, 3>       &offset,
                                       const FullMatrix<double> &Q,
                                       const unsigned int        f,
                                       const Tensor<1, 3>       &e,
                                       const Tensor<1, 3>       &e_h)
  {
    const unsigned int n_flexible = Q.n();
    const Tensor<1, 3> e_xi       = cross_product_3d(e, e_h);
    Interface          face;
    face.name   = name;
    face.offset = offset;
    face.e      = e;
    face.e_h    = e_h;
    face.translation_modes.reinit(3, n_flexible);
    face.rotation_modes.reinit(3, n_flexible);
    for (unsigned int k = 0; k < n_flexible; ++k)
      {
        const Tensor<1, 3> theta =
            Q(6 * f + 3, k) * e + Q(6 * f + 4, k) * e_h + Q(6 * f + 5, k) * e_xi;
        for (unsigned int d = 0; d < 3; ++d)
          {
            face.translation_modes(d, k) = Q(6 * f + d, k);
            face.rotation_modes(d, k)    = theta[d];
          }
      }
    return face;
  }

  void
  FloatingFrameBody::Interface::update(const Vector<double> &eta) const
  {
    if (kept.valid && same_coordinates(kept.eta, eta))
      return;
    kept.eta                   = eta;
    kept.valid                 = true;
    const unsigned int n_modes = eta.size();
    kept.translation_jacobian  = translation_modes;
    kept.rotation_jacobian     = rotation_modes;
    kept.translation           = Tensor<1, 3>();
    kept.rotation              = Tensor<1, 3>();
    for (unsigned int i = 0; i < 3; ++i)
      for (unsigned int k = 0; k < n_modes; ++k)
        {
          kept.translation[i] += translation_modes(i, k) * eta[k];
          kept.rotation[i] += rotation_modes(i, k) * eta[k];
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
    Vector<double>    &Ke      = kept.K_eta;
    Ke.reinit(n_modes, true);
    for (unsigned int c = 0; c < 6; ++c)
      {
        second_order[c].vmult(Ke, eta);
        Tensor<1, 3>       &value    = c < 3 ? kept.translation : kept.rotation;
        FullMatrix<double> &jacobian = c < 3 ? kept.translation_jacobian : kept.rotation_jacobian;
        value -= (0.5 * (Ke * eta)) * axes[c];
        for (unsigned int i = 0; i < 3; ++i)
          if (axes[c][i] != 0.0)
            for (unsigned int k = 0; k < n_modes; ++k)
              jacobian(i, k) -= axes[c][i] * Ke[k];
      }
  }

  void
  FloatingFrameBody::Interface::set_second_order(std::vector<FullMatrix<double>> cases)
  {
    Assert(cases.empty() || cases.size() == 6, dealii::ExcDimensionMismatch(cases.size(), 6));
    second_order = std::move(cases);
    kept.valid   = false;
  }

  const Tensor<1, 3> &
  FloatingFrameBody::Interface::translation(const Vector<double> &eta) const
  {
    update(eta);
    return kept.translation;
  }

  const Tensor<1, 3> &
  FloatingFrameBody::Interface::rotation(const Vector<double> &eta) const
  {
    update(eta);
    return kept.rotation;
  }

  const FullMatrix<double> &
  FloatingFrameBody::Interface::translation_jacobian(const Vector<double> &eta) const
  {
    update(eta);
    return kept.translation_jacobian;
  }

  const FullMatrix<double> &
  FloatingFrameBody::Interface::rotation_jacobian(const Vector<double> &eta) const
  {
    update(eta);
    return kept.rotation_jacobian;
  }

  void
  FloatingFrameBody::add_interface(Interface face)
  {
    if (face.translation_modes.m() == 0)
      {
        face.translation_modes.reinit(3, n);
        face.rotation_modes.reinit(3, n);
      }
    AssertDimension(face.translation_modes.n(), n);
    faces.push_back(std::move(face));
  }

  int
  FloatingFrameBody::find_interface(const std::string &face) const
  {
    for (unsigned int i = 0; i < faces.size(); ++i)
      if (faces[i].name == face)
        return i;
    return -1;
  }

  void
  FloatingFrameBody::deformed_moments(const Vector<double> &eta) const
  {
    if (moments_valid && same_coordinates(moments_eta, eta))
      return;
    moments_eta            = eta;
    moments_valid          = true;
    Tensor<2, 3>        &U = U_scratch;
    std::vector<double> &Y = Y_scratch;
    Y.assign(9 * n, 0.0);
    for (unsigned int i = 0; i < 3; ++i)
      for (unsigned int j = 0; j < 3; ++j)
        {
          double u = gram(0, i, 0, j);
          for (unsigned int k = 0; k < n; ++k)
            {
              double y = gram(0, i, k + 1, j);
              for (unsigned int l = 0; l < n; ++l)
                y += eta[l] * gram(l + 1, i, k + 1, j);
              Y[(3 * i + j) * n + k] = y;
              u += eta[k] * (gram(k + 1, i, 0, j) + y);
            }
          U[i][j] = u;
        }
  }

  void
  FloatingFrameBody::add_mass_matrix(const BodyPose     &pose,
                                     FullMatrix<double> &M,
                                     const unsigned int  o) const
  {
    deformed_moments(pose.eta);
    const auto  &U = U_scratch;
    const auto  &Y = Y_scratch;
    const auto  &A = pose.A;
    Tensor<1, 3> Sv; // int rho u
    for (unsigned int i = 0; i < 3; ++i)
      {
        Sv[i] = S[i];
        for (unsigned int k = 0; k < n; ++k)
          Sv[i] += pose.eta[k] * S[3 * (k + 1) + i];
      }
    const double trU = U[0][0] + U[1][1] + U[2][2];
    for (unsigned int i = 0; i < 3; ++i)
      {
        M(o + i, o + i) += m;
        for (unsigned int j = 0; j < 3; ++j)
          {
            // M_R,omega = -A S~ (S~ b = S x b).
            double ASx = 0.0;
            for (unsigned int c = 0; c < 3; ++c)
              {
                // (S~)_cj = eps_c?j: S~_{c,j} = -eps_{cjk} S_k
                const double Sskew = (j == next[c])   ? -Sv[prev[c]]
                                     : (j == prev[c]) ? Sv[next[c]]
                                                      : 0.0;
                ASx += A[i][c] * Sskew;
              }
            M(o + i, o + 3 + j) -= ASx;
            M(o + 3 + j, o + i) -= ASx;
            M(o + 3 + i, o + 3 + j) += (i == j ? trU : 0.0) - U[i][j];
          }
        for (unsigned int k = 0; k < n; ++k)
          {
            double AS1 = 0.0;
            for (unsigned int c = 0; c < 3; ++c)
              AS1 += A[i][c] * S[3 * (k + 1) + c];
            M(o + i, o + 6 + k) += AS1;
            M(o + 6 + k, o + i) += AS1;
            // (int rho u x Phi_k)_i = eps_iab Y_abk
            const double cross =
                Y[(3 * next[i] + prev[i]) * n + k] - Y[(3 * prev[i] + next[i]) * n + k];
            M(o + 3 + i, o + 6 + k) += cross;
            M(o + 6 + k, o + 3 + i) += cross;
          }
      }
    for (unsigned int k = 0; k < n; ++k)
      for (unsigned int l = 0; l < n; ++l)
        M(o + 6 + k, o + 6 + l) +=
            gram(k + 1, 0, l + 1, 0) + gram(k + 1, 1, l + 1, 1) + gram(k + 1, 2, l + 1, 2);
    if (second_order_inertia)
      {
        const Tensor<2, 3> H = centrifugal_inertia(pose.eta);
        for (unsigned int i = 0; i < 3; ++i)
          for (unsigned int j = 0; j < 3; ++j)
            M(o + 3 + i, o + 3 + j) -= H[i][j];
      }
  }

  Tensor<2, 3>
  FloatingFrameBody::centrifugal_inertia(const Vector<double> &eta, const double *eta_dot) const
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
  FloatingFrameBody::add_forces(const BodyPose       &pose,
                                const Vector<double> &v,
                                Vector<double>       &Q,
                                const unsigned int    o) const
  {
    deformed_moments(pose.eta);
    const auto  &U = U_scratch;
    const auto  &Y = Y_scratch;
    Tensor<1, 3> w, Sv, S1d; // omega, int rho u, int rho Phi eta'
    for (unsigned int i = 0; i < 3; ++i)
      {
        w[i]  = v[o + 3 + i];
        Sv[i] = S[i];
        for (unsigned int k = 0; k < n; ++k)
          {
            Sv[i] += pose.eta[k] * S[3 * (k + 1) + i];
            S1d[i] += v[o + 6 + k] * S[3 * (k + 1) + i];
          }
      }
    // Translation: -A [w x (w x S) + 2 w x S1 eta'].
    const Tensor<1, 3> aR =
        cross_product_3d(w, cross_product_3d(w, Sv)) + 2.0 * cross_product_3d(w, S1d);
    const Tensor<1, 3> QR = -(pose.A * aR);
    // Rotation: -w x (J w) - 2 (w tr(Yd) - Yd^T w), Yd_ij = int rho u_i (Phi eta')_j.
    const double trU = U[0][0] + U[1][1] + U[2][2];
    Tensor<2, 3> J   = -U;
    for (unsigned int i = 0; i < 3; ++i)
      J[i][i] += trU;
    Tensor<2, 3> Yd;
    for (unsigned int i = 0; i < 3; ++i)
      for (unsigned int j = 0; j < 3; ++j)
        for (unsigned int k = 0; k < n; ++k)
          Yd[i][j] += Y[(3 * i + j) * n + k] * v[o + 6 + k];
    Tensor<1, 3> Qw = -cross_product_3d(w, J * w) - 2.0 * (trace(Yd) * w - transpose(Yd) * w);
    if (second_order_inertia)
      {
        // The kinetic energy's -1/2 omega^T H(eta) omega: d/dt(-H w) + w x (-H w) moved to Q.
        const Tensor<2, 3> H      = centrifugal_inertia(pose.eta);
        const Tensor<2, 3> H_rate = centrifugal_inertia(pose.eta, v.data() + o + 6);
        Qw += H_rate * w + cross_product_3d(w, H * w);
      }
    for (unsigned int i = 0; i < 3; ++i)
      {
        Q[o + i] += QR[i];
        Q[o + 3 + i] += Qw[i];
      }
    // Modes: -[w^T Y_k^T w - |w|^2 tr Y_k] - 2 sum_l eta'_l w . int rho Phi_l x Phi_k,
    // then the elastic and damping forces.
    const double ww = w * w;
    for (unsigned int k = 0; k < n; ++k)
      {
        double q = 0.0;
        for (unsigned int i = 0; i < 3; ++i)
          {
            q += ww * Y[(3 * i + i) * n + k];
            for (unsigned int j = 0; j < 3; ++j)
              q -= w[i] * w[j] * Y[(3 * j + i) * n + k];
          }
        for (unsigned int l = 0; l < n; ++l)
          {
            const double eta_dot = v[o + 6 + l];
            if (eta_dot == 0.0)
              continue;
            double c = 0.0;
            for (unsigned int a = 0; a < 3; ++a)
              c += w[a] *
                   (gram(l + 1, next[a], k + 1, prev[a]) - gram(l + 1, prev[a], k + 1, next[a]));
            q -= 2.0 * eta_dot * c;
          }
        Q[o + 6 + k] += q - stiffness[k] * pose.eta[k] - damping_coefficient[k] * v[o + 6 + k];
      }
  }

  void
  FloatingFrameBody::set_geometric_stiffness(std::vector<FullMatrix<double>> cases,
                                             const bool second_order_kinematics)
  {
    AssertDimension(cases.size(), 6 + 6 * faces.size());
    for ([[maybe_unused]] const auto &Kk : cases)
      {
        AssertDimension(Kk.m(), n);
        AssertDimension(Kk.n(), n);
      }
    geometric            = std::move(cases);
    products_valid       = false;
    second_order_inertia = second_order_kinematics;
    for (unsigned int f = 0; f < faces.size(); ++f)
      faces[f].set_second_order(
          second_order_kinematics ? std::vector<FullMatrix<double>>(geometric.begin() + 6 + 6 * f,
                                                                    geometric.begin() + 12 + 6 * f)
                                  : std::vector<FullMatrix<double>>());
  }

  std::vector<double>
  FloatingFrameBody::load_factors(const Vector<double>             &v,
                                  const unsigned int                o,
                                  const std::vector<InterfaceLoad> &loads) const
  {
    AssertDimension(loads.size(), faces.size());
    const double        wx = v[o + 3], wy = v[o + 4], wz = v[o + 5];
    std::vector<double> s = {wx * wx, wy * wy, wz * wz, wx * wy, wx * wz, wy * wz};
    for (unsigned int f = 0; f < faces.size(); ++f)
      {
        const Tensor<1, 3> &F = loads[f].force, &M = loads[f].moment;
        const Tensor<1, 3>  e_xi = cross_product_3d(faces[f].e, faces[f].e_h);
        s.insert(s.end(), {F[0], F[1], F[2], M * faces[f].e, M * faces[f].e_h, M * e_xi});
      }

    return s;
  }

  FullMatrix<double>
  FloatingFrameBody::geometric_stiffness(const Vector<double>             &v,
                                         const unsigned int                o,
                                         const std::vector<InterfaceLoad> &loads) const
  {
    const std::vector<double> s = load_factors(v, o, loads);
    FullMatrix<double>        K(n, n);
    for (unsigned int k = 0; k < geometric.size(); ++k)
      if (s[k] != 0.0 && acts_as_force(k))
        K.add(s[k], geometric[k]);
    return K;
  }

  const std::vector<double> &
  FloatingFrameBody::geometric_products(const Vector<double> &eta) const
  {
    if (products_valid && same_coordinates(products_eta, eta))
      return products;
    products_eta   = eta;
    products_valid = true;
    products.assign(geometric.size() * n, 0.0);
    for (unsigned int c = 0; c < geometric.size(); ++c)
      if (acts_as_force(c)) // the faces' second-order cases are their own (Interface)
        for (unsigned int k = 0; k < n; ++k)
          {
            double g = 0.0;
            for (unsigned int l = 0; l < n; ++l)
              g += geometric[c](k, l) * eta[l];
            products[c * n + k] = g;
          }
    return products;
  }

  void
  FloatingFrameBody::add_geometric_forces(const BodyPose                   &pose,
                                          const Vector<double>             &v,
                                          const std::vector<InterfaceLoad> &loads,
                                          Vector<double>                   &Q,
                                          const unsigned int                o) const
  {
    if (!stiffens())
      return;
    // -K_g(s) eta = -sum_c s_c (K_g,c eta): the products depend on eta alone.
    const std::vector<double>  s = load_factors(v, o, loads);
    const std::vector<double> &P = geometric_products(pose.eta);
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
  FloatingFrameBody::add_interface_geometric_forces(const BodyPose      &pose,
                                                    const unsigned int   f,
                                                    const InterfaceLoad &load,
                                                    Vector<double>      &Q,
                                                    const unsigned int   o) const
  {
    AssertIndexRange(f, faces.size());
    if (!stiffens() || !acts_as_force(6 + 6 * f))
      return;
    // The factors of face f's six cases, as load_factors() forms them.
    const Tensor<1, 3> &F = load.force, &M = load.moment;
    const Tensor<1, 3>  e_xi     = cross_product_3d(faces[f].e, faces[f].e_h);
    const double        s[6]     = {F[0], F[1], F[2], M * faces[f].e, M * faces[f].e_h, M * e_xi};
    const std::vector<double> &P = geometric_products(pose.eta);
    for (unsigned int k = 0; k < n; ++k)
      {
        double g = 0.0;
        for (unsigned int c = 0; c < 6; ++c)
          g += s[c] * P[(6 + 6 * f + c) * n + k];
        Q[o + 6 + k] -= g;
      }
  }

  double
  FloatingFrameBody::geometric_energy(const BodyPose                   &pose,
                                      const Vector<double>             &v,
                                      const std::vector<InterfaceLoad> &loads,
                                      const unsigned int                o) const
  {
    if (!stiffens() || second_order_inertia)
      return 0.0;
    return 0.5 * geometric_stiffness(v, o, loads).matrix_norm_square(pose.eta);
  }

  double
  FloatingFrameBody::strain_energy(const BodyPose &pose) const
  {
    double e = 0.0;
    for (unsigned int k = 0; k < n; ++k)
      e += 0.5 * stiffness[k] * pose.eta[k] * pose.eta[k];
    return e;
  }

  double
  FloatingFrameBody::damping_power(const Vector<double> &v, const unsigned int o) const
  {
    double p = 0.0;
    for (unsigned int k = 0; k < n; ++k)
      p += damping_coefficient[k] * v[o + 6 + k] * v[o + 6 + k];
    return p;
  }
} // namespace flexmbd
