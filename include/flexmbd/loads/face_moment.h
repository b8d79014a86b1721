#pragma once

#include <deal.II/lac/trilinos_sparse_matrix.h>

#include <flexmbd/base/field_vector.h>
#include <flexmbd/joints/attachment.h>
#include <flexmbd/joints/coupling.h>
#include <flexmbd/loads/amplitude.h>

#include <memory>
#include <string>
#include <vector>

namespace flexmbd
{
  /**
   * A moment M A(t) about an attachment's axis, working through the face's rotation angle
   * theta(u) (doc/theory.md Sec. 6, Eq. 21): virtual work M delta theta, so f_ext = M dtheta/du
   * and the load stiffness is -M d2theta/du2 (Eq. 23). It follows the face as it turns; its
   * work W = int M dtheta is part of W_ext.
   */
  class FaceMoment : public Coupling
  {
  public:
    FaceMoment(std::shared_ptr<const Attachment> face,
               double                            moment,
               std::shared_ptr<const Amplitude>  amplitude);

    /** A += c d(-f)/du = -c M A(t) d2theta/du2. */
    void
    add_tangent(double                                  t,
                const FieldVector                      &u,
                double                                  c,
                dealii::TrilinosWrappers::SparseMatrix &A) const override;
    std::vector<unsigned int>
    dofs() const override;

    /** external += M A(t) dtheta/du (a load: it stores no energy). */
    void
    add_force(double             t,
              const FieldVector &u,
              FieldVector       &internal,
              FieldVector       &external) const override;

  private:
    std::shared_ptr<const Attachment> face;
    double                            moment;
    std::shared_ptr<const Amplitude>  amplitude;
  };
} // namespace flexmbd
