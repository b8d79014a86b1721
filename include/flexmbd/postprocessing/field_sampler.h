#pragma once

#include <deal.II/base/point.h>
#include <deal.II/base/tensor.h>
#include <deal.II/lac/vector.h>

#include <flexmbd/body/solid_model.h>

#include <string>
#include <vector>

namespace flexmbd
{
  /**
   * A material point X of the reference configuration at which the displacement field, the
   * velocity field and the displacement gradient are read. The cell and the shape functions
   * there are found once (the triangulation never moves), so a read is a short dot product.
   */
  class FieldSampler
  {
  public:
    /** Locate @p X in @p model's mesh; throws an InputError naming @p what if it is outside. */
    FieldSampler(const SolidModel &model, const dealii::Point<3> &X, const std::string &what);

    /** The field (u or v) at the point. */
    Tensor<1, 3>
    value(const dealii::Vector<double> &field) const;

    /** Its gradient with respect to X. */
    Tensor<2, 3>
    gradient(const dealii::Vector<double> &field) const;

    /** Cauchy stress at the point, by the model's kinematics and the cell's material. */
    SymmetricTensor<2, 3>
    cauchy_stress(const dealii::Vector<double> &u) const;

    const dealii::Point<3> &
    point() const
    {
      return X;
    }
    material_id
    body() const
    {
      return body_id;
    }

  private:
    const SolidModel         *model;
    dealii::Point<3>          X;
    material_id               body_id;
    std::vector<unsigned int> dofs;
    std::vector<unsigned int> components;
    std::vector<double>       values;
    std::vector<Tensor<1, 3>> gradients;
  };
} // namespace flexmbd
