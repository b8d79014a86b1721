#include <deal.II/base/symmetric_tensor.h>

#include <flexmbd/multibody/multibody_system.h>
#include <flexmbd/multibody/rotation.h>

#include <cmath>

namespace flexmbd
{
  unsigned int
  MultibodySystem::add_body(FloatingFrameBody body)
  {
    body_list.push_back(std::move(body));
    return body_list.size() - 1;
  }

  void
  MultibodySystem::add_joint(RevoluteConstraint joint)
  {
    joint_list.push_back(std::move(joint));
  }

  void
  MultibodySystem::add_moment(MomentLoad load)
  {
    moments.push_back(std::move(load));
  }

  void
  MultibodySystem::setup(const double tolerance)
  {
    offsets.clear();
    n_v = 0;
    for (const auto &b : body_list)
      {
        offsets.push_back(n_v);
        n_v += b.n_velocities();
      }
    // Redundant equations at the reference configuration: a row whose part orthogonal to the
    // rows kept before it is below tolerance x its own norm depends on them.
    const auto         q0 = reference_configuration();
    Vector<double>     phi;
    FullMatrix<double> B;
    all_constraints(q0, phi, B);
    std::vector<Vector<double>> basis;
    active.clear();
    dropped.clear();
    row_of.assign(B.m(), -1);
    static const char *labels[5] = {"x", "y", "z", "axis.h", "axis.k"};
    for (unsigned int r = 0; r < B.m(); ++r)
      {
        Vector<double> row(n_v);
        for (unsigned int c = 0; c < n_v; ++c)
          row[c] = B(r, c);
        const double norm = row.l2_norm();
        for (unsigned int pass = 0; pass < 2; ++pass) // twice is enough (Kahan)
          for (const auto &b : basis)
            row.add(-(row * b), b);
        const double rest = row.l2_norm();
        if (norm == 0.0 || rest <= tolerance * norm)
          {
            dropped.push_back(joint_list[r / 5].name() + "/" + labels[r % 5]);
            continue;
          }
        row /= rest;
        basis.push_back(row);
        row_of[r] = active.size();
        active.push_back(r);
      }
  }

  std::vector<BodyPose>
  MultibodySystem::reference_configuration() const
  {
    std::vector<BodyPose> q(body_list.size());
    for (unsigned int b = 0; b < body_list.size(); ++b)
      {
        q[b].R = body_list[b].origin();
        q[b].A = Tensor<2, 3>(dealii::unit_symmetric_tensor<3>());
        q[b].eta.reinit(body_list[b].n_modes());
      }
    return q;
  }

  void
  MultibodySystem::advance(std::vector<BodyPose> &q, const Vector<double> &dz) const
  {
    for (unsigned int b = 0; b < body_list.size(); ++b)
      {
        const unsigned int o = offsets[b];
        Tensor<1, 3>       dpi;
        for (unsigned int i = 0; i < 3; ++i)
          {
            q[b].R[i] += dz[o + i];
            dpi[i] = dz[o + 3 + i];
          }
        q[b].A = q[b].A * rotation::exp(dpi);
        for (unsigned int k = 0; k < q[b].eta.size(); ++k)
          q[b].eta[k] += dz[o + 6 + k];
      }
  }

  void
  MultibodySystem::all_constraints(const std::vector<BodyPose> &q,
                                   Vector<double>              &phi,
                                   FullMatrix<double>          &B) const
  {
    const unsigned int m = RevoluteConstraint::n_equations * joint_list.size();
    if (phi.size() != m)
      phi.reinit(m);
    if (B.m() != m || B.n() != n_v)
      B.reinit(m, n_v);
    for (unsigned int j = 0; j < joint_list.size(); ++j)
      joint_list[j].evaluate(
          body_list, q, offsets, phi.data() + RevoluteConstraint::n_equations * j, B, 5 * j);
  }

  void
  MultibodySystem::evaluate(const double                 t,
                            const std::vector<BodyPose> &q,
                            const Vector<double>        &v,
                            Evaluation                  &r) const
  {
    if (r.M.m() != n_v)
      {
        r.M.reinit(n_v, n_v);
        r.Q.reinit(n_v);
      }
    else
      {
        r.M = 0.0;
        r.Q = 0.0;
      }
    for (unsigned int b = 0; b < body_list.size(); ++b)
      {
        body_list[b].add_mass_matrix(q[b], r.M, offsets[b]);
        body_list[b].add_forces(q[b], v, r.Q, offsets[b]);
      }
    add_moment_forces(t, q, r.Q);
    all_constraints(q, phi_all, B_all);
    if (r.phi.size() != active.size() || r.B.n() != n_v)
      {
        r.phi.reinit(active.size());
        r.B.reinit(active.size(), n_v);
      }
    for (unsigned int i = 0; i < active.size(); ++i)
      {
        r.phi[i] = phi_all[active[i]];
        for (unsigned int c = 0; c < n_v; ++c)
          r.B(i, c) = B_all(active[i], c);
      }
  }

  void
  MultibodySystem::add_moment_forces(const double                 t,
                                     const std::vector<BodyPose> &q,
                                     Vector<double>              &Q) const
  {
    // A moment m on a face does the virtual work m . A (dpi + Phi_r deta).
    for (const auto &load : moments)
      {
        const auto        &face = body_list[load.body].interfaces()[load.face];
        const Tensor<1, 3> mb =
            transpose(q[load.body].A) * (load.amplitude->value(t) * load.moment);
        const unsigned int o = offsets[load.body];
        for (unsigned int i = 0; i < 3; ++i)
          {
            Q[o + 3 + i] += mb[i];
            for (unsigned int k = 0; k < face.rotation_modes.n(); ++k)
              Q[o + 6 + k] += face.rotation_modes(i, k) * mb[i];
          }
      }
  }

  double
  MultibodySystem::external_power(const double                 t,
                                  const std::vector<BodyPose> &q,
                                  const Vector<double>        &v) const
  {
    Vector<double> Q(n_v);
    add_moment_forces(t, q, Q);
    return Q * v;
  }

  double
  MultibodySystem::kinetic_energy(const std::vector<BodyPose> &q, const Vector<double> &v) const
  {
    FullMatrix<double> M(n_v, n_v);
    for (unsigned int b = 0; b < body_list.size(); ++b)
      body_list[b].add_mass_matrix(q[b], M, offsets[b]);
    return 0.5 * M.matrix_norm_square(v);
  }

  double
  MultibodySystem::strain_energy(const std::vector<BodyPose> &q) const
  {
    double e = 0.0;
    for (unsigned int b = 0; b < body_list.size(); ++b)
      e += body_list[b].strain_energy(q[b]);
    return e;
  }

  double
  MultibodySystem::damping_power(const Vector<double> &v) const
  {
    double p = 0.0;
    for (unsigned int b = 0; b < body_list.size(); ++b)
      p += body_list[b].damping_power(v, offsets[b]);
    return p;
  }
} // namespace flexmbd
