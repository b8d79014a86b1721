// The consistent mass of each bar of the three-bar mesh equals rho a^2 L, with L the
// joint-to-joint distance of the benchmark's points, to 1e-12; also for Q1 and a refined section.

#include <deal.II/base/mpi.h>
#include <deal.II/grid/grid_in.h>

#include <flexmbd/body/solid_model.h>
#include <flexmbd/materials/st_venant_kirchhoff.h>
#include <flexmbd/mesh/gmsh_mesher.h>
#include <flexmbd/mesh/physical_names.h>

#include <fstream>

#include "check.h"
#include "three_bar_mesh.h"

using namespace dealii;
using namespace flexmbd;

int
main(int argc, char **argv)
{
  // The Trilinos-backed solvers need MPI, even serially.
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  using test::A, test::B, test::C, test::D;
  const std::map<std::string, double> length = {
      {"P", A.distance(B)}, {"Q", B.distance(C)}, {"L", D.distance(C)}};
  const double rho = 7.8e-9, a = 10.0;
  for (const auto &[n_across, degree] : std::vector<std::pair<int, unsigned int>>{{1, 2}, {2, 1}})
    {
      Triangulation<3>    tria;
      const std::string   msh = test::read_three_bar_mesh(tria, 8, n_across);
      const PhysicalNames names(msh);
      auto                material = std::make_shared<StVenantKirchhoff>(70000, 0.29, rho);
      std::vector<SolidModel::Body> bodies;
      for (const auto &[name, L] : length)
        bodies.push_back({name, static_cast<material_id>(names.tag(name, 3, "test")), material});
      SolidModel model(tria, bodies, degree, Formulation::total_lagrangian, {}, {});
      model.setup();
      std::cout << "n_across = " << n_across << ", Q" << degree << ", " << model.n_dofs()
                << " DoFs\n";
      for (const auto &b : bodies)
        test::check_close(
            "mass of " + b.name, model.mass_of(b.id), rho * a * a * length.at(b.name), 1e-12);
    }
  return test::result();
}
