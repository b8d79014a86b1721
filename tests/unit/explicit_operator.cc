// The pieces of the explicit solver against independent values:
//  - HRZ lumped mass: total = rho V to 1e-12 and every entry > 0, Q1 and Q2, distorted mesh;
//  - the matrix-free sweep against the assembled path (SolidModel::evaluate): elastic and
//    Rayleigh forces and the strain energy at a large rotation plus strain, TL and UL, to 1e-12;
//  - bulk viscosity: a uniform volumetric strain rate gives the closed-form pressure power;
//  - stable increment: the Lanczos bound and the element bound against the dense eigenvalues
//    of M_L^-1 K.

#include <deal.II/base/mpi.h>
#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/grid_tools.h>
#include <deal.II/lac/lapack_full_matrix.h>
#include <deal.II/numerics/vector_tools.h>
#include <deal.II/physics/transformations.h>

#include <flexmbd/body/solid_model.h>
#include <flexmbd/materials/st_venant_kirchhoff.h>

#include "check.h"
#include "large_motion.h"

using namespace dealii;
using namespace flexmbd;

namespace
{
  const double E = 70000, nu = 0.29, rho = 7.8e-9;

  void
  make_block(Triangulation<3> &tria, const bool distort)
  {
    GridGenerator::subdivided_hyper_rectangle(
        tria, {4, 2, 2}, Point<3>(0, 0, 0), Point<3>(40, 10, 10));
    if (distort)
      GridTools::distort_random(0.25, tria, false, 3);
    for (const auto &cell : tria.active_cell_iterators())
      cell->set_material_id(1);
  }

  double
  max_difference(const FieldVector &a, const FieldVector &b)
  {
    FieldVector d(a);
    d -= b;
    return d.linfty_norm();
  }
} // namespace

int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, numbers::invalid_unsigned_int);
  auto                             material = std::make_shared<StVenantKirchhoff>(E, nu, rho);

  for (const unsigned int degree : {1u, 2u})
    {
      std::cout << "Q" << degree << ", distorted block\n";
      Triangulation<3> tria;
      make_block(tria, true);
      SolidModel model(
          tria, {{"BLOCK", 1, material}}, degree, Formulation::total_lagrangian, {}, {});
      model.setup();
      const FieldVector &m      = model.lumped_mass();
      double             x_mass = 0.0;
      for (unsigned int i = 0; i < m.size(); ++i)
        x_mass += m[i];
      test::check_close(
          "lumped mass total / 3 = rho V", x_mass / 3.0, rho * GridTools::volume(tria), 1e-12);
      test::check_below("-(smallest lumped entry) / largest",
                        -*std::min_element(m.begin(), m.end()) / m.linfty_norm(),
                        -1e-6);
    }

  for (const Formulation formulation :
       {Formulation::total_lagrangian, Formulation::updated_lagrangian})
    for (const unsigned int degree : {1u, 2u})
      {
        std::cout << to_string(formulation) << ", Q" << degree
                  << ": matrix-free sweep against the assembled forces\n";
        Triangulation<3> tria;
        make_block(tria, true);
        SolidModel::Damping damping;
        damping.stiffness_coefficient = 2e-5;
        SolidModel model(tria, {{"BLOCK", 1, material}}, degree, formulation, damping, {});
        model.setup();
        model.setup_explicit({0.0, 0.0});
        FieldVector u(model.n_dofs()), v(model.n_dofs());
        VectorTools::interpolate(model.dof_handler(), test::LargeMotion(), u);
        VectorTools::interpolate(model.dof_handler(), test::SomeVelocity(), v);
        SystemForces assembled, swept;
        model.evaluate(0.0, u, v, assembled, nullptr);
        model.evaluate_explicit(0.0, u, v, swept);
        test::check_below("|f_int sweep - assembled| / |f_int|",
                          max_difference(swept.internal, assembled.internal) /
                              assembled.internal.linfty_norm(),
                          1e-11);
        test::check_below("|f_damp sweep - assembled| / |f_damp|",
                          max_difference(swept.damping, assembled.damping) /
                              assembled.damping.linfty_norm(),
                          1e-11);
        test::check_close("strain energy", swept.strain_energy, assembled.strain_energy, 1e-11);
      }

  for (const double rate : {40.0, -40.0})
    {
      std::cout << "bulk viscosity, uniform volumetric strain rate " << rate << " 1/s\n";
      Triangulation<3> tria;
      make_block(tria, false);
      SolidModel model(tria, {{"BLOCK", 1, material}}, 2, Formulation::total_lagrangian, {}, {});
      model.setup();
      const double b1 = 0.06, b2 = 1.2;
      model.setup_explicit({b1, b2});
      FieldVector u(model.n_dofs()), v(model.n_dofs());
      // v = (rate / 3) X: tr(grad v) = rate everywhere.
      class Dilatation : public Function<3>
      {
      public:
        explicit Dilatation(double r)
            : Function<3>(3)
            , r(r)
        {
        }
        double
        value(const Point<3> &X, const unsigned int c) const override
        {
          return r / 3.0 * X[c];
        }
        double r;
      };
      VectorTools::interpolate(model.dof_handler(), Dilatation(rate), v);
      SystemForces f;
      model.evaluate_explicit(0.0, u, v, f);
      const double L_e = 2.5; // shortest edge 5 mm over the degree 2
      const double c_d = material->dilatational_wave_speed();
      const double q   = rho * L_e * rate * (b1 * c_d - b2 * b2 * L_e * std::min(0.0, rate));
      test::check_close("bulk-viscous power f_bv . v = q rate V",
                        f.bulk_viscosity * v,
                        q * rate * 40.0 * 10.0 * 10.0,
                        1e-12);
    }

  {
    std::cout << "stable increment: Q2 bar 4 x 1 x 1 against dense eigenvalues\n";
    Triangulation<3> tria;
    GridGenerator::subdivided_hyper_rectangle(
        tria, {4, 1, 1}, Point<3>(0, 0, 0), Point<3>(50, 10, 10));
    for (const auto &cell : tria.active_cell_iterators())
      cell->set_material_id(1);
    SolidModel model(tria, {{"BAR", 1, material}}, 2, Formulation::total_lagrangian, {}, {});
    model.setup();
    model.setup_explicit({0.0, 0.0});
    const FieldVector        u(model.n_dofs());
    const FrequencyEstimate  estimate = model.estimate_frequencies(0.0, u, true);
    const auto              &K        = model.last_tangent();
    const FieldVector       &m        = model.lumped_mass();
    const unsigned int       n        = model.n_dofs();
    LAPACKFullMatrix<double> A(n, n);
    for (unsigned int i = 0; i < n; ++i)
      for (auto entry = K.begin(i); entry != K.end(i); ++entry)
        A(i, entry->column()) = entry->value() / std::sqrt(m[i] * m[entry->column()]);
    A.compute_eigenvalues();
    double largest = 0.0;
    for (unsigned int i = 0; i < n; ++i)
      largest = std::max(largest, A.eigenvalue(i).real());
    std::cout << "  omega_max^2: dense " << largest << ", Lanczos " << estimate.global
              << ", element " << estimate.element << '\n';
    test::check_close("Lanczos' largest Ritz value", estimate.global, largest, 1e-6);
    test::check_below("dense / element (Irons' bound)", largest / estimate.element, 1.0 + 1e-10);
  }
  return test::result();
}
