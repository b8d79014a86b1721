// The best-fit rotation of each body (BodyRotations, doc/theory.md Sec. 4.4) on the three-bar
// mesh (Q2, 8 along):
//  - orthogonal_factor(R S) = R for a rotation R and a symmetric positive definite S;
//  - each bar turned rigidly by its own large rotation (120, -75 and 200 degrees about
//    skew axes) and moved: rotations(u) returns each bar's rotation to round-off, also with a
//    small elastic field on top (the fit is then near, not equal, and stays a rotation);
//  - turn(Q) turns every node's vector of a bar by that bar's Q, and turn(Q^T) undoes it.

#include <deal.II/base/mpi.h>
#include <deal.II/base/tensor.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_system.h>
#include <deal.II/fe/mapping_q.h>

#include <flexmbd/body/body_rotations.h>

#include <cmath>
#include <map>

#include "check.h"
#include "rotation_about.h"
#include "three_bar_mesh.h"

using namespace dealii;
using namespace flexmbd;

namespace
{
  double
  difference(const Tensor<2, 3> &a, const Tensor<2, 3> &b)
  {
    return (a - b).norm();
  }
} // namespace

int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);

  // The polar factor alone.
  const Tensor<2, 3> R0 = test::rotation(140.0, Tensor<1, 3>({0.3, -1.0, 0.6}));
  Tensor<2, 3>       S;
  S[0][0] = 3.0, S[1][1] = 0.02, S[2][2] = 1.0, S[0][1] = S[1][0] = 0.01, S[0][2] = S[2][0] = -0.4;
  test::check_below("|polar(R S) - R|", difference(orthogonal_factor(R0 * S), R0), 1e-13);

  Triangulation<3> tria;
  test::read_three_bar_mesh(tria, 8, 1);
  const FESystem<3> fe(FE_Q<3>(2), 3);
  const MappingQ<3> mapping(1);
  DoFHandler<3>     dofs(tria);
  dofs.distribute_dofs(fe);
  const BodyRotations body_rotations(dofs, mapping);
  test::check_close("bodies", body_rotations.n_bodies(), 3, 0.0);

  // Each bar's rigid motion about its own centroid, in the order of the material ids.
  std::map<types::material_id, unsigned int> body;
  for (const auto &cell : dofs.active_cell_iterators())
    body.emplace(cell->material_id(), 0);
  unsigned int n = 0;
  for (auto &[id, index] : body)
    index = n++;
  const std::vector<Tensor<2, 3>> R = {test::rotation(120.0, Tensor<1, 3>({0.0, 0.0, 1.0})),
                                       test::rotation(-75.0, Tensor<1, 3>({1.0, 2.0, 3.0})),
                                       test::rotation(200.0, Tensor<1, 3>({-0.5, 0.1, 1.0}))};
  const std::vector<Tensor<1, 3>> t = {Tensor<1, 3>({10.0, -20.0, 3.0}),
                                       Tensor<1, 3>({-400.0, 5.0, 0.0}),
                                       Tensor<1, 3>({0.0, 0.0, 50.0})};

  std::vector<Point<3>> X(dofs.n_dofs());
  DoFTools::map_dofs_to_support_points(mapping, dofs, X);
  std::vector<unsigned int>            component(dofs.n_dofs()), owner(dofs.n_dofs());
  std::vector<types::global_dof_index> indices(fe.n_dofs_per_cell());
  for (const auto &cell : dofs.active_cell_iterators())
    {
      cell->get_dof_indices(indices);
      for (unsigned int i = 0; i < indices.size(); ++i)
        {
          component[indices[i]] = fe.system_to_component_index(i).first;
          owner[indices[i]]     = body.at(cell->material_id());
        }
    }
  // The bodies' node centroids (every DoF of a node has the same support point).
  std::vector<Tensor<1, 3>> centroid(3);
  std::vector<double>       count(3, 0.0);
  for (unsigned int i = 0; i < dofs.n_dofs(); ++i)
    if (component[i] == 0)
      {
        centroid[owner[i]] += X[i];
        count[owner[i]] += 1.0;
      }
  for (unsigned int b = 0; b < 3; ++b)
    centroid[b] /= count[b];

  FieldVector u(dofs.n_dofs()), bent(dofs.n_dofs());
  for (unsigned int i = 0; i < dofs.n_dofs(); ++i)
    {
      const unsigned int b   = owner[i];
      const Tensor<1, 3> arm = X[i] - centroid[b];
      u(i)                   = (R[b] * arm + t[b] - arm)[component[i]];
      // An elastic field of the bar before it turns, w_y = 1e-5 arm_x |arm_x| (at most 0.6 mm
      // on bars of 400-480 mm): odd in arm_x, it turns the fit by a few 1e-3 rad.
      Tensor<1, 3> w;
      w[1]    = 1e-5 * arm[0] * std::abs(arm[0]);
      bent(i) = (R[b] * (arm + w) + t[b] - arm)[component[i]];
    }
  const std::vector<Tensor<2, 3>> fitted = body_rotations.rotations(u);
  for (unsigned int b = 0; b < 3; ++b)
    test::check_below(
        "rigid bar " + std::to_string(b) + ": |R_fit - R|", difference(fitted[b], R[b]), 1e-11);
  const std::vector<Tensor<2, 3>> fitted_bent = body_rotations.rotations(bent);
  for (unsigned int b = 0; b < 3; ++b)
    {
      test::check_below("bent bar " + std::to_string(b) + ": |R_fit - R|",
                        difference(fitted_bent[b], R[b]),
                        2e-2);
      test::check_below(
          "bent bar " + std::to_string(b) + ": |R_fit^T R_fit - I|",
          difference(transpose(fitted_bent[b]) * fitted_bent[b], unit_symmetric_tensor<3>()),
          1e-14);
    }

  // Turning nodal vectors: u itself is a field of nodal vectors; every node's (x, y, z)
  // triple, gathered here from the cells, must become Q_b times it.
  FieldVector turned(u);
  body_rotations.turn(R, turned, false);
  double worst = 0.0;
  for (const auto &cell : dofs.active_cell_iterators())
    {
      cell->get_dof_indices(indices);
      const unsigned int b = body.at(cell->material_id());
      for (unsigned int base = 0; base < fe.base_element(0).n_dofs_per_cell(); ++base)
        {
          Tensor<1, 3> w, Qw;
          for (unsigned int c = 0; c < 3; ++c)
            {
              w[c]  = u(indices[fe.component_to_system_index(c, base)]);
              Qw[c] = turned(indices[fe.component_to_system_index(c, base)]);
            }
          worst = std::max(worst, (Qw - R[b] * w).norm());
        }
    }
  test::check_below("turn(Q) w - Q w at every node", worst / u.linfty_norm(), 1e-15);
  FieldVector back(turned);
  body_rotations.turn(R, back, true);
  back -= u;
  test::check_below("turn(Q^T) turn(Q) w - w", back.linfty_norm() / u.linfty_norm(), 1e-15);
  return test::result();
}
