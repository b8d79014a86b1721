#pragma once

#include <deal.II/base/quadrature.h>
#include <deal.II/base/tensor.h>
#include <deal.II/fe/fe.h>
#include <deal.II/fe/mapping.h>

#include <flexmbd/base/field_vector.h>
#include <flexmbd/body/dof_layout.h>
#include <flexmbd/loads/amplitude.h>

#include <memory>
#include <vector>

namespace flexmbd
{
  /**
   * The dead loads on the bodies: tractions on faces (force per reference area) and body
   * forces on bodies (force per reference volume), each scaled by its amplitude A(t). Each is
   * integrated once into the load vector at A = 1; at time t they add sum_k A_k(t) f_k to
   * f_ext.
   */
  class DeadLoads
  {
  public:
    /** A traction @p traction (force per reference area) on face @p face, scaled by A(t). */
    void
    add_traction(dealii::types::boundary_id       face,
                 const dealii::Tensor<1, 3>      &traction,
                 std::shared_ptr<const Amplitude> amplitude);

    /** A body force @p force_per_volume (force per reference volume) on the cells of
     *  @p body, scaled by A(t). */
    void
    add_body_force(dealii::types::material_id       body,
                   const dealii::Tensor<1, 3>      &force_per_volume,
                   std::shared_ptr<const Amplitude> amplitude);

    /** Integrate every load added so far over this rank's cells of @p layout (an InputError
     *  if a load's face or body has none on any rank). Collective; call once. */
    void
    assemble(const DofLayout                &layout,
             const dealii::FiniteElement<3> &fe,
             const dealii::Mapping<3>       &mapping,
             const dealii::Quadrature<3>    &quadrature,
             const dealii::Quadrature<2>    &face_quadrature);

    /** external += sum_k A_k(t) f_k at time @p t (s). */
    void
    add_to(double t, FieldVector &external) const;

  private:
    struct Load
    {
      bool                             is_traction;
      unsigned int                     id; ///< the face or the body
      dealii::Tensor<1, 3>             vector;
      std::shared_ptr<const Amplitude> amplitude;
    };
    struct Assembled
    {
      FieldVector                      unit_vector; ///< the load at A = 1
      std::shared_ptr<const Amplitude> amplitude;
    };

    std::vector<Load>      pending;
    std::vector<Assembled> loads;
  };
} // namespace flexmbd
