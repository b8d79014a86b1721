#pragma once

#include <deal.II/base/point.h>
#include <deal.II/base/tensor.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/fe/mapping.h>
#include <deal.II/lac/trilinos_sparse_matrix.h>

#include <flexmbd/base/field_vector.h>

#include <string>
#include <vector>

namespace flexmbd
{
  using dealii::Tensor;

  /**
   * A named face of a body with a reference point (its centroid) and an axis e: the place
   * where joints, face loads and reduced-model interfaces attach (Exudyn's markers). It
   * provides the face functionals of doc/theory.md Sec. 6 (Eq. 21), all linear in u:
   *
   *   t(u)   = int_G w u dA                              mean translation
   *   d(u)   = e   + (1/I_zeta) int_G w zeta u dA        axis director
   *   d_h(u) = e_h + (1/I_eta)  int_G w eta  u dA        in-plane director
   *
   * with w = 1/|G|, zeta = (X - X_J).e, eta = (X - X_J).e_h, e_h = e x n (n the face normal).
   * Linear functionals need no rotation parameters and hold for any large rotation; the face's
   * rotation angle about e is the angle of d_h projected on the plane normal to e.
   *
   * Every rank holds the whole attachment (its weights are summed over the ranks' faces);
   * the functionals read the face's DoFs from a ghosted field (SolidModel::ghosted()), which
   * holds them only if a coupling registered them (SolidModel::add_coupling): a face that
   * only reports (a face probe) uses translation_over_ranks().
   */
  class Attachment
  {
  public:
    /** One DoF's weights in the three functionals. */
    struct Weight
    {
      unsigned int dof;
      unsigned int component;
      double       translation; ///< int w N_i dA
      double       axial;       ///< int w zeta N_i dA / I_zeta
      double       inplane;     ///< int w eta N_i dA / I_eta
    };

    /**
     * @param face      boundary id of the face's physical group
     * @param axis      the joint axis e (normalized here)
     * @param inplane_direction e_h; zero: e x n. Give the partner face's e_h when two faces
     *                  must share one (their normals are opposite).
     */
    Attachment(const std::string           &name,
               const dealii::DoFHandler<3> &dofs,
               const dealii::Mapping<3>    &mapping,
               dealii::types::boundary_id   face,
               const Tensor<1, 3>          &axis,
               const Tensor<1, 3>          &inplane_direction = Tensor<1, 3>());

    Tensor<1, 3>
    translation(const FieldVector &u) const;

    /**
     * t(u) from the DoFs each rank owns, summed over the ranks: needs no ghost of the face,
     * so any face can report; collective (every rank calls it). On one rank it is
     * translation(u), to the bit.
     */
    Tensor<1, 3>
    translation_over_ranks(const FieldVector &u) const;
    Tensor<1, 3>
    axis_director(const FieldVector &u) const;
    Tensor<1, 3>
    inplane_director(const FieldVector &u) const;
    /** Rotation angle of the face about e, in (-pi, pi], 0 in the reference configuration. */
    double
    angle(const FieldVector &u) const;
    /**
     * Gradient of angle() with respect to the in-plane director (a vector normal to e);
     * with @p hessian, also its second derivative (3 x 3).
     */
    Tensor<1, 3>
    angle_gradient(const FieldVector &u, Tensor<2, 3> *hessian = nullptr) const;
    /**
     * A += factor x (second derivative of angle() by the face's DoFs), on the rows this rank
     * owns: the part of a moment's tangent (on the angle) that comes from the angle's
     * curvature.
     */
    void
    add_angle_hessian(const FieldVector                      &u,
                      double                                  factor,
                      dealii::TrilinosWrappers::SparseMatrix &A) const;

    const std::string &
    name() const
    {
      return attachment_name;
    }
    const std::vector<Weight> &
    weights() const
    {
      return dof_weights;
    }
    /** The DoFs of the face (those the functionals depend on), with those of @p other. */
    std::vector<unsigned int>
    dofs(const Attachment *other = nullptr) const;
    const dealii::Point<3> &
    reference_point() const
    {
      return centroid;
    }
    const Tensor<1, 3> &
    axis() const
    {
      return e;
    }
    const Tensor<1, 3> &
    inplane_axis() const
    {
      return e_h;
    }
    double
    area() const
    {
      return face_area;
    }
    /** I_zeta = int w zeta^2 dA (length^2). */
    double
    axial_inertia() const
    {
      return I_zeta;
    }
    /** Height of the cells on the face, normal to it: the element size h of the penalty. */
    double
    element_size() const
    {
      return h;
    }
    dealii::types::material_id
    body() const
    {
      return body_id;
    }

  private:
    /** offset + sum_i weight_i u_i e_(c_i): the common form of the three functionals. */
    Tensor<1, 3>
    functional(const FieldVector &u, double Weight::*weight, const Tensor<1, 3> &offset) const;

    std::string                attachment_name;
    dealii::Point<3>           centroid;
    Tensor<1, 3>               e, e_h;
    double                     face_area = 0, I_zeta = 0, I_eta = 0, h = 0;
    dealii::types::material_id body_id = 0;
    std::vector<Weight>        dof_weights;
  };
} // namespace flexmbd
