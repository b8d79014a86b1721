#include <flexmbd/base/input_error.h>
#include <flexmbd/joints/revolute_joint.h>

#include <algorithm>
#include <cmath>
#include <map>

namespace flexmbd
{
  using namespace dealii;

  RevoluteJoint::RevoluteJoint(const std::string                         &name,
                               const Type                                 type,
                               std::shared_ptr<const Attachment>          a_,
                               std::shared_ptr<const Attachment>          b_,
                               const double                               kappa,
                               std::shared_ptr<const FaceStressResultant> resultant_a_,
                               std::shared_ptr<const FaceStressResultant> resultant_b_)
      : joint_name(name)
      , a(std::move(a_))
      , b(std::move(b_))
      , resultant_a(std::move(resultant_a_))
      , resultant_b(std::move(resultant_b_))
  {
    check_input(kappa > 0.0, "Joint " + name + ": the penalty stiffness must be > 0");
    if (b)
      {
        const double size = std::sqrt(a->area());
        check_input(a->reference_point().distance(b->reference_point()) <= 1e-6 * size,
                    "Joint " + name + ": faces " + a->name() + " and " + b->name() +
                        " do not meet at one point (centroids " +
                        std::to_string(a->reference_point().distance(b->reference_point())) +
                        " apart)");
        check_input(std::abs(std::abs(a->axis() * b->axis()) - 1.0) < 1e-12,
                    "Joint " + name + ": the two faces were given different axes");
      }
    // The director rows carry I_zeta so that both terms are energies of the same kind.
    const double I_zeta = b ? 0.5 * (a->axial_inertia() + b->axial_inertia()) : a->axial_inertia();
    const auto   add_rows = [&](auto weight_of, const double k) {
      for (unsigned int c = 0; c < 3; ++c)
        {
          std::map<unsigned int, double> entries;
          for (const auto &w : a->weights())
            if (w.component == c)
              entries[w.dof] += weight_of(w);
          if (b)
            for (const auto &w : b->weights())
              if (w.component == c)
                entries[w.dof] -= weight_of(w);
          rows.push_back({{entries.begin(), entries.end()}, k});
        }
    };
    add_rows([](const Attachment::Weight &w) { return w.translation; }, kappa);
    add_rows([](const Attachment::Weight &w) { return w.axial; }, kappa * I_zeta);
    if (type == Type::fixed)
      {
        const double I_eta_weight = kappa * I_zeta;
        add_rows([](const Attachment::Weight &w) { return w.inplane; }, I_eta_weight);
      }
  }

  double
  RevoluteJoint::value(const Row &row, const FieldVector &u) const
  {
    double g = 0;
    for (const auto &[dof, c] : row.entries)
      g += c * u(dof);
    return g;
  }

  void
  RevoluteJoint::multipliers(const FieldVector                           &u,
                             std::vector<double>                         &lambda,
                             std::vector<std::map<unsigned int, double>> *gradients) const
  {
    // lambda = force (and first moment) the joint applies to body a, estimated from the
    // stress on both faces: (R_a - R_b)/2, or R_a at the ground (Eq. 24).
    lambda.assign(6, 0.0);
    if (gradients)
      gradients->assign(6, {});
    const double weight = b ? 0.5 : 1.0;
    for (const auto &[resultant, sign] :
         {std::make_pair(resultant_a, weight), std::make_pair(resultant_b, -weight)})
      {
        if (!resultant)
          continue;
        Tensor<1, 3>                                            force, moment;
        std::map<unsigned int, FaceStressResultant::Derivative> d;
        resultant->evaluate(u, force, moment, gradients ? &d : nullptr);
        for (unsigned int c = 0; c < 3; ++c)
          {
            lambda[c] += sign * force[c];
            lambda[3 + c] += sign * moment[c];
          }
        if (gradients)
          for (const auto &[dof, derivative] : d)
            for (unsigned int c = 0; c < 3; ++c)
              {
                (*gradients)[c][dof] += sign * derivative.force[c];
                (*gradients)[3 + c][dof] += sign * derivative.moment[c];
              }
      }
  }

  double
  RevoluteJoint::energy(const FieldVector &u) const
  {
    double pi = 0;
    for (const auto &row : rows)
      {
        const double g = value(row, u);
        pi += 0.5 * row.kappa * g * g;
      }
    if (is_nitsche())
      {
        std::vector<double> lambda;
        multipliers(u, lambda, nullptr);
        for (unsigned int k = 0; k < 6; ++k)
          pi -= lambda[k] * value(rows[k], u);
      }
    return pi;
  }

  void
  RevoluteJoint::add_force(const FieldVector &u, FieldVector &f) const
  {
    std::vector<double>                         lambda(6, 0.0);
    std::vector<std::map<unsigned int, double>> dlambda;
    if (is_nitsche())
      multipliers(u, lambda, &dlambda);
    for (unsigned int k = 0; k < rows.size(); ++k)
      {
        const double g      = value(rows[k], u);
        const double factor = rows[k].kappa * g - (k < 6 ? lambda[k] : 0.0);
        for (const auto &[dof, c] : rows[k].entries)
          add_to_owned(f, dof, factor * c);
        if (is_nitsche() && k < 6)
          for (const auto &[dof, dl] : dlambda[k])
            add_to_owned(f, dof, -g * dl);
      }
  }

  void
  RevoluteJoint::add_tangent(const FieldVector              &u,
                             const double                    c,
                             TrilinosWrappers::SparseMatrix &A) const
  {
    // Each rank adds the rows it owns (every rank evaluates the joint alike).
    for (const auto &row : rows)
      for (const auto &[i, ci] : row.entries)
        if (A.in_local_range(i))
          for (const auto &[j, cj] : row.entries)
            A.add(i, j, c * row.kappa * ci * cj);
    if (!is_nitsche())
      return;
    std::vector<double>                         lambda;
    std::vector<std::map<unsigned int, double>> dlambda;
    multipliers(u, lambda, &dlambda);
    for (unsigned int k = 0; k < 6; ++k)
      for (const auto &[i, gi] : rows[k].entries)
        for (const auto &[j, lj] : dlambda[k])
          {
            // -(dg dlambda^T + dlambda dg^T)
            if (A.in_local_range(i))
              A.add(i, j, -c * gi * lj);
            if (A.in_local_range(j))
              A.add(j, i, -c * gi * lj);
          }
  }

  std::vector<unsigned int>
  RevoluteJoint::dofs() const
  {
    std::vector<unsigned int> result = a->dofs(b.get());
    for (const auto &resultant : {resultant_a, resultant_b})
      if (resultant)
        for (const unsigned int dof : resultant->dofs())
          result.push_back(dof);
    std::sort(result.begin(), result.end());
    result.erase(std::unique(result.begin(), result.end()), result.end());
    return result;
  }

  double
  RevoluteJoint::gap(const FieldVector &u) const
  {
    double g2 = 0;
    for (unsigned int k = 0; k < 3; ++k)
      g2 += std::pow(value(rows[k], u), 2);
    return std::sqrt(g2);
  }

  double
  RevoluteJoint::tilt(const FieldVector &u) const
  {
    // The axis misalignment proper: the part of g_d normal to the axis. (Its part along e is
    // the difference of the two faces' through-thickness strain, which the director rows also
    // hold to zero; it is no rotation.)
    Tensor<1, 3> g;
    for (unsigned int k = 0; k < 3; ++k)
      g[k] = value(rows[3 + k], u);
    return (g - (g * a->axis()) * a->axis()).norm();
  }

  Tensor<1, 3>
  RevoluteJoint::reaction_force(const FieldVector &u) const
  {
    Tensor<1, 3> f;
    for (unsigned int k = 0; k < 3; ++k)
      f[k] = -rows[k].kappa * value(rows[k], u);
    return f;
  }

  double
  RevoluteJoint::reaction_moment(const FieldVector &u) const
  {
    // The moment that holds the axes aligned: the penalty on the normal part of g_d (tilt()).
    Tensor<1, 3> m;
    for (unsigned int k = 0; k < 3; ++k)
      m[k] = rows[3 + k].kappa * value(rows[3 + k], u);
    return (m - (m * a->axis()) * a->axis()).norm();
  }

  double
  RevoluteJoint::relative_angle(const FieldVector &u) const
  {
    const double theta = a->angle(u) - (b ? b->angle(u) : 0.0);
    return std::remainder(theta, 2.0 * M_PI);
  }

  void
  RevoluteJoint::add_force(const double,
                           const FieldVector &u,
                           FieldVector       &internal,
                           FieldVector &) const
  {
    add_force(u, internal);
  }

  double
  RevoluteJoint::stored_energy(const FieldVector &u) const
  {
    return energy(u);
  }

  void
  RevoluteJoint::add_tangent(const double,
                             const FieldVector                      &u,
                             const double                            c,
                             dealii::TrilinosWrappers::SparseMatrix &A) const
  {
    add_tangent(u, c, A);
  }

  bool
  RevoluteJoint::has_constant_tangent() const
  {
    return true;
  }

  bool
  RevoluteJoint::bounds_stable_increment() const
  {
    return true;
  }

  std::string
  RevoluteJoint::explicit_integration_obstacle() const
  {
    if (!is_nitsche())
      return {};
    return "Joint " + joint_name +
           " is enforced by Nitsche's method, which is for the implicit schemes (its multiplier "
           "comes from the face stress, not from a stable penalty); the explicit central "
           "differences need the Penalty enforcement";
  }
} // namespace flexmbd
