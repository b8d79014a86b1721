#pragma once

#include <deal.II/lac/trilinos_sparse_matrix.h>

#include <flexmbd/base/field_vector.h>
#include <flexmbd/joints/attachment.h>
#include <flexmbd/joints/coupling.h>
#include <flexmbd/joints/face_stress_resultant.h>

#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace flexmbd
{
  /**
   * A hinge between two attachments (or one attachment and the ground) enforced by a penalty
   * on the face functionals (doc/theory.md Sec. 6, Eqs. 21-22):
   *
   *   g_t = t_a - t_b,  g_d = d_a - d_b   (ground: g_t = t_a, g_d = d_a - e)
   *   Pi  = kappa/2 |g_t|^2 + kappa I_zeta/2 |g_d|^2,   kappa = gamma E |G| / h
   *
   * Revolute leaves the rotation about e free; Fixed also ties the in-plane directors. All
   * functionals are linear, so Pi is quadratic: a constant symmetric Hessian over the DoFs
   * of both faces, exact under any large rotation.
   */
  class RevoluteJoint : public Coupling
  {
  public:
    enum class Type
    {
      revolute,
      fixed
    };

    /**
     * @param b        the second face; null: the ground
     * @param kappa    translational penalty stiffness (force/length)
     * @param resultant_a, resultant_b  the faces' stress resultants: given, the joint is
     *                 enforced by Nitsche's method (Eq. 24), otherwise by the penalty alone
     */
    RevoluteJoint(const std::string                         &name,
                  Type                                       type,
                  std::shared_ptr<const Attachment>          a,
                  std::shared_ptr<const Attachment>          b,
                  double                                     kappa,
                  std::shared_ptr<const FaceStressResultant> resultant_a = nullptr,
                  std::shared_ptr<const FaceStressResultant> resultant_b = nullptr);

    /** The joint's potential: Pi(u) (penalty), -lambda(u).g(u) + Pi(u) (Nitsche). */
    double
    energy(const FieldVector &u) const;
    /** f += dPi/du. */
    void
    add_force(const FieldVector &u, FieldVector &f) const;
    /** A += c d2Pi/du2 (entries must be in A's sparsity: see dofs()). Nitsche: without the
     *  term g . d2lambda/du2, which vanishes with the violation. */
    void
    add_tangent(const FieldVector &u, double c, dealii::TrilinosWrappers::SparseMatrix &A) const;
    bool
    is_nitsche() const
    {
      return resultant_a != nullptr;
    }
    /** The DoFs the joint couples (for the sparsity pattern). */
    std::vector<unsigned int>
    dofs() const override;

    // Coupling: its force is internal (a stored potential), its tangent constant, and its
    // penalty bounds the explicit increment.
    /** internal += dPi/du (independent of @p t). */
    void
    add_force(double             t,
              const FieldVector &u,
              FieldVector       &internal,
              FieldVector       &external) const override;
    /** energy(u). */
    double
    stored_energy(const FieldVector &u) const override;
    /** add_tangent(u, c, A) (independent of @p t). */
    void
    add_tangent(double                                  t,
                const FieldVector                      &u,
                double                                  c,
                dealii::TrilinosWrappers::SparseMatrix &A) const override;
    /** true: the penalty Hessian is constant, and Nitsche's is with a linear face stress. */
    bool
    has_constant_tangent() const override;
    /** true: the penalty is a stiffness between the faces. */
    bool
    bounds_stable_increment() const override;
    /** Nitsche's method: its multiplier comes from the face stress, not a stable penalty. */
    std::string
    explicit_integration_obstacle() const override;
    /** Its rows: 3 translation, 3 director (+3 in-plane: fixed). */
    std::vector<PenaltyRow>
    penalty_rows() const override
    {
      return rows;
    }

    /** |g_t|: the translational violation (length). */
    double
    gap(const FieldVector &u) const;
    /** The axis misalignment: the part of g_d normal to the axis (rad, for small values). */
    double
    tilt(const FieldVector &u) const;
    /** Force the joint applies to body a: -kappa g_t (force); body b gets the opposite. */
    Tensor<1, 3>
    reaction_force(const FieldVector &u) const;
    /** Magnitude of the moment that holds the axes aligned: kappa I_zeta times the normal
     *  part of g_d (force length). */
    double
    reaction_moment(const FieldVector &u) const;
    /** Relative rotation angle about the axis, theta_a - theta_b, in (-pi, pi]. */
    double
    relative_angle(const FieldVector &u) const;

    const std::string &
    name() const
    {
      return joint_name;
    }

  private:
    /** One linear constraint functional g_k(u) = sum coef_i u_i + offset, weighted by kappa_k. */
    using Row = PenaltyRow;
    double
    value(const Row &row, const FieldVector &u) const;
    /** Nitsche's multiplier estimates for the first six rows and, if asked, their gradients. */
    void
    multipliers(const FieldVector                           &u,
                std::vector<double>                         &lambda,
                std::vector<std::map<unsigned int, double>> *gradients) const;

    std::string                                joint_name;
    std::shared_ptr<const Attachment>          a, b;
    std::shared_ptr<const FaceStressResultant> resultant_a, resultant_b;
    std::vector<Row> rows; ///< 3 translation, 3 director (+3 in-plane: fixed)
  };
} // namespace flexmbd
