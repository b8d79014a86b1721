// The assembled tangent against central finite differences of the assembled internal forces,
// K w = (f(u + h w) - f(u - h w)) / 2h, at a large rotation plus strain: total and updated
// Lagrangian, Q1 and Q2, St. Venant-Kirchhoff and neo-Hookean, on a distorted block. And the
// implicit schemes' residual-only evaluation (the matrix-free sweep) against the assembled
// forces, with Rayleigh stiffness damping, to round-off.

#include <deal.II/base/mpi.h>
#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/grid_tools.h>
#include <deal.II/numerics/vector_tools.h>
#include <deal.II/physics/transformations.h>

#include <flexmbd/body/solid_model.h>
#include <flexmbd/materials/neo_hooke.h>
#include <flexmbd/materials/st_venant_kirchhoff.h>

#include <random>

#include "check.h"
#include "field_difference.h"
#include "large_motion.h"

using namespace dealii;
using namespace flexmbd;

namespace
{
  const double E = 70000, nu = 0.29, rho = 7.8e-9;

  void
  make_block(Triangulation<3> &tria)
  {
    GridGenerator::subdivided_hyper_rectangle(
        tria, {2, 1, 1}, Point<3>(0, 0, 0), Point<3>(30, 10, 10));
    GridTools::distort_random(0.2, tria, false, 5);
    for (const auto &cell : tria.active_cell_iterators())
      cell->set_material_id(1);
  }

} // namespace

int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, numbers::invalid_unsigned_int);
  const std::vector<std::pair<std::string, std::shared_ptr<Material>>> materials = {
      {"St. Venant-Kirchhoff", std::make_shared<StVenantKirchhoff>(E, nu, rho)},
      {"neo-Hooke", std::make_shared<NeoHooke>(E, nu, rho)}};

  for (const Formulation formulation :
       {Formulation::total_lagrangian, Formulation::updated_lagrangian})
    for (const unsigned int degree : {1u, 2u})
      for (const auto &[material_name, material] : materials)
        {
          std::cout << to_string(formulation) << ", Q" << degree << ", " << material_name << '\n';
          Triangulation<3> tria;
          make_block(tria);
          SolidModel model(tria, {{"BLOCK", 1, material}}, degree, formulation, {}, {});
          model.setup();
          const unsigned int n = model.n_dofs();
          FieldVector        u(n), v(n), w(n);
          VectorTools::interpolate(model.dof_handler(), test::LargeMotion(), u);
          std::mt19937                           random(7);
          std::uniform_real_distribution<double> unit(-1.0, 1.0);
          for (auto &x : w)
            x = unit(random);

          SystemForces              f, f_plus, f_minus;
          const TangentCoefficients stiffness{0.0, 0.0, 1.0};
          model.evaluate(0.0, u, v, f, &stiffness);
          FieldVector Kw(n);
          model.last_tangent().vmult(Kw, w);

          const double h = 1e-5 * u.linfty_norm();
          FieldVector  u_plus(u), u_minus(u);
          u_plus.add(h, w);
          u_minus.add(-h, w);
          model.evaluate(0.0, u_plus, v, f_plus, nullptr);
          model.evaluate(0.0, u_minus, v, f_minus, nullptr);
          FieldVector difference(f_plus.internal);
          difference -= f_minus.internal;
          difference /= 2.0 * h;
          test::check_below("|K w - central difference| / |K w|",
                            test::relative_difference(Kw, difference),
                            1e-6);
          test::check_below(
              "asymmetry of K (relative)",
              [&]() {
                const auto &K    = model.last_tangent();
                double      asym = 0.0, largest = 0.0;
                for (unsigned int i = 0; i < n; ++i)
                  for (auto e = K.begin(i); e != K.end(i); ++e)
                    {
                      asym    = std::max(asym, std::abs(e->value() - K.el(e->column(), i)));
                      largest = std::max(largest, std::abs(e->value()));
                    }
                return asym / largest;
              }(),
              1e-12);
        }

  std::cout << "residual-only evaluation: matrix-free sweep against the assembled forces\n";
  for (const Formulation formulation :
       {Formulation::total_lagrangian, Formulation::updated_lagrangian})
    for (const unsigned int degree : {1u, 2u})
      {
        Triangulation<3> tria;
        make_block(tria);
        SolidModel::Damping damping;
        damping.stiffness_coefficient = 2e-5;
        damping.mass_coefficient      = 3.0;
        const auto material           = materials.front().second;
        SolidModel assembled_model(
            tria, {{"BLOCK", 1, material}}, degree, formulation, damping, {});
        SolidModel swept_model(tria, {{"BLOCK", 1, material}}, degree, formulation, damping, {});
        assembled_model.setup();
        swept_model.setup();
        swept_model.setup_residual_sweep();
        FieldVector u(assembled_model.n_dofs()), v(assembled_model.n_dofs());
        VectorTools::interpolate(assembled_model.dof_handler(), test::LargeMotion(), u);
        VectorTools::interpolate(assembled_model.dof_handler(), test::SomeVelocity(), v);
        SystemForces assembled, swept;
        assembled_model.evaluate(0.0, u, v, assembled, nullptr);
        swept_model.evaluate(0.0, u, v, swept, nullptr);
        std::cout << "  " << to_string(formulation) << ", Q" << degree << '\n';
        test::check_below("  |f_int sweep - assembled| / |f_int|",
                          test::relative_difference(swept.internal, assembled.internal),
                          1e-11);
        test::check_below("  |f_damp sweep - assembled| / |f_damp|",
                          test::relative_difference(swept.damping, assembled.damping),
                          1e-11);
        test::check_close("  strain energy", swept.strain_energy, assembled.strain_energy, 1e-11);
      }
  return test::result();
}
