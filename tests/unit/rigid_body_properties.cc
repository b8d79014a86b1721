// Rigid-body properties of the three-bar's bars from the mesh: mass rho a^2 L, centre of mass
// at the midpoint of the bar's joints, and the inertia tensor about it with the benchmark's
// in-plane value m (L^2 + a^2) / 12 about z, the same about the other transverse axis, and
// m a^2 / 6 about the bar's axis.

#include <deal.II/base/mpi.h>
#include <deal.II/grid/grid_in.h>

#include <flexmbd/materials/st_venant_kirchhoff.h>
#include <flexmbd/mesh/gmsh_mesher.h>
#include <flexmbd/mesh/physical_names.h>
#include <flexmbd/multibody/rigid_body_properties.h>

#include <fstream>

#include "check.h"
#include "three_bar_mesh.h"

using namespace dealii;
using namespace flexmbd;

int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  using test::A, test::B, test::C, test::D;
  const std::map<std::string, std::pair<Point<3>, Point<3>>> ends = {
      {"P", {A, B}}, {"Q", {B, C}}, {"L", {D, C}}};
  const double      rho = 7.8e-9, a = 10.0;
  const std::string msh = GmshMesher::mesh(
      FLEXMBD_SOURCE_DIR "/meshes/three_bar.geo", {{"n_along", 8}, {"n_across", 1}}, "meshes");
  Triangulation<3> tria;
  GridIn<3>        grid_in;
  grid_in.attach_triangulation(tria);
  std::ifstream in(msh);
  grid_in.read_msh(in);
  const PhysicalNames     names(msh);
  const StVenantKirchhoff material(70000, 0.29, rho);
  for (const auto &[name, points] : ends)
    {
      const auto [p0, p1]         = points;
      const double              L = p0.distance(p1);
      const RigidBodyProperties body(tria, names.tag(name, 3, "test"), material);
      const double              m = rho * a * a * L;
      std::cout << "bar " << name << " (L = " << L << ")\n";
      test::check_close("mass", body.mass(), m, 1e-12);
      test::check_below("|centre of mass - joint midpoint| / L",
                        body.center_of_mass().distance(Point<3>(0.5 * (p0 + p1))) / L,
                        1e-12);
      const Tensor<1, 3> axis  = (p1 - p0) / L, z({0, 0, 1});
      const Tensor<1, 3> other = cross_product_3d(z, axis);
      const auto        &J     = body.inertia();
      test::check_close(
          "J about z: m (L^2 + a^2) / 12", z * (J * z), m * (L * L + a * a) / 12, 1e-12);
      test::check_close("J about the other transverse axis",
                        other * (J * other),
                        m * (L * L + a * a) / 12,
                        1e-12);
      test::check_close("J about the bar axis: m a^2 / 6", axis * (J * axis), m * a * a / 6, 1e-10);
      test::check_below(
          "product of inertia (axis, z) / J_zz", std::abs(axis * (J * z)) / (z * (J * z)), 1e-12);
    }
  return test::result();
}
