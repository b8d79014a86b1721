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
   * A motion driver on a revolute joint (an Adams MOTION, an Abaqus connector motion): the
   * relative face angle theta_a - theta_b follows theta_p(t) = value A(t), enforced by a
   * rotational penalty kappa_theta = kappa I_eta (doc/theory.md, Sec. 6):
   *
   *   e = theta_a(u) - theta_b(u) - theta_p(t)  (wrapped to (-pi, pi]),  M_r = -kappa_theta e
   *
   * M_r is the driving (reaction) moment on body a. It is applied as a u- and t-dependent
   * load, f = M_r dtheta/du, so its work int M_r dtheta is part of W_ext.
   */
  class RotationDriver : public Coupling
  {
  public:
    /** @p b null: relative to the ground. */
    RotationDriver(const std::string                &name,
                   std::shared_ptr<const Attachment> a,
                   std::shared_ptr<const Attachment> b,
                   double                            value,
                   std::shared_ptr<const Amplitude>  amplitude,
                   double                            kappa_theta);

    /** The driving moment M_r on body a at (t, u) (force length). */
    double
    moment(double t, const FieldVector &u) const;
    /** A += c d(-f)/du. */
    void
    add_tangent(double                                  t,
                const FieldVector                      &u,
                double                                  c,
                dealii::TrilinosWrappers::SparseMatrix &A) const override;
    std::vector<unsigned int>
    dofs() const override;

    /** external += M_r dtheta_rel/du (a load: it stores no energy). */
    void
    add_force(double             t,
              const FieldVector &u,
              FieldVector       &internal,
              FieldVector       &external) const override;
    /** true: its rotational penalty is a stiffness. */
    bool
    bounds_stable_increment() const override;
    const std::string &
    name() const
    {
      return driver_name;
    }

  private:
    /** dtheta_rel/du as (dof, value) pairs; with @p hessian also the per-face Hessians. */
    std::vector<std::pair<unsigned int, double>>
    angle_gradient(const FieldVector &u) const;
    double
    error(double t, const FieldVector &u) const;

    std::string                       driver_name;
    std::shared_ptr<const Attachment> a, b;
    double                            value;
    std::shared_ptr<const Amplitude>  amplitude;
    double                            kappa_theta;
  };
} // namespace flexmbd
