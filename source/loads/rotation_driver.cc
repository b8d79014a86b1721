#include <flexmbd/base/input_error.h>
#include <flexmbd/loads/rotation_driver.h>

#include <cmath>

namespace flexmbd
{
  RotationDriver::RotationDriver(const std::string                &name,
                                 std::shared_ptr<const Attachment> a,
                                 std::shared_ptr<const Attachment> b,
                                 const double                      value,
                                 std::shared_ptr<const Amplitude>  amplitude,
                                 const double                      kappa_theta)
      : driver_name(name)
      , a(std::move(a))
      , b(std::move(b))
      , value(value)
      , amplitude(std::move(amplitude))
      , kappa_theta(kappa_theta)
  {
    check_input(kappa_theta > 0.0, "Joint " + name + ": the driver's penalty must be > 0");
  }

  double
  RotationDriver::error(const double t, const FieldVector &u) const
  {
    const double relative = a->angle(u) - (b ? b->angle(u) : 0.0);
    return std::remainder(relative - value * amplitude->value(t), 2.0 * M_PI);
  }

  double
  RotationDriver::moment(const double t, const FieldVector &u) const
  {
    return -kappa_theta * error(t, u);
  }

  std::vector<std::pair<unsigned int, double>>
  RotationDriver::angle_gradient(const FieldVector &u) const
  {
    std::vector<std::pair<unsigned int, double>> g;
    const Tensor<1, 3>                           ga = a->angle_gradient(u);
    for (const auto &w : a->weights())
      g.emplace_back(w.dof, ga[w.component] * w.inplane);
    if (b)
      {
        const Tensor<1, 3> gb = b->angle_gradient(u);
        for (const auto &w : b->weights())
          g.emplace_back(w.dof, -gb[w.component] * w.inplane);
      }
    return g;
  }

  void
  RotationDriver::add_force(const double       t,
                            const FieldVector &u,
                            FieldVector &,
                            FieldVector &f) const
  {
    const double M = moment(t, u);
    for (const auto &[dof, g] : angle_gradient(u))
      add_to_owned(f, dof, M * g);
  }

  void
  RotationDriver::add_tangent(const double                            t,
                              const FieldVector                      &u,
                              const double                            c,
                              dealii::TrilinosWrappers::SparseMatrix &A) const
  {
    // -df/du = kappa_theta (grad theta grad theta^T + e d2theta/du2).
    const double e    = error(t, u);
    const auto   grad = angle_gradient(u);
    for (const auto &[i, gi] : grad)
      if (A.in_local_range(i))
        for (const auto &[j, gj] : grad)
          A.add(i, j, c * kappa_theta * gi * gj);
    for (const auto &[face, sign] : {std::make_pair(a, 1.0), std::make_pair(b, -1.0)})
      {
        if (!face)
          continue;
        face->add_angle_hessian(u, c * kappa_theta * e * sign, A);
      }
  }

  std::vector<unsigned int>
  RotationDriver::dofs() const
  {
    return a->dofs(b.get());
  }

  bool
  RotationDriver::bounds_stable_increment() const
  {
    return true;
  }
} // namespace flexmbd
