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

  void
  FloatingFrameBody::add_interface(Interface face)
  {
    Assert(!stiffens(), dealii::ExcMessage("the geometric stiffness has cases per interface"));
    face.fit_to_modes(n);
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
    if (moments_at.holds(eta))
      return;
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
    stiffening.add_mass_matrix(pose.eta, M, o);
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
    if (stiffening.has_second_order_kinematics())
      Qw += stiffening.rotation_forces(pose.eta, v, o);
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
    stiffening = GeometricStiffening(std::move(cases), second_order_kinematics, faces);
  }

  void
  FloatingFrameBody::add_geometric_forces(const BodyPose                   &pose,
                                          const Vector<double>             &v,
                                          const std::vector<InterfaceLoad> &loads,
                                          Vector<double>                   &Q,
                                          const unsigned int                o) const
  {
    stiffening.add_forces(pose.eta, v, faces, loads, Q, o);
  }

  void
  FloatingFrameBody::add_interface_geometric_forces(const BodyPose      &pose,
                                                    const unsigned int   f,
                                                    const InterfaceLoad &load,
                                                    Vector<double>      &Q,
                                                    const unsigned int   o) const
  {
    AssertIndexRange(f, faces.size());
    stiffening.add_interface_forces(pose.eta, f, faces[f], load, Q, o);
  }

  double
  FloatingFrameBody::geometric_energy(const BodyPose                   &pose,
                                      const Vector<double>             &v,
                                      const std::vector<InterfaceLoad> &loads,
                                      const unsigned int                o) const
  {
    return stiffening.energy(pose.eta, v, faces, loads, o);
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
