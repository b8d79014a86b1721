#include <deal.II/base/symmetric_tensor.h>

#include <flexmbd/multibody/multibody_system.h>
#include <flexmbd/multibody/rotation.h>

#include <algorithm>
#include <cmath>
#include <tuple>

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
    first_row.clear();
    unsigned int n_all = 0;
    for (const auto &j : joint_list)
      {
        first_row.push_back(n_all);
        n_all += j.n_equations();
      }
    // Redundant equations at the reference configuration: a row whose part orthogonal to the
    // rows kept before it is below tolerance x its own norm depends on them.
    const auto         q0 = reference_configuration();
    Vector<double>     phi;
    FullMatrix<double> B;
    all_constraints(0.0, q0, phi, B);
    std::vector<Vector<double>> basis;
    active.clear();
    dropped.clear();
    row_of.assign(B.m(), -1);
    static const char *labels[RevoluteConstraint::max_equations] = {
        "x", "y", "z", "axis.h", "axis.k", "drive"};
    for (unsigned int j = 0; j < joint_list.size(); ++j)
      for (unsigned int e = 0; e < joint_list[j].n_equations(); ++e)
        {
          const unsigned int r = first_row[j] + e;
          Vector<double>     row(n_v);
          for (unsigned int c = 0; c < n_v; ++c)
            row[c] = B(r, c);
          const double norm = row.l2_norm();
          for (unsigned int pass = 0; pass < 2; ++pass) // twice is enough (Kahan)
            for (const auto &b : basis)
              row.add(-(row * b), b);
          const double rest = row.l2_norm();
          if (norm == 0.0 || rest <= tolerance * norm)
            {
              dropped.push_back(joint_list[j].name() + "/" + labels[e]);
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
  MultibodySystem::all_constraints(const double                 t,
                                   const std::vector<BodyPose> &q,
                                   Vector<double>              &phi,
                                   FullMatrix<double>          &B) const
  {
    const unsigned int m =
        joint_list.empty() ? 0 : first_row.back() + joint_list.back().n_equations();
    if (phi.size() != m)
      phi.reinit(m);
    if (B.m() != m || B.n() != n_v)
      B.reinit(m, n_v);
    for (unsigned int j = 0; j < joint_list.size(); ++j)
      joint_list[j].evaluate(t, body_list, q, offsets, phi.data() + first_row[j], B, first_row[j]);
  }

  void
  MultibodySystem::rheonomic_terms(const double                 t,
                                   const std::vector<BodyPose> &q,
                                   const Vector<double>        &v,
                                   Vector<double>              &phi_t,
                                   Vector<double>              &c) const
  {
    phi_t.reinit(active.size());
    c.reinit(active.size());
    // Phi_6 is linear in (sin theta_p, cos theta_p): d/dt at fixed q is theta_p' Phi_6(theta_p
    // + pi/2), and d^2/dt^2 adds -theta_p'^2 Phi_6 (Eq. 39); only theta_p', theta_p'' are
    // differences (of the amplitude).
    constexpr unsigned int m = RevoluteConstraint::max_equations;
    const unsigned int     r = RevoluteConstraint::drive_equation;
    FullMatrix<double>     B0(m, n_v), B90(m, n_v);
    double                 p0[m], p90[m];
    for (unsigned int j = 0; j < joint_list.size(); ++j)
      {
        const int k = kept_row(j, r);
        if (k < 0)
          continue;
        const auto  &joint   = joint_list[j];
        const double theta_p = joint.driven_angle(t);
        double       rate, acceleration;
        joint.driven_rates(t, rate, acceleration);
        joint.evaluate_at_angle(theta_p, body_list, q, offsets, p0, B0, 0);
        joint.evaluate_at_angle(theta_p + 0.5 * M_PI, body_list, q, offsets, p90, B90, 0);
        double B90v = 0.0;
        for (unsigned int i = 0; i < n_v; ++i)
          B90v += B90(r, i) * v[i];
        phi_t[k] = rate * p90[r];
        c[k]     = 2.0 * rate * B90v + acceleration * p90[r] - rate * rate * p0[r];
      }
  }

  double
  MultibodySystem::drive_moment(const unsigned int j, const Vector<double> &lambda) const
  {
    // The driver's generalized force on face a's rotation about the axis is
    // -lambda dphi/dtheta_a = -lambda cos(theta - theta_p) = -lambda (to the tolerance^2).
    const int k = kept_row(j, RevoluteConstraint::drive_equation);
    return k >= 0 ? -lambda[k] : 0.0;
  }

  double
  MultibodySystem::driver_power(const double                 t,
                                const std::vector<BodyPose> &q,
                                const Vector<double>        &v,
                                const Vector<double>        &lambda) const
  {
    constexpr unsigned int m     = RevoluteConstraint::max_equations;
    const unsigned int     r     = RevoluteConstraint::drive_equation;
    double                 power = 0.0;
    FullMatrix<double>     B(m, n_v);
    double                 phi[m];
    for (unsigned int j = 0; j < joint_list.size(); ++j)
      {
        const int k = kept_row(j, r);
        if (k < 0)
          continue;
        joint_list[j].evaluate(t, body_list, q, offsets, phi, B, 0);
        double Bv = 0.0;
        for (unsigned int i = 0; i < n_v; ++i)
          Bv += B(r, i) * v[i];
        power -= lambda[k] * Bv;
      }
    return power;
  }

  void
  MultibodySystem::add_joint_face_loads(const unsigned int               j,
                                        const std::vector<BodyPose>     &q,
                                        const double                    *l,
                                        const std::vector<Tensor<1, 3>> &on_a,
                                        const std::vector<Tensor<1, 3>> &on_b,
                                        InterfaceLoad                   *on_face_a,
                                        InterfaceLoad                   *on_face_b) const
  {
    const auto        &joint = joint_list[j];
    const Tensor<1, 3> f({-l[0], -l[1], -l[2]});
    for (const auto &[end, sign, gradient, load] :
         {std::make_tuple(joint.end_a(), 1.0, &on_a, on_face_a),
          std::make_tuple(joint.end_b(), -1.0, &on_b, on_face_b)})
      {
        if (load == nullptr)
          continue;
        load->force += transpose(q[end.body].A) * (sign * f);
        for (unsigned int r = 3; r < joint.n_equations(); ++r)
          load->moment -= l[r] * (*gradient)[r];
      }
  }

  void
  MultibodySystem::interface_loads(const double                             t,
                                   const std::vector<BodyPose>             &q,
                                   const Vector<double>                    &lambda,
                                   std::vector<std::vector<InterfaceLoad>> &loads) const
  {
    zero_interface_loads(loads);
    // The constraint forces -B^T lambda restricted to each face (Eq. 40).
    std::vector<Tensor<1, 3>> on_a, on_b;
    for (unsigned int j = 0; j < joint_list.size(); ++j)
      {
        const auto &joint = joint_list[j];
        double      l[RevoluteConstraint::max_equations];
        for (unsigned int r = 0; r < joint.n_equations(); ++r)
          {
            const int k = kept_row(j, r);
            l[r]        = k >= 0 ? lambda[k] : 0.0;
          }
        joint.rotation_gradients(t, body_list, q, on_a, on_b);
        const auto face_load = [&](const auto &end) {
          return end.body < 0 ? nullptr : &loads[end.body][end.face];
        };
        add_joint_face_loads(
            j, q, l, on_a, on_b, face_load(joint.end_a()), face_load(joint.end_b()));
      }
    for (const auto &m : moments)
      loads[m.body][m.face].moment += transpose(q[m.body].A) * (m.amplitude->value(t) * m.moment);
  }

  void
  MultibodySystem::geometric_force_gradient(const double                 t,
                                            const std::vector<BodyPose> &q,
                                            FullMatrix<double>          &G) const
  {
    G.reinit(n_v, active.size());
    if (!interface_loads_stiffen())
      return;
    // Column k: the geometric-stiffness forces of the face loads of lambda = e_k alone.
    std::vector<Tensor<1, 3>> on_a, on_b;
    Vector<double>            column(n_v);
    for (unsigned int j = 0; j < joint_list.size(); ++j)
      {
        const auto &joint = joint_list[j];
        joint.rotation_gradients(t, body_list, q, on_a, on_b);
        for (unsigned int r = 0; r < joint.n_equations(); ++r)
          {
            const int k = kept_row(j, r);
            if (k < 0)
              continue;
            double l[RevoluteConstraint::max_equations] = {};
            l[r]                                        = 1.0;
            InterfaceLoad load_a, load_b;
            add_joint_face_loads(j, q, l, on_a, on_b, &load_a, &load_b);
            column = 0.0;
            for (const auto &[end, load] :
                 {std::make_pair(joint.end_a(), &load_a), std::make_pair(joint.end_b(), &load_b)})
              if (end.body >= 0)
                body_list[end.body].add_interface_geometric_forces(
                    q[end.body], end.face, *load, column, offsets[end.body]);
            for (unsigned int i = 0; i < n_v; ++i)
              G(i, k) = column[i];
          }
      }
  }

  void
  MultibodySystem::evaluate(const double                 t,
                            const std::vector<BodyPose> &q,
                            const Vector<double>        &v,
                            Evaluation                  &r,
                            const Vector<double>        *lambda) const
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
    if (stiffens())
      {
        if (lambda && interface_loads_stiffen())
          interface_loads(t, q, *lambda, loads_scratch);
        else
          zero_interface_loads(loads_scratch);
        for (unsigned int b = 0; b < body_list.size(); ++b)
          body_list[b].add_geometric_forces(q[b], v, loads_scratch[b], r.Q, offsets[b]);
      }
    all_constraints(t, q, phi_all, B_all);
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
    // A moment m on a face does the virtual work m . A (dpi + (dtheta/deta) deta).
    for (const auto &load : moments)
      {
        const Tensor<1, 3> mb =
            transpose(q[load.body].A) * (load.amplitude->value(t) * load.moment);
        body_list[load.body].interfaces()[load.face].add_moment_forces(
            q[load.body], mb, Q, offsets[load.body]);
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

  void
  MultibodySystem::zero_interface_loads(std::vector<std::vector<InterfaceLoad>> &loads) const
  {
    loads.resize(body_list.size());
    for (unsigned int b = 0; b < body_list.size(); ++b)
      loads[b].assign(body_list[b].interfaces().size(), InterfaceLoad());
  }

  bool
  MultibodySystem::stiffens() const
  {
    return std::any_of(body_list.begin(), body_list.end(), [](const FloatingFrameBody &b) {
      return b.stiffens();
    });
  }

  double
  MultibodySystem::strain_energy(const std::vector<BodyPose> &q,
                                 const double                 t,
                                 const Vector<double>        *v,
                                 const Vector<double>        *lambda) const
  {
    double e = 0.0;
    for (unsigned int b = 0; b < body_list.size(); ++b)
      e += body_list[b].strain_energy(q[b]);
    if (v && lambda && interface_loads_stiffen())
      {
        interface_loads(t, q, *lambda, loads_scratch);
        for (unsigned int b = 0; b < body_list.size(); ++b)
          e += body_list[b].geometric_energy(q[b], *v, loads_scratch[b], offsets[b]);
      }
    return e;
  }

  bool
  MultibodySystem::interface_loads_stiffen() const
  {
    return std::any_of(body_list.begin(), body_list.end(), [](const FloatingFrameBody &b) {
      return b.interface_loads_act_as_forces();
    });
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
