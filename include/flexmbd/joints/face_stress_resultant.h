#pragma once

#include <deal.II/base/tensor.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/fe/mapping.h>

#include <flexmbd/base/field_vector.h>
#include <flexmbd/materials/material.h>

#include <functional>
#include <map>
#include <vector>

namespace flexmbd
{
  /**
   * The stress resultants a body transmits through one of its faces, from the first
   * Piola–Kirchhoff stress of the cells on the face (doc/theory.md, Sec. 6, Eq. 24):
   *
   *   R(u)      = int_G P N dA           (force; from the stress averaged over the face's cells)
   *   R_zeta(u) = int_G zeta P N dA      (first moment about the face's reference point,
   *                                        conjugate to the axis director; force length)
   *
   * and their derivatives with respect to the DoFs of those cells. Nitsche's method uses them
   * in place of the joint's unknown multipliers.
   *
   * Under MPI each rank integrates over the face cells it owns, and evaluate() sums over the
   * ranks (collective), so every rank gets the whole resultant.
   */
  class FaceStressResultant
  {
  public:
    /** Derivatives of (R, R_zeta) with respect to one DoF. */
    struct Derivative
    {
      Tensor<1, 3> force;
      Tensor<1, 3> moment;
    };

    /**
     * @param material   the material of a cell's body
     * @param linear     geometrically linear kinematics: P = C_0 : sym(H)
     */
    FaceStressResultant(const dealii::DoFHandler<3>                                &dofs,
                        const dealii::Mapping<3>                                   &mapping,
                        dealii::types::boundary_id                                  face,
                        const dealii::Point<3>                                     &reference_point,
                        const Tensor<1, 3>                                         &axis,
                        std::function<const Material &(dealii::types::material_id)> material,
                        bool                                                        linear);

    /** R and R_zeta at @p u (ghosted); with @p derivatives, also d/du (keyed by DoF). */
    void
    evaluate(const FieldVector                  &u,
             Tensor<1, 3>                       &force,
             Tensor<1, 3>                       &moment,
             std::map<unsigned int, Derivative> *derivatives) const;

    /** All DoFs the resultants depend on (of the cells on the face, over all ranks). */
    std::vector<unsigned int>
    dofs() const;

  private:
    struct Point
    {
      std::vector<unsigned int> dofs;             ///< of the cell
      std::vector<unsigned int> components;       ///< of each cell DoF
      std::vector<Tensor<1, 3>> gradients;        ///< reference shape gradients
      Tensor<1, 3>              normal;           ///< N times JxW
      double                    zeta;             ///< 0 for the cell points
      bool                      for_force = true; ///< cell point (force) or face point (moment)
      const Material           *material;
    };
    std::vector<Point>        points; ///< of this rank's cells
    bool                      linear;
    MPI_Comm                  communicator;
    std::vector<unsigned int> all_dofs;
  };
} // namespace flexmbd
