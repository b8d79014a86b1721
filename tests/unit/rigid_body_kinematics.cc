// A rigid body's nodes following four masters (RigidBodyKinematics, doc/theory.md Sec. 3.1),
// on the three-bar mesh (8 Q2 per bar, 1377 DoFs) with the crank P (a 10 x 10 x 400 mm prism
// from A to B) rigid and Q, L deformable, the hinges of prm/three_bar.prm:
//  - twelve masters, all DoFs of P; a rigid motion given at the masters (70 degrees about a
//    skew axis, and a translation) is what every node of P gets, to round-off; Q and L keep
//    their values;
//  - nodal forces on P condensed on its masters keep their resultant force and moment (about
//    the origin), and the followers' entries become zero;
//  - the condensed mass T^T M T gives P's rigid kinetic energy in closed form: m |v|^2 / 2 for
//    a translation, I omega^2 / 2 with I = m (L^2 + a^2) / 12 for a spin about its centre;
//  - the rigid motion strains nothing (strain energy ~ 0 with the 1000x stiffened material);
//  - the condensed tangent T^T K T, factorized, solves the condensed residual: for
//    x = (T^T K T)^-1 r the central difference (F(eps x) - F(-eps x)) / (2 eps) of the
//    condensed residual equals r to O(eps^2), and x itself moves P rigidly (expand(x) = x).

#include <deal.II/base/mpi.h>

#include <cmath>
#include <set>

#include "check.h"
#include "rotation_about.h"
#include "three_bar_model.h"

using namespace dealii;
using namespace flexmbd;

int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  test::ThreeBarModel              three_bar(true);
  SolidModel                      &model  = *three_bar.model;
  const auto                      &bodies = three_bar.bodies;
  const double                     rho    = test::ThreeBarModel::density;
  const RigidBodyKinematics       &rigid  = *model.rigid_body_kinematics();

  const SolidModel::NodalLayout        nodes = model.nodal_layout();
  const unsigned int                   n     = model.n_dofs();
  std::vector<bool>                    in_P(n, false);
  std::vector<types::global_dof_index> indices(model.dof_handler().get_fe().n_dofs_per_cell());
  for (const auto &cell : model.dof_handler().active_cell_iterators())
    if (cell->material_id() == bodies[0].id)
      {
        cell->get_dof_indices(indices);
        for (const auto i : indices)
          in_P[i] = true;
      }
  test::check_close("rigid bodies", rigid.frames().size(), 1, 0.0);
  const std::array<unsigned int, 12> &masters = rigid.frames()[0].masters;
  test::check_close(
      "masters of P",
      std::count_if(masters.begin(), masters.end(), [&](unsigned int i) { return in_P[i]; }),
      12,
      0.0);
  test::check_close(
      "distinct masters", std::set<unsigned int>(masters.begin(), masters.end()).size(), 12, 0.0);

  // A rigid motion of P given at its masters only.
  const Tensor<2, 3> R = test::rotation(70.0, Tensor<1, 3>({0.3, -0.5, 1.0}));
  const Tensor<1, 3> t({3.0, -2.0, 0.5});
  const auto         rigid_field = [&](const unsigned int i) {
    const Tensor<1, 3> X = nodes.position[i];
    return (R * X - X + t)[nodes.component[i]];
  };
  FieldVector u;
  model.initialize_vector(u);
  for (unsigned int i = 0; i < n; ++i)
    u(i) = in_P[i] ? 0.0 : std::sin(0.1 * i);
  for (const unsigned int i : masters)
    u(i) = rigid_field(i);
  rigid.expand(u);
  double off_P = 0.0, off_Q = 0.0;
  for (unsigned int i = 0; i < n; ++i)
    if (in_P[i])
      off_P = std::max(off_P, std::abs(u(i) - rigid_field(i)));
    else
      off_Q = std::max(off_Q, std::abs(u(i) - std::sin(0.1 * i)));
  test::check_below("P's nodes off the rigid motion (mm)", off_P, 1e-10);
  test::check_below("Q's and L's entries changed", off_Q, 0.0);

  // Its strain energy: none, with the stiffened material.
  SystemForces forces;
  FieldVector  zero;
  model.initialize_vector(zero);
  for (unsigned int i = 0; i < n; ++i)
    if (!in_P[i])
      u(i) = 0.0;
  model.evaluate(0.0, u, zero, forces, nullptr);
  test::check_below("strain energy of the rigid motion (N mm)", forces.strain_energy, 1e-9);

  // Forces condensed: the resultant force and moment are kept.
  FieldVector f;
  model.initialize_vector(f);
  for (unsigned int i = 0; i < n; ++i)
    f(i) = std::sin(0.37 * i) + 0.5 * std::cos(1.3 * i);
  const auto resultant = [&](const FieldVector &g, const bool P_only) {
    Tensor<1, 3> force, moment;
    for (unsigned int i = 0; i < n; ++i)
      if (in_P[i] == P_only)
        {
          Tensor<1, 3> e;
          e[nodes.component[i]] = g(i);
          force += e;
          moment += cross_product_3d(nodes.position[i], e);
        }
    return std::make_pair(force, moment);
  };
  const auto  before = resultant(f, true), before_rest = resultant(f, false);
  FieldVector condensed(f);
  rigid.condense(condensed);
  const auto after = resultant(condensed, true), after_rest = resultant(condensed, false);
  test::check_below("|resultant force change| / |force|",
                    (after.first - before.first).norm() / before.first.norm(),
                    1e-12);
  test::check_below("|resultant moment change| / |moment|",
                    (after.second - before.second).norm() / before.second.norm(),
                    1e-12);
  test::check_below(
      "Q's and L's forces changed", (after_rest.first - before_rest.first).norm(), 0.0);
  double at_followers = 0.0;
  for (unsigned int i = 0; i < n; ++i)
    if (rigid.is_follower(i))
      at_followers = std::max(at_followers, std::abs(condensed(i)));
  test::check_below("condensed forces at the followers", at_followers, 0.0);

  // Kinetic energy of P's rigid velocities from the condensed mass.
  const double a = 10.0, L = 400.0, m = rho * a * a * L;
  const auto   kinetic = [&](const Tensor<1, 3> &velocity, const Tensor<1, 3> &omega) {
    FieldVector v, Mv;
    model.initialize_vector(v);
    model.initialize_vector(Mv);
    const Point<3> centre(0.0, 200.0, 0.0);
    for (const unsigned int i : masters)
      v(i) = (velocity + cross_product_3d(omega, nodes.position[i] - centre))[nodes.component[i]];
    rigid.expand(v);
    model.mass_vmult(Mv, v);
    return 0.5 * (v * Mv);
  };
  const Tensor<1, 3> v0({0.0, 1500.0, -300.0}), omega({0.0, 0.0, 40.0});
  test::check_close("translation: kinetic energy vs m |v|^2 / 2",
                    kinetic(v0, Tensor<1, 3>()),
                    0.5 * m * v0.norm_square(),
                    1e-12);
  test::check_close(
      "spin about the centre: kinetic energy vs I omega^2 / 2, I = m (L^2 + a^2) / 12",
      kinetic(Tensor<1, 3>(), omega),
      0.5 * m * (L * L + a * a) / 12.0 * omega.norm_square(),
      1e-12);

  // The condensed tangent solves the condensed residual (a Newton step of HHT at rest).
  const double              beta = 0.25 * 1.05 * 1.05, dt = 2.5e-4;
  const TangentCoefficients hht{1.0 / (beta * dt * dt), 0.0, 1.0};
  u = 0.0;
  model.evaluate(0.0, u, zero, forces, &hht);
  FieldVector x(zero);
  model.solve_tangent(x, condensed);
  FieldVector rigid_x(x);
  rigid.expand(rigid_x);
  rigid_x -= x;
  test::check_below("the solution moves P rigidly: |expand(x) - x| / |x|",
                    rigid_x.l2_norm() / x.l2_norm(),
                    1e-14);
  // Central differences: F(eps x) - F(-eps x) = 2 eps (T^T K T) x + O(eps^3).
  const double epsilon  = 1e-6 / x.linfty_norm();
  const auto   residual = [&](const double s) {
    FieldVector ux(x), Mx;
    ux *= s;
    model.initialize_vector(Mx);
    model.evaluate(0.0, ux, zero, forces, nullptr);
    model.mass_vmult(Mx, ux);
    FieldVector F(forces.internal);
    F.add(hht.mass, Mx);
    return F;
  };
  FieldVector F = residual(epsilon);
  F -= residual(-epsilon);
  F *= 0.5 / epsilon;
  F -= condensed;
  test::check_below(
      "|(F(eps x) - F(-eps x)) / (2 eps) - r| / |r|", F.l2_norm() / condensed.l2_norm(), 1e-7);
  return test::result();
}
