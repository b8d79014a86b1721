// A substructure's nodes following its floating frame and modes (SubstructureKinematics,
// doc/theory.md Sec. 3.2), on the three-bar mesh (8 Q2 per bar, 1377 DoFs) with Q a
// substructure of three smooth fields (bending-like xi^2 and xi^3 in the plane, xi^2 out of
// it; the kinematics takes any fields) and P, L deformable, the hinges of prm/three_bar.prm:
//  - a rigid motion given at the frame points (70 degrees about a skew axis and a translation)
//    is what every node of Q gets, to round-off;
//  - nodal forces on Q condensed on its coordinates keep their resultant force and moment;
//  - the mass over the coordinates (from the Gram matrix of the fields) gives the kinetic
//    energy of the FE mass with the expanded velocity, at a turned and deformed state with
//    the frame and the modes moving; a translation gives m |v|^2 / 2;
//  - the inertia: J^T M_FE x'' (x'' by central differences of the expanded velocity along a
//    trajectory) equals M(z) z'' + the Coriolis forces;
//  - the condensed tangent, factorized at that turned and deformed state with the hinges
//    pulling, solves the condensed residual: (F(u + eps x) - F(u - eps x)) / (2 eps) = r for
//    x = K^-1 r, to O(eps^2).

#include <deal.II/base/mpi.h>

#include <cmath>

#include "check.h"
#include "rotation_about.h"
#include "three_bar_model.h"

using namespace dealii;
using namespace flexmbd;

namespace
{
  /** Three smooth fields over Q's nodes (none of them affine), and Q's centroid. */
  std::vector<Vector<double>>
  fields_on(const SolidModel &model, const material_id Q, Tensor<1, 3> &centroid)
  {
    const auto              nodes   = model.nodal_layout();
    const std::vector<bool> outside = model.dofs_outside(Q);
    const unsigned int      n       = model.n_dofs();
    unsigned int            count   = 0;
    centroid                        = Tensor<1, 3>();
    for (unsigned int i = 0; i < n; ++i)
      if (!outside[i] && nodes.component[i] == 0)
        {
          centroid += Tensor<1, 3>(nodes.position[i]);
          ++count;
        }
    centroid /= count;
    Tensor<1, 3> far;
    for (unsigned int i = 0; i < n; ++i)
      if (!outside[i] && (Tensor<1, 3>(nodes.position[i]) - centroid).norm() > far.norm())
        far = Tensor<1, 3>(nodes.position[i]) - centroid;
    const double                half = far.norm();
    const Tensor<1, 3>          d = far / half, z({0.0, 0.0, 1.0}), normal = cross_product_3d(z, d);
    std::vector<Vector<double>> fields(3, Vector<double>(n));
    for (unsigned int i = 0; i < n; ++i)
      if (!outside[i])
        {
          const double xi = (Tensor<1, 3>(nodes.position[i]) - centroid) * d / half;
          const auto   c  = nodes.component[i];
          fields[0](i)    = xi * xi * normal[c];
          fields[1](i)    = xi * xi * xi * normal[c];
          fields[2](i)    = xi * xi * z[c];
        }
    return fields;
  }

  /** 1/2 w^T M w with the FE consistent mass. */
  double
  fe_kinetic(const SolidModel &model, const FieldVector &w)
  {
    FieldVector Mw;
    model.initialize_vector(Mw);
    model.mass().vmult(Mw, w);
    return 0.5 * (w * Mw);
  }
} // namespace

int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize        mpi(argc, argv, 1);
  SubstructureKinematics::Body            Q_body;
  std::unique_ptr<SubstructureKinematics> standalone;
  test::ThreeBarModel                     three_bar(
      false,
      [&](test::ThreeBarModel &t) {
        SolidModel &m  = *t.model;
        Q_body.id      = t.bodies[1].id;
        Q_body.name    = "Q";
        Q_body.modes   = fields_on(m, Q_body.id, Q_body.origin);
        Q_body.damping = {0.0, 0.0, 0.0};
        // Without stiffness: the standalone kinematics' forces are its Coriolis forces.
        Q_body.eigenvalues = {0.0, 0.0, 0.0};
        standalone = std::make_unique<SubstructureKinematics>(m.dof_handler(),
                                                              m.reference_mapping(),
                                                              m.dof_handler().locally_owned_dofs(),
                                                              std::vector{Q_body},
                                                              m.mass(),
                                                              MPI_COMM_WORLD);
        SubstructureKinematics::Body with_stiffness = Q_body;
        with_stiffness.eigenvalues                  = {4e6, 2e7, 9e6};
        m.set_up_substructures({with_stiffness});
      },
      true);
  SolidModel                  &model     = *three_bar.model;
  SubstructureKinematics      &kin       = *standalone;
  const std::vector<unsigned> &c         = kin.carriers(0);
  const auto                   X         = kin.frame_points(0);
  const Tensor<1, 3>           X0        = X[0];
  const auto                   nodes     = model.nodal_layout();
  const std::vector<bool>      outside_Q = model.dofs_outside(Q_body.id);
  const unsigned int           n         = model.n_dofs();
  FieldVector                  u, v, zero, field, velocity;
  for (FieldVector *w : {&u, &v, &zero, &field, &velocity})
    model.initialize_vector(*w);
  test::check_close("carriers: 12 frame coordinates and 3 modal ones", c.size(), 15, 0.0);

  // A rigid motion at the frame points moves every node of Q rigidly.
  const Tensor<2, 3> R = test::rotation(70.0, Tensor<1, 3>({1.0, -2.0, 0.5}));
  const Tensor<1, 3> t({3.0, -1.0, 2.0});
  const auto set_frame = [&](FieldVector &w, const Tensor<2, 3> &Rk, const Tensor<1, 3> &tk) {
    for (unsigned int k = 0; k < 4; ++k)
      {
        const Tensor<1, 3> d = Rk * (X[k] - X0) + X0 + tk - X[k];
        for (unsigned int a = 0; a < 3; ++a)
          w(c[3 * k + a]) = d[a];
      }
  };
  set_frame(u, R, t);
  kin.set_state(u, zero);
  kin.expand_displacement(field);
  double rigid_error = 0.0;
  for (unsigned int i = 0; i < n; ++i)
    if (!outside_Q[i])
      {
        const Tensor<1, 3> Xi(nodes.position[i]);
        const Tensor<1, 3> expected = R * (Xi - X0) + X0 + t - Xi;
        rigid_error = std::max(rigid_error, std::abs(field(i) - expected[nodes.component[i]]));
      }
  test::check_below("a rigid motion at the frame points: max |u - u_rigid| at Q's nodes (mm)",
                    rigid_error,
                    1e-11);

  // Nodal forces on Q keep their resultant force and moment (at the reference state).
  u = 0.0;
  kin.set_state(u, zero);
  FieldVector  f(zero);
  Tensor<1, 3> force, moment;
  for (unsigned int i = 0; i < n; ++i)
    if (!outside_Q[i])
      {
        f(i) = std::sin(0.37 * i) + 0.2;
        Tensor<1, 3> fi;
        fi[nodes.component[i]] = f(i);
        force += fi;
        moment += cross_product_3d(Tensor<1, 3>(nodes.position[i]) - X0, fi);
      }
  kin.condense(f);
  Tensor<1, 3> condensed_force, condensed_moment;
  for (unsigned int k = 0; k < 4; ++k)
    {
      Tensor<1, 3> fk;
      for (unsigned int a = 0; a < 3; ++a)
        fk[a] = f(c[3 * k + a]);
      condensed_force += fk;
      condensed_moment += cross_product_3d(X[k] - X0, fk);
    }
  test::check_below("condensed nodal forces: |resultant - sum f| / |sum f|",
                    (condensed_force - force).norm() / force.norm(),
                    1e-12);
  test::check_below("condensed nodal forces: |moment - sum X x f| / |sum X x f|",
                    (condensed_moment - moment).norm() / moment.norm(),
                    1e-12);
  double followers = 0.0;
  for (unsigned int i = 0; i < n; ++i)
    if (!outside_Q[i] && kin.is_follower(i))
      followers = std::max(followers, std::abs(f(i)));
  test::check_below("the followers' forces after condensing", followers, 0.0);

  // Kinetic energy: a translation, then a turned, deformed, moving state against the FE mass.
  const double m       = model.mass_of(Q_body.id);
  const auto   kinetic = [&](const FieldVector &state_u, const FieldVector &state_v) {
    kin.set_state(state_u, state_v);
    FieldVector Mv(zero);
    kin.add_mass_vmult(Mv, state_v);
    return 0.5 * (state_v * Mv);
  };
  const Tensor<1, 3> v0({1500.0, -300.0, 200.0});
  kin.rigid_velocity(v0, Tensor<1, 3>(), X0, v);
  test::check_close("translation: kinetic energy vs m |v|^2 / 2",
                    kinetic(u, v),
                    0.5 * m * v0.norm_square(),
                    1e-12);
  const Tensor<2, 3> R30 = test::rotation(30.0, Tensor<1, 3>({0.0, 0.0, 1.0}));
  set_frame(u, R30, Tensor<1, 3>({2.0, 1.0, 0.0}));
  for (unsigned int j = 0; j < 3; ++j)
    u(c[12 + j]) = 0.8 - 0.5 * j;
  kin.rigid_velocity(v0, Tensor<1, 3>({10.0, -5.0, 40.0}), X0, v);
  for (unsigned int k = 0; k < 15; ++k)
    v(c[k]) += 30.0 * std::cos(1.3 * k); // and a strain rate of the frame, moving modes
  const double E_coordinates = kinetic(u, v);
  kin.expand_velocity(velocity);
  FieldVector Q_velocity(zero);
  for (unsigned int i = 0; i < n; ++i)
    if (!outside_Q[i])
      Q_velocity(i) = velocity(i);
  test::check_close("turned, deformed, moving: 1/2 z'^T M(z) z' vs 1/2 x'^T M_FE x'",
                    E_coordinates,
                    fe_kinetic(model, Q_velocity),
                    1e-11);

  // The inertia: J^T M_FE x'' = M(z) z'' + Coriolis, along z(s) = z + s z' + s^2/2 z''.
  FieldVector acceleration(zero);
  for (unsigned int k = 0; k < 15; ++k)
    acceleration(c[k]) = 1e5 * std::sin(0.7 * k + 0.3);
  const double h          = 1e-6;
  const auto   x_velocity = [&](const double s) {
    FieldVector us(u), vs(v), xs(zero);
    us.add(s, v, 0.5 * s * s, acceleration);
    vs.add(s, acceleration);
    kin.set_state(us, vs);
    kin.expand_velocity(xs);
    FieldVector on_Q(zero);
    for (unsigned int i = 0; i < n; ++i)
      if (!outside_Q[i])
        on_Q(i) = xs(i);
    return on_Q;
  };
  FieldVector x_acceleration = x_velocity(h);
  x_acceleration -= x_velocity(-h);
  x_acceleration *= 0.5 / h;
  FieldVector inertia(zero);
  model.mass().vmult(inertia, x_acceleration);
  kin.set_state(u, v);
  kin.condense(inertia);
  FieldVector generalized(zero), damping_forces(zero);
  kin.add_mass_vmult(generalized, acceleration);
  kin.add_forces(generalized, damping_forces, 0.0); // Coriolis only: no stiffness
  generalized -= inertia;
  test::check_below("|J^T M_FE x'' - M(z) z'' - Coriolis| / |J^T M_FE x''|",
                    generalized.l2_norm() / inertia.l2_norm(),
                    1e-7);

  // The condensed tangent of the model (Q with stiffness, hinges) at the turned, deformed state.
  const double              beta = 0.25 * 1.05 * 1.05, dt = 2.5e-4;
  const TangentCoefficients hht{1.0 / (beta * dt * dt), 0.0, 1.0};
  SystemForces              forces;
  model.evaluate(0.0, u, zero, forces, &hht);
  const FieldVector r(forces.internal);
  FieldVector       x(zero);
  model.solve_tangent(x, r);
  const double epsilon  = 1e-5 / x.linfty_norm();
  const auto   residual = [&](const double s) {
    FieldVector us(u), Mx(zero);
    us.add(s, x);
    model.evaluate(0.0, us, zero, forces, nullptr);
    FieldVector sx(x);
    sx *= s;
    model.mass_vmult(Mx, sx);
    FieldVector F(forces.internal);
    F.add(hht.mass, Mx);
    return F;
  };
  FieldVector F = residual(epsilon);
  F -= residual(-epsilon);
  F *= 0.5 / epsilon;
  F -= r;
  test::check_below("turned and deformed: |(F(u + eps x) - F(u - eps x)) / (2 eps) - r| / |r|",
                    F.l2_norm() / r.l2_norm(),
                    1e-6);
  return test::result();
}
