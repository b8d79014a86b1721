// The vectorized explicit force kernels (AVX-512, AVX2, SSE2, and the 8-lane kernel built for
// AVX2) against the scalar one (deal.II's MatrixFree), one sweep at a large rotation plus
// strain with a velocity field: the elastic, Rayleigh-damping and bulk-viscosity forces and
// the strain energy agree to 1e-13 relative, for TL and UL, Q1 and Q2, on a distorted block
// that mixes St. Venant-Kirchhoff and neo-Hookean cells (batches of each model, the last ones
// partly filled). Every path this processor runs is checked; the others are named as skipped.
// An inverted element stops every path with a SolverError.

#include <deal.II/base/mpi.h>
#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/grid_tools.h>
#include <deal.II/numerics/vector_tools.h>

#include <flexmbd/base/input_error.h>
#include <flexmbd/body/solid_model.h>
#include <flexmbd/materials/neo_hooke.h>
#include <flexmbd/materials/st_venant_kirchhoff.h>

#include "check.h"
#include "field_difference.h"
#include "large_motion.h"

using namespace dealii;
using namespace flexmbd;

namespace
{
  const double                               E = 70000, nu = 0.29, rho = 7.8e-9;
  const InternalForceOperator::BulkViscosity bulk{0.06, 1.2};

  /** 5 x 2 x 2 cells (50 x 10 x 10 mm), distorted; St. Venant-Kirchhoff (id 1) for x < 20,
   *  neo-Hooke (id 2) beyond: 8 and 12 cells. */
  void
  make_block(Triangulation<3> &tria)
  {
    GridGenerator::subdivided_hyper_rectangle(
        tria, {5, 2, 2}, Point<3>(0, 0, 0), Point<3>(50, 10, 10));
    GridTools::distort_random(0.25, tria, false, 3);
    for (const auto &cell : tria.active_cell_iterators())
      cell->set_material_id(cell->center()[0] < 20.0 ? 1 : 2);
  }

  /** u = -2 X: det F = -1 in every element. */
  class InsideOut : public Function<3>
  {
  public:
    InsideOut()
        : Function<3>(3)
    {
    }
    double
    value(const Point<3> &X, const unsigned int c) const override
    {
      return -2.0 * X[c];
    }
  };

} // namespace

int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize    mpi(argc, argv, 1);
  const std::vector<SolidModel::Body> bodies = {
      {"SVK", 1, std::make_shared<StVenantKirchhoff>(E, nu, rho)},
      {"NEO", 2, std::make_shared<NeoHooke>(E, nu, rho)}};
  const std::vector<ForceKernelPath> paths   = {ForceKernelPath::sse2,
                                                ForceKernelPath::avx2,
                                                ForceKernelPath::avx2_8_lanes,
                                                ForceKernelPath::avx512};
  unsigned int                       checked = 0;
  for (const ForceKernelPath path : paths)
    if (!force_kernel_available(path))
      std::cout << "skipped: " << force_kernel_description(path)
                << " (this processor does not run it)\n";

  for (const Formulation formulation :
       {Formulation::total_lagrangian, Formulation::updated_lagrangian})
    for (const unsigned int degree : {1u, 2u})
      {
        Triangulation<3> tria;
        make_block(tria);
        SolidModel::Damping damping;
        damping.stiffness_coefficient = 2e-5;
        SolidModel model(tria, bodies, degree, formulation, damping, {});
        model.setup();
        FieldVector u(model.n_dofs()), v(model.n_dofs());
        VectorTools::interpolate(model.dof_handler(), test::LargeMotion(), u);
        VectorTools::interpolate(model.dof_handler(), test::SomeVelocity(), v);
        model.setup_explicit(bulk, ForceKernelPath::scalar);
        SystemForces reference, assembled;
        model.evaluate_explicit(0.0, u, v, reference);
        model.evaluate(0.0, u, v, assembled, nullptr);
        // The round-off of f_int itself: the assembled path (FEValues, another order of every
        // sum) against the scalar sweep.
        const double noise = test::relative_difference(reference.internal, assembled.internal);
        std::cout << to_string(formulation) << ", Q" << degree
                  << ": |f_int scalar - assembled| / |f_int| = " << noise << '\n';
        for (const ForceKernelPath path : paths)
          {
            if (!force_kernel_available(path))
              continue;
            std::cout << to_string(formulation) << ", Q" << degree << ", "
                      << force_kernel_description(path) << " against Scalar\n";
            model.setup_explicit(bulk, path);
            test::check_close("kernel that runs (lanes)",
                              force_kernel_lanes(model.explicit_force_kernel()),
                              force_kernel_lanes(path),
                              0.0);
            SystemForces f;
            model.evaluate_explicit(0.0, u, v, f);
            test::check_below("|f_int - scalar| / |f_int| (within 2x the assembled one's)",
                              test::relative_difference(f.internal, reference.internal),
                              std::max(2.0 * noise, 1e-13));
            test::check_below("|f_int - assembled| / |f_int|",
                              test::relative_difference(f.internal, assembled.internal),
                              std::max(2.0 * noise, 1e-13));
            test::check_below("|f_damp - scalar| / |f_damp|",
                              test::relative_difference(f.damping, reference.damping),
                              1e-13);
            test::check_below("|f_bulk - scalar| / |f_bulk|",
                              test::relative_difference(f.bulk_viscosity, reference.bulk_viscosity),
                              1e-13);
            test::check_close("strain energy", f.strain_energy, reference.strain_energy, 1e-13);
            ++checked;

            FieldVector inverted(model.n_dofs());
            VectorTools::interpolate(model.dof_handler(), InsideOut(), inverted);
            bool stopped = false;
            try
              {
                model.evaluate_explicit(0.0, inverted, v, f);
              }
            catch (const SolverError &)
              {
                stopped = true;
              }
            test::check_close("inverted elements stop the sweep", stopped ? 1.0 : 0.0, 1.0, 0.0);
          }
      }
  test::check_below("-(paths checked)", -double(checked), -4.0);
  return test::result();
}
