#pragma once

#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/trilinos_sparse_matrix.h>

#include <flexmbd/base/field_vector.h>
#include <flexmbd/body/dense_block.h>
#include <flexmbd/body/dof_layout.h>
#include <flexmbd/body/rigid_body_kinematics.h>
#include <flexmbd/body/substructure_kinematics.h>
#include <flexmbd/solvers/linear_solver.h>
#include <flexmbd/time_integration/second_order_system.h>

#include <functional>
#include <vector>

namespace flexmbd
{
  /**
   * The tangent c_M M + c_C C + c_K K of the implicit schemes and the linear solves with it.
   * The matrix that is factorized is a copy with the prescribed rows and columns replaced by
   * the identity (scaled like the diagonal), so that the free DoFs see a symmetric system; a
   * solve lifts the prescribed part of the correction to the right-hand side. It keeps which
   * coefficients the factorization belongs to, factorizes on the first solve after an
   * assembly, and tells when a constant tangent can be kept.
   */
  class ConstrainedTangent
  {
  public:
    /** The linear solver of @p parameters. */
    explicit ConstrainedTangent(const LinearSolver::Parameters &parameters);

    /** Size both matrices for @p sparsity, over the owned DoFs of @p layout; forgets any
     *  assembled tangent. The linear solver is chosen for the matrix here
     *  (LinearSolver::choose). */
    void
    reinit(const DofLayout &layout, const dealii::DynamicSparsityPattern &sparsity);
    /** The same, with the factorized copy on @p factorized_sparsity, a part of @p sparsity
     *  that holds every entry the constrained copy keeps (without the rows and columns of
     *  the substructures' followers but their diagonal: their cells' couplings would cost
     *  the factorization as much as a full FE body). */
    void
    reinit(const DofLayout                      &layout,
           const dealii::DynamicSparsityPattern &sparsity,
           const dealii::DynamicSparsityPattern &factorized_sparsity);

    /** The tangent that the cells, couplings and mass are added to, over all DoFs. */
    dealii::TrilinosWrappers::SparseMatrix &
    matrix()
    {
      return tangent_matrix;
    }
    const dealii::TrilinosWrappers::SparseMatrix &
    matrix() const
    {
      return tangent_matrix;
    }

    /** Whether a tangent was assembled with exactly the @p coefficients. */
    bool
    holds(const TangentCoefficients &coefficients) const;

    /** The rigid bodies whose nodes follow their masters (null: none): their followers are
     *  then held like prescribed DoFs (with no prescribed correction: a solve expands its
     *  result, x <- T x), their masters' rows and columns are those constrain() is given. */
    void
    set_rigid_bodies(const RigidBodyKinematics *rigid);
    /** The substructures (null: none): their followers held like prescribed DoFs, with a
     *  zero correction (the solve does not expand: their motion is a nonlinear function of
     *  their carriers, whose rows and columns are those constrain() is given). */
    void
    set_substructures(const SubstructureKinematics *substructures);
    /** After matrix() has been assembled with @p coefficients: form the constrained copy (the
     *  prescribed rows and columns of @p layout by the identity, each rank its own rows;
     *  with condensed bodies (rigid bodies, substructures) their followers' too, and the rows
     *  and columns of the DoFs that carry their coordinates made of @p blocks (their mass
     *  and stiffness) and of @p condensed_couplings, the couplings on their faces condensed,
     *  T^T H T, which matrix() must not hold); the factorization is made on the next solve.
     *  Collective. */
    void
    constrain(const DofLayout                             &layout,
              const TangentCoefficients                   &coefficients,
              const std::vector<DenseBlock>               &blocks              = {},
              const std::vector<const Epetra_CrsMatrix *> &condensed_couplings = {});

    /** Solve K x = b for the free DoFs with x's prescribed entries given (kept): the
     *  prescribed correction is lifted, b_free - K_free,prescribed x_prescribed (with rigid
     *  bodies: T^T K T x = T^T b, then x <- T x). */
    void
    solve(const DofLayout &layout, FieldVector &x, const FieldVector &b);

    /** Whether a tangent has been assembled since reinit(). */
    bool
    is_assembled() const
    {
      return assembled;
    }
    LinearSolver &
    linear_solver()
    {
      return solver;
    }
    const LinearSolver &
    linear_solver() const
    {
      return solver;
    }

  private:
    void
    add_condensed_bodies(const std::vector<DenseBlock>                              &blocks,
                         const std::vector<const Epetra_CrsMatrix *>                &couplings,
                         const std::function<bool(dealii::types::global_dof_index)> &prescribed,
                         const std::function<bool(dealii::types::global_dof_index)> &follower);

    dealii::TrilinosWrappers::SparseMatrix tangent_matrix;     ///< c_M M + c_C C + c_K K
    dealii::TrilinosWrappers::SparseMatrix constrained_matrix; ///< prescribed by the identity
    LinearSolver                           solver;
    bool                                   assembled   = false;
    bool                                   own_pattern = false; ///< constrained copy's

    bool                          factorized = false;
    TangentCoefficients           coefficients_assembled;
    const RigidBodyKinematics    *rigid_bodies  = nullptr;
    const SubstructureKinematics *substructures = nullptr;
    /** The condensed couplings of the last constrain() (their part of a prescribed lift). */
    std::vector<const Epetra_CrsMatrix *> condensed_coupling_parts;
  };
} // namespace flexmbd
