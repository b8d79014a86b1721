#pragma once

#include <deal.II/base/index_set.h>
#include <deal.II/base/tensor.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/fe/mapping.h>
#include <deal.II/lac/full_matrix.h>
#include <deal.II/lac/trilinos_sparse_matrix.h>

#include <flexmbd/base/field_vector.h>

#include <array>
#include <memory>
#include <string>
#include <vector>

#include <Epetra_CrsMatrix.h>

namespace flexmbd
{
  using dealii::Tensor;

  /**
   * The rigid bodies of a finite-element model (Body NAME/Model = Rigid; doc/theory.md
   * Sec. 3.1). A rigid body keeps its mesh and its DoFs, but every node follows the affine
   * motion of four of its nodes, the masters a, b, c, d (natural coordinates):
   *
   *   u(X) = sum_k lambda_k(X) u_k,    lambda_k the barycentric coordinates of X in abcd,
   *
   * so x(X) = x_c + F (X - X_c) holds exactly for any large rotation F = R, and the body's
   * consistent mass, condensed on the twelve master DoFs, is its exact rigid-body inertia
   * (mass, centre and inertia tensor integrated over its mesh). What keeps F a rotation is the
   * body's own material with its stiffness raised (SolidModel): a stiff homogeneous strain.
   *
   * All of it is one linear map u = T u_hat over every DoF of the model: T is the identity
   * at the DoFs of deformable bodies and at the masters; at a follower DoF i (a node of a rigid
   * body other than its masters) T_ii = 1 and T_i,m = lambda_k(X_i), m the same component of
   * master k. The model's fields, forces and tangent are those of u = T u_hat with u_hat's
   * follower entries zero; the follower DoFs are then held like prescribed ones:
   *
   *   expand:   u <- T u_hat            (the followers take the masters' motion)
   *   condense: f <- T^T f, followers 0 (their forces move to the masters: the body's
   *                                      resultant force and moment)
   *   tangent:  T^T K T,                the followers' rows and columns by the identity.
   *
   * The joints, face loads, probes, chords and VTU frames read the body's nodes as those of any
   * body and need nothing of their own: the face kinematics of a rigid body is T, and T^T takes
   * its faces' forces.
   */
  class RigidBodyKinematics
  {
  public:
    /** One rigid body: its material id and name (for messages). */
    struct Body
    {
      dealii::types::material_id id;
      std::string                name;
    };

    /**
     * Choose each body's masters (the farthest-point choice of a well-shaped tetrahedron from
     * its nodes: the same on any number of ranks) and build T over the owned rows of
     * @p owned. An InputError if a body shares a node with another body or its nodes lie in
     * one plane. Collective.
     */
    RigidBodyKinematics(const dealii::DoFHandler<3> &dofs,
                        const dealii::Mapping<3>    &mapping,
                        const dealii::IndexSet      &owned,
                        const std::vector<Body>     &bodies,
                        MPI_Comm                     communicator);

    /** A rigid body's masters and the gradients of its barycentric coordinates. */
    struct Frame
    {
      dealii::types::material_id   id;
      std::array<unsigned int, 12> masters;   ///< x, y, z of a, b, c, d
      std::array<Tensor<1, 3>, 4>  gradients; ///< grad lambda_k (1/length)
      dealii::IndexSet             dofs;      ///< every DoF of the body, over all ranks
    };

    /** The rigid bodies, in the order given. */
    const std::vector<Frame> &
    frames() const
    {
      return body_frames;
    }

    /** The indices in frames() of the bodies that @p dofs (global indices) touch. */
    std::vector<unsigned int>
    bodies_touched(const std::vector<unsigned int> &dofs) const;

    /** The displacements of body @p b's masters in @p u (owned entries). Collective. */
    std::array<double, 12>
    master_values(unsigned int b, const FieldVector &u) const;

    /** Whether DoF @p i (any global index) follows the masters of a rigid body. */
    bool
    is_follower(const dealii::types::global_dof_index i) const
    {
      return followers.is_element(i);
    }

    /** Every DoF of the rigid bodies (followers and masters), over all ranks. */
    const dealii::IndexSet &
    rigid_dofs() const
    {
      return all_rigid;
    }

    /** u <- T u_hat on the owned entries (u's follower entries are replaced). */
    void
    expand(FieldVector &u) const;

    /** f <- T^T f on the owned entries, zero at the followers (f compressed). */
    void
    condense(FieldVector &f) const;

    /** T^T K T (its own pattern, rows as T's; the followers' rows and columns are for the
     *  caller to replace). Collective. */
    std::unique_ptr<Epetra_CrsMatrix>
    condense(const dealii::TrilinosWrappers::SparseMatrix &K) const;

    /** Zero the owned follower entries of @p r. */
    void
    zero_followers(FieldVector &r) const;

  private:
    dealii::TrilinosWrappers::SparseMatrix transformation; ///< T
    dealii::IndexSet                       followers, all_rigid;
    std::vector<Frame>                     body_frames;
    std::vector<unsigned int>              owned_followers; ///< local indices
    mutable FieldVector                    scratch;
  };
} // namespace flexmbd
