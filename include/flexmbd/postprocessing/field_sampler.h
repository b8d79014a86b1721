#pragma once

#include <deal.II/base/point.h>
#include <deal.II/base/tensor.h>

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
    /** Locate @p X in @p model's mesh; throws an InputError naming @p what if it is outside.
     *  Collective: the point is found on exactly one rank (the lowest that owns a cell
     *  holding it), which evaluates it. */
    FieldSampler(const SolidModel &model, const dealii::Point<3> &X, const std::string &what);

    /** The field (u or v, ghosted) at the point, on every rank (collective). */
    Tensor<1, 3>
    value(const FieldVector &field) const;

    /** Its gradient with respect to X (collective). */
    Tensor<2, 3>
    gradient(const FieldVector &field) const;

    /** Cauchy stress at the point, by the model's kinematics and the cell's material
     *  (collective). */
    SymmetricTensor<2, 3>
    cauchy_stress(const FieldVector &u) const;

    /** The same on the evaluating rank only (zero elsewhere): no communication, for callers
     *  that combine many points in one reduction. */
    Tensor<1, 3>
    local_value(const FieldVector &field) const;
    Tensor<2, 3>
    local_gradient(const FieldVector &field) const;
    SymmetricTensor<2, 3>
    local_cauchy_stress(const FieldVector &u) const;

    /** Whether this rank evaluates the point. */
    bool
    is_local() const
    {
      return is_here;
    }
    MPI_Comm
    communicator() const
    {
      return model->communicator();
    }
    /** The rank that evaluates the point. */
    unsigned int
    evaluating_rank() const
    {
      return owner;
    }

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
    unsigned int              owner       = 0;
    bool                      is_here     = true;
    bool                      distributed = false;
    std::vector<unsigned int> dofs;
    std::vector<unsigned int> components;
    std::vector<double>       values;
    std::vector<Tensor<1, 3>> gradients;
  };
} // namespace flexmbd
