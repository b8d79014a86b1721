#include <flexmbd/loads/face_moment.h>

namespace flexmbd
{
  FaceMoment::FaceMoment(std::shared_ptr<const Attachment> face,
                         const double                      moment,
                         std::shared_ptr<const Amplitude>  amplitude)
      : face(std::move(face))
      , moment(moment)
      , amplitude(std::move(amplitude))
  {
  }

  void
  FaceMoment::add_force(const double t, const FieldVector &u, FieldVector &, FieldVector &f) const
  {
    const double       M    = moment * amplitude->value(t);
    const Tensor<1, 3> grad = face->angle_gradient(u);
    // d theta / d u_i = grad . d(d_h)/du_i = grad[c_i] * inplane weight of i.
    for (const auto &w : face->weights())
      add_to_owned(f, w.dof, M * grad[w.component] * w.inplane);
  }

  void
  FaceMoment::add_tangent(const double                            t,
                          const FieldVector                      &u,
                          const double                            c,
                          dealii::TrilinosWrappers::SparseMatrix &A) const
  {
    const double M = moment * amplitude->value(t);
    if (M == 0.0)
      return;
    face->add_angle_hessian(u, -c * M, A);
  }

  std::vector<unsigned int>
  FaceMoment::dofs() const
  {
    return face->dofs();
  }
} // namespace flexmbd
