#pragma once

// The free 10 x 10 x 400 mm bar (16 Q2, 1 x 1, SVK aluminium-like) with its end faces A (x = 0)
// and B (x = L) as attachments, and its stiffness at the reference state: what the
// Craig–Bampton and the floating-frame unit tests reduce.

#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/tria.h>

#include <flexmbd/body/solid_model.h>
#include <flexmbd/materials/st_venant_kirchhoff.h>

#include <memory>

namespace test
{
  struct FreeBar
  {
    static constexpr double E = 70000, nu = 0.29, rho = 7.8e-9, a = 10, L = 400;

    dealii::Triangulation<3>                    tria;
    std::shared_ptr<flexmbd::StVenantKirchhoff> material;
    std::unique_ptr<flexmbd::SolidModel>        model;
    std::shared_ptr<flexmbd::Attachment>        face_A, face_B;
    std::unique_ptr<flexmbd::SerialMatrix>      stiffness; ///< K at u = 0, serial
    const dealii::SparseMatrix<double>         *K = nullptr;

    FreeBar()
    {
      using dealii::Point;
      dealii::GridGenerator::subdivided_hyper_rectangle(
          tria, {16, 1, 1}, Point<3>(0, -a / 2, -a / 2), Point<3>(L, a / 2, a / 2), true);
      for (const auto &cell : tria.active_cell_iterators())
        cell->set_material_id(1);
      material = std::make_shared<flexmbd::StVenantKirchhoff>(E, nu, rho);
      model    = std::make_unique<flexmbd::SolidModel>(
          tria,
          std::vector<flexmbd::SolidModel::Body>{{"BAR", 1, material}},
          2,
          flexmbd::Formulation::total_lagrangian,
          flexmbd::SolidModel::Damping{},
          flexmbd::LinearSolver::Parameters{});
      model->setup();
      const dealii::Tensor<1, 3> z({0, 0, 1});
      face_A                         = model->make_attachment("A", 0, z);
      face_B                         = model->make_attachment("B", 1, z);
      const unsigned int           n = model->n_dofs();
      flexmbd::FieldVector         u(n), v(n);
      flexmbd::SystemForces        forces;
      flexmbd::TangentCoefficients stiffness_only{0.0, 0.0, 1.0};
      model->evaluate(0.0, u, v, forces, &stiffness_only);
      stiffness = std::make_unique<flexmbd::SerialMatrix>(model->last_tangent());
      K         = &stiffness->matrix();
    }
  };
} // namespace test
