#pragma once

#include <deal.II/base/point.h>

#include <flexmbd/multibody/multibody_state.h>
#include <flexmbd/multibody/multibody_system.h>

#include <array>
#include <vector>

namespace flexmbd
{
  /**
   * The FE displacement and velocity fields of a multibody state on the mesh the bodies came
   * from, for the VTU frames: at each node X of body b, u = R + A (X - X0 + Phi(X) eta) - X and
   * v = R' + A (omega x (X - X0 + Phi eta) + Phi eta'). Stresses in the frames then follow from
   * u by the FE kinematics (large rotation, small strain: the modal stress of the body).
   */
  class MultibodyFields
  {
  public:
    /** @p body_of_dof: the body index of each DoF; @p modes: per body, its flexible modes. */
    MultibodyFields(const MultibodySystem                          &system,
                    const std::vector<unsigned int>                &body_of_dof,
                    const std::vector<unsigned int>                &component,
                    const std::vector<unsigned int>                &x_dof,
                    const std::vector<dealii::Point<3>>            &support,
                    const std::vector<std::vector<Vector<double>>> &modes);

    void
    evaluate(const MultibodyState &state, Vector<double> &u, Vector<double> &v) const;

  private:
    struct Node
    {
      unsigned int                body;
      std::array<unsigned int, 3> dofs;
      Tensor<1, 3>                X;
    };
    const MultibodySystem                          &system;
    const std::vector<std::vector<Vector<double>>> &modes;
    std::vector<Node>                               nodes;
    unsigned int                                    n_dofs;
  };
} // namespace flexmbd
