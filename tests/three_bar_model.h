#pragma once

// The three-bar of prm/three_bar.prm as a SolidModel for unit tests: 8 Q2 per bar, 1 x 1
// across (1377 DoFs), St. Venant–Kirchhoff (E = 70000 MPa, nu = 0.29, rho = 7.8e-9), Total
// Lagrangian, the four revolute hinges A, B, C, D about z with penalty factor 100.

#include <flexmbd/body/solid_model.h>
#include <flexmbd/joints/revolute_joint.h>
#include <flexmbd/materials/st_venant_kirchhoff.h>
#include <flexmbd/mesh/physical_names.h>

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "three_bar_mesh.h"

namespace test
{
  struct ThreeBarModel
  {
    static constexpr double                 E = 70000.0, density = 7.8e-9;
    dealii::Triangulation<3>                tria;
    std::unique_ptr<flexmbd::PhysicalNames> names;
    std::vector<flexmbd::SolidModel::Body>  bodies; ///< P, Q, L
    std::unique_ptr<flexmbd::SolidModel>    model;

    /** The mesh and bodies; @p rigid_P: the crank P is Model = Rigid; @p substructures:
     *  called after setup, before the hinges (to make some bodies substructures, marked by
     *  @p substructure_Q). */
    explicit ThreeBarModel(const bool                                  rigid_P        = false,
                           const std::function<void(ThreeBarModel &)> &substructures  = {},
                           const bool                                  substructure_Q = false)
    {
      names    = std::make_unique<flexmbd::PhysicalNames>(read_three_bar_mesh(tria, 8, 1));
      auto law = std::make_shared<flexmbd::StVenantKirchhoff>(E, 0.29, density);
      for (const std::string name : {"P", "Q", "L"})
        bodies.push_back(
            {name, static_cast<flexmbd::material_id>(names->tag(name, 3, "test")), law});
      bodies[0].rigid        = rigid_P;
      bodies[1].substructure = substructure_Q;
      model                  = std::make_unique<flexmbd::SolidModel>(tria,
                                                    bodies,
                                                    2,
                                                    flexmbd::Formulation::total_lagrangian,
                                                    flexmbd::SolidModel::Damping(),
                                                    flexmbd::LinearSolver::Parameters());
      model->setup();
      if (substructures)
        substructures(*this);
      add_hinges();
    }

  private:
    void
    add_hinges()
    {
      using Joint = flexmbd::RevoluteJoint;
      const dealii::Tensor<1, 3> z({0.0, 0.0, 1.0});
      const auto                 face = [&](const std::string &name) {
        return model->make_attachment(name, names->tag(name, 2, "test"), z);
      };
      const auto kappa = [](const flexmbd::Attachment &a) {
        return 100.0 * E * a.area() / a.element_size();
      };
      const auto PA = face("P_A"), PB = face("P_B"), QB = face("Q_B"), QC = face("Q_C"),
                 LC = face("L_C"), LD = face("L_D");
      model->add_coupling(
          std::make_shared<Joint>("A", Joint::Type::revolute, PA, nullptr, kappa(*PA)));
      model->add_coupling(std::make_shared<Joint>("B", Joint::Type::revolute, PB, QB, kappa(*PB)));
      model->add_coupling(std::make_shared<Joint>("C", Joint::Type::revolute, QC, LC, kappa(*QC)));
      model->add_coupling(
          std::make_shared<Joint>("D", Joint::Type::revolute, LD, nullptr, kappa(*LD)));
    }
  };
} // namespace test
