// The tangent turned with the bodies (CorotatedTangent, doc/theory.md Sec. 4.4) on the
// three-bar (8 Q2 per bar, 1377 DoFs, St. Venant–Kirchhoff, TL, the four penalty hinges of
// prm/three_bar.prm with factor 100, the HHT tangent c_M M + K of dt = 2.5e-4 s):
// each bar is turned rigidly by its own large rotation (50 deg about z; -30 deg about z then
// 10 deg about x; 80 deg about a skew axis), so the hinges B and C are pulled open. There the
// tangent is exactly Q K_0 Q^T + (the joints' constant penalty tangent), K_0 the tangent at
// the reference configuration: rigid motion leaves the strain zero, the material stiffness is
// objective, the consistent mass the same for every component. So K_0 turned, with the
// Woodbury correction of the two hinges between bodies, must solve with the tangent formed at
// the turned configuration, K_1, to the round-off of the solves: the test checks
// |z - K_1^-1 r| <= 1e-7 |K_1^-1 r| for a right-hand side r with every DoF loaded, and that
// K_0^-1 r alone is far from it (more than 10 %: the test can tell). The same with the crank P
// rigid (Body P/Model = Rigid, doc/theory.md Sec. 3.1): its masters turn with it, and the
// Woodbury columns of hinge B are its face weights condensed on them.

#include <deal.II/base/mpi.h>

#include <cmath>
#include <map>

#include "check.h"
#include "rotation_about.h"
#include "three_bar_model.h"

using namespace dealii;
using namespace flexmbd;

namespace
{
  /** The check on the three-bar, its crank P rigid (Model = Rigid) or not. */
  void
  check_turned_tangent(const bool rigid_P)
  {
    const std::string   label = rigid_P ? "P rigid: " : "";
    test::ThreeBarModel three_bar(rigid_P);
    SolidModel         &model  = *three_bar.model;
    const auto         &bodies = three_bar.bodies;
    const Tensor<1, 3>  z({0.0, 0.0, 1.0});
    std::cout << model.n_dofs() << " DoFs\n";

    // Each bar turned rigidly about its first joint.
    std::map<material_id, std::pair<Tensor<2, 3>, Point<3>>> turn = {
        {bodies[0].id, {test::rotation(50.0, z), test::A}},
        {bodies[1].id,
         {test::rotation(10.0, Tensor<1, 3>({1.0, 0.0, 0.0})) * test::rotation(-30.0, z), test::B}},
        {bodies[2].id, {test::rotation(80.0, Tensor<1, 3>({0.2, 0.3, 1.0})), test::D}}};
    const SolidModel::NodalLayout        nodes = model.nodal_layout();
    std::vector<material_id>             body_of(model.n_dofs());
    std::vector<types::global_dof_index> indices(model.dof_handler().get_fe().n_dofs_per_cell());
    for (const auto &cell : model.dof_handler().active_cell_iterators())
      {
        cell->get_dof_indices(indices);
        for (const auto i : indices)
          body_of[i] = cell->material_id();
      }
    FieldVector u0, u1, v, r;
    for (FieldVector *w : {&u0, &u1, &v, &r})
      model.initialize_vector(*w);
    for (unsigned int i = 0; i < model.n_dofs(); ++i)
      {
        const auto &[R, centre] = turn.at(body_of[i]);
        const Tensor<1, 3> arm  = nodes.position[i] - centre;
        u1(i)                   = (R * arm - arm)[nodes.component[i]];
        r(i)                    = std::sin(0.37 * i) + 0.5 * std::cos(1.3 * i);
      }

    const double              beta = 0.25 * 1.05 * 1.05, dt = 2.5e-4;
    const TangentCoefficients hht{1.0 / (beta * dt * dt), 0.0, 1.0};
    SystemForces              forces;
    forces.reinit(u0);

    // K_1^-1 r, the tangent formed at the turned bars.
    model.evaluate(0.0, u1, v, forces, &hht);
    FieldVector exact(u0);
    model.solve_tangent(exact, r);

    // K_0 at the reference configuration, turned.
    model.evaluate(0.0, u0, v, forces, &hht);
    FieldVector kept(u0), turned(u0);
    model.solve_tangent(kept, r);
    test::check_close(
        label + "the system turns its tangent", model.turn_tangent(u0, u1) ? 1 : 0, 1, 0.0);
    model.solve_turned_tangent(turned, r);

    FieldVector difference(turned);
    difference -= exact;
    test::check_below(
        label + "|z - K_1^-1 r| / |K_1^-1 r|", difference.l2_norm() / exact.l2_norm(), 1e-7);
    difference = kept;
    difference -= exact;
    const double kept_error = difference.l2_norm() / exact.l2_norm();
    std::cout << "  K_0^-1 r alone: " << kept_error << " of |K_1^-1 r|\n";
    test::check_close(
        label + "K_0^-1 r alone is off by more than 10 %", kept_error > 0.1 ? 1 : 0, 1, 0.0);
  }
} // namespace

int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  check_turned_tangent(false);
  check_turned_tangent(true);
  return test::result();
}
