#pragma once

#include <deal.II/base/tensor.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/fe/mapping.h>
#include <deal.II/lac/full_matrix.h>

#include <flexmbd/base/field_vector.h>
#include <flexmbd/body/body_rotations.h>
#include <flexmbd/joints/coupling.h>

#include <functional>
#include <memory>
#include <vector>

namespace flexmbd
{
  /**
   * The last factorized tangent K_0, turned with the bodies to the current iterate, as the
   * preconditioner of Krylov-accelerated Newton (doc/theory.md Sec. 4.4):
   *
   *   K ~ Q K_0 Q^T + V C V^T,    C = A - D A D^T,
   *
   * Q the bodies' turns since K_0 was formed (BodyRotations), applied node by node. Q K_0 Q^T
   * is exact for the cells (objective) and the mass (the same for every component), but not
   * for the couplings' penalties between two bodies that turned differently: their constant
   * tangent H = V A V^T, over the columns V of the face weights of each body's side in each
   * component, becomes Q H Q^T = V D A D^T V^T (Q V = V D, D the blocks of the sides' bodies'
   * turns). V C V^T puts H back; Woodbury's identity applies it with K_0^-1 V, solved once per
   * factorization:
   *
   *   K^-1 r = P^-1 r - Y (I + C V^T Y)^-1 C V^T P^-1 r,   P^-1 = Q K_0^-1 Q^T,
   *   Y = P^-1 V = Q Z D^T,   Z = K_0^-1 V,   V^T Y = D (V^T Z) D^T,
   *
   * applied in K_0's frame, so that a new turn costs only m x m products and each solve two
   * turns, one solve with K_0 and m vector updates.
   */
  class CorotatedTangent
  {
  public:
    using Solve = std::function<void(FieldVector &x, const FieldVector &b)>;

    /**
     * @param couplings their penalty_rows() between two bodies make V and A
     * @param layout    a field of the system's layout
     * @param solve     x = K_0^-1 b with the last factorized tangent (x zero on entry)
     * @param zero_prescribed  zeroes a field's prescribed entries
     * @param to_coordinates   the columns V in the solved coordinates: a rigid body's face
     *                  weights condensed on its masters (T^T V, RigidBodyKinematics); null:
     *                  none
     */
    CorotatedTangent(const dealii::DoFHandler<3>                        &dofs,
                     const dealii::Mapping<3>                           &mapping,
                     const std::vector<std::shared_ptr<const Coupling>> &couplings,
                     const FieldVector                                  &layout,
                     Solve                                               solve,
                     std::function<void(FieldVector &)>                  zero_prescribed,
                     std::function<void(FieldVector &)>                  to_coordinates = nullptr);

    /** The tangent was formed again: K_0^-1 V must be solved again. */
    void
    forget_factorization()
    {
      have_solved_columns = false;
    }

    /** Prepare solve() at iterate @p u for K_0 formed at @p u_tangent. Collective. */
    void
    turn(const FieldVector &u_tangent, const FieldVector &u);

    /** z = K^-1 r as above (z zero at prescribed DoFs). Collective. */
    void
    solve(FieldVector &z, const FieldVector &r);

  private:
    /** V^T w: the columns' sparse entries against the owned entries, summed over ranks. */
    std::vector<double>
    column_products(const FieldVector &w) const;

    BodyRotations                      rotations;
    Solve                              solve_kept;
    std::function<void(FieldVector &)> zero_prescribed;
    /** Per column: its body, and its owned entries (local index, weight). */
    std::vector<unsigned int>                                 column_body;
    std::vector<std::vector<std::pair<unsigned int, double>>> column_entries;
    std::vector<FieldVector> V, solved_columns; ///< V and Z = K_0^-1 V
    /** A; V^T Z; D, C = A - D A D^T and (I + C V^T Y)^-1 at the current turn. */
    dealii::FullMatrix<double> A, columns_solved, D, C, capacitance_inverse;
    bool                       have_solved_columns = false;
    std::vector<Tensor<2, 3>>  Q;
    FieldVector                turned_residual;
  };
} // namespace flexmbd
