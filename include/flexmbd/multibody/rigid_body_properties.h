#pragma once

#include <deal.II/base/point.h>
#include <deal.II/base/symmetric_tensor.h>
#include <deal.II/grid/tria.h>

#include <flexmbd/materials/material.h>

namespace flexmbd
{
  /**
   * The rigid-body properties of one body of the mesh, integrated over its cells with the
   * body's density (Gauss quadrature of degree 3, exact for the affine cells of the bars):
   * mass m = int rho dV, centre of mass c = int rho X dV / m and the inertia tensor about c,
   * J = int rho (|r|^2 I - r (x) r) dV with r = X - c. What a rigid body of the multibody model
   * takes from the same mesh the flexible bodies use (issue 5).
   */
  class RigidBodyProperties
  {
  public:
    RigidBodyProperties(const dealii::Triangulation<3> &triangulation,
                        dealii::types::material_id      body,
                        const Material                 &material);

    double
    mass() const
    {
      return m;
    }
    const dealii::Point<3> &
    center_of_mass() const
    {
      return c;
    }
    /** About the centre of mass, in the global axes. */
    const dealii::SymmetricTensor<2, 3> &
    inertia() const
    {
      return J;
    }

  private:
    double                        m = 0.0;
    dealii::Point<3>              c;
    dealii::SymmetricTensor<2, 3> J;
  };
} // namespace flexmbd
