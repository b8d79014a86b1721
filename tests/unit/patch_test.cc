// Patch test: on a randomly distorted mesh, a homogeneous finite deformation x = F X
// prescribed on the whole boundary must be reproduced exactly inside (every DoF) with the
// stress uniform, for TL and UL, Q1 and Q2, and both materials.

#include <deal.II/base/function.h>
#include <deal.II/base/mpi.h>
#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/grid_tools.h>
#include <deal.II/numerics/vector_tools.h>
#include <deal.II/physics/transformations.h>

#include <flexmbd/body/solid_model.h>
#include <flexmbd/materials/neo_hooke.h>
#include <flexmbd/materials/st_venant_kirchhoff.h>
#include <flexmbd/postprocessing/field_sampler.h>
#include <flexmbd/time_integration/implicit_integrator.h>

#include <sstream>

#include "check.h"

using namespace dealii;
using namespace flexmbd;

namespace
{
  // u(X) = (F - I) X, component by component.
  class HomogeneousDisplacement : public Function<3>
  {
  public:
    explicit HomogeneousDisplacement(const Tensor<2, 3> &H)
        : Function<3>(3)
        , H(H)
    {
    }
    double
    value(const Point<3> &X, const unsigned int c) const override
    {
      return (H * Tensor<1, 3>(X))[c];
    }

  private:
    Tensor<2, 3> H;
  };

  void
  run(const Formulation formulation, const unsigned int degree, const bool neo_hooke)
  {
    std::ostringstream label;
    label << to_string(formulation) << ", Q" << degree << ", "
          << (neo_hooke ? "neo-Hookean" : "St. Venant-Kirchhoff");
    std::cout << label.str() << '\n';

    Triangulation<3> tria;
    GridGenerator::subdivided_hyper_rectangle(
        tria, {3, 3, 3}, Point<3>(0, 0, 0), Point<3>(30, 20, 10));
    GridTools::distort_random(0.3, tria, /*keep_boundary*/ true, /*seed*/ 7);
    for (const auto &cell : tria.active_cell_iterators())
      {
        cell->set_material_id(1);
        for (const unsigned int f : cell->face_indices())
          if (cell->face(f)->at_boundary())
            cell->face(f)->set_boundary_id(1);
      }

    std::shared_ptr<const Material> material;
    if (neo_hooke)
      material = std::make_shared<NeoHooke>(70000, 0.29, 7.8e-9);
    else
      material = std::make_shared<StVenantKirchhoff>(70000, 0.29, 7.8e-9);
    SolidModel model(tria, {{"BLOCK", 1, material}}, degree, formulation, {}, {});

    // A large homogeneous deformation: stretch and shear, then a 40 degree rotation.
    Tensor<2, 3> U = unit_symmetric_tensor<3>();
    U[0][0]        = 1.06;
    U[1][1]        = 0.97;
    U[0][1] = U[1][0] = 0.03;
    U[1][2] = U[2][1]    = 0.02;
    const Tensor<2, 3> F = Physics::Transformations::Rotations::rotation_matrix_3d(
                               Tensor<1, 3>({0.0, 0.6, 0.8}), 40.0 * M_PI / 180.0) *
                           U;
    const Tensor<2, 3> H    = F - Tensor<2, 3>(unit_symmetric_tensor<3>());
    auto               ramp = std::make_shared<TableAmplitude>(
        std::vector<std::pair<double, double>>{{0.0, 0.0}, {1.0, 1.0}});
    model.add_prescribed_motion(
        1, {{true, true, true}}, std::make_shared<HomogeneousDisplacement>(H), ramp);
    model.setup();

    ImplicitIntegrator::Parameters p;
    p.scheme = ImplicitIntegrator::Scheme::static_loading;
    NewtonSolver::Parameters np;
    np.residual_tolerance   = 1e-12;
    np.correction_tolerance = 1e-12;
    np.max_iterations       = 25;
    ImplicitIntegrator        integrator(p, np, model, std::cout);
    ImplicitIntegrator::State state;
    state.u.reinit(model.n_dofs());
    state.v.reinit(model.n_dofs());
    integrator.initialize(state);
    for (unsigned int step = 0; step < 4; ++step)
      {
        const auto r = integrator.step(state, 0.25, 1e300);
        if (!r.converged)
          {
            std::cout << "  FAIL  Newton did not converge in load step " << step << '\n';
            ++test::failures;
            return;
          }
      }

    // Every DoF (interior ones are free) equals (F - I) X at its support point.
    const HomogeneousDisplacement exact(H);
    unsigned int                  free_dofs = 0;
    for (unsigned int i = 0; i < model.n_dofs(); ++i)
      if (!model.is_prescribed(i))
        ++free_dofs;
    FieldVector u_exact(model.n_dofs());
    VectorTools::interpolate(model.reference_mapping(), model.dof_handler(), exact, u_exact);
    FieldVector diff(state.u);
    diff -= u_exact;
    const double error = diff.linfty_norm() / u_exact.linfty_norm();
    std::cout << "  " << free_dofs << " free DoFs of " << model.n_dofs() << '\n';
    test::check_below("max |u - (F - I) X| / max |u|", error, 1e-10);

    // Uniform stress equal to the material's sigma(F) at an interior point of a distorted cell.
    SymmetricTensor<2, 3> S;
    material->evaluate(H, S, nullptr, nullptr);
    const SymmetricTensor<2, 3> sigma_exact =
        symmetrize(F * Tensor<2, 3>(S) * transpose(F)) / determinant(F);
    double stress_error = 0;
    for (const Point<3> p : {Point<3>(13.1, 9.7, 4.3), Point<3>(2.2, 17.5, 8.1)})
      {
        const FieldSampler sampler(model, p, "patch point");
        stress_error =
            std::max(stress_error,
                     (sampler.cauchy_stress(state.u) - sigma_exact).norm() / sigma_exact.norm());
      }
    test::check_below("|sigma - sigma(F)| / |sigma(F)| at interior points", stress_error, 1e-9);
  }
} // namespace

int
main(int argc, char **argv)
{
  // The Trilinos-backed solvers need MPI, even serially.
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  for (const auto f : {Formulation::total_lagrangian, Formulation::updated_lagrangian})
    for (const unsigned int k : {1u, 2u})
      run(f, k, false);
  run(Formulation::total_lagrangian, 2, true);
  run(Formulation::updated_lagrangian, 2, true);
  return test::result();
}
