#pragma once

#include <deal.II/base/tensor.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/fe/mapping.h>

#include <flexmbd/base/field_vector.h>

#include <array>
#include <map>
#include <vector>

namespace flexmbd
{
  using dealii::Tensor;

  /**
   * The rigid rotation of each body that best fits the motion of its nodes (doc/theory.md,
   * Sec. 4.4): the orthogonal factor R_b of the polar decomposition of
   *
   *   H_b = sum_i (X_i + u_i) (X_i - Xbar_b)^T,     Xbar_b the mean of the body's nodes,
   *
   * which is the rotation of the least-squares fit of a rigid motion to the nodes (Kabsch's
   * problem). It turns the body's nodal vectors (three components at one node) with it, which
   * is what a tangent formed at another rotation of the body needs: the stiffness of a
   * rigidly turned body is Q K Q^T with Q = R_b R_b,0^T at each node, and its consistent mass,
   * the same at every component, is unchanged.
   *
   * A body is a material id of the mesh; every node belongs to one (the bodies are separate
   * meshes joined by couplings). Each rank turns the nodes it owns; the fits are summed over
   * the ranks.
   */
  class BodyRotations
  {
  public:
    /** The nodes of @p dofs (a three-component FE), their reference positions by @p mapping,
     *  and their bodies. Collective. */
    BodyRotations(const dealii::DoFHandler<3> &dofs, const dealii::Mapping<3> &mapping);

    /** R_b of every body at displacement @p u (owned entries), in the order of the bodies'
     *  material ids. Collective. */
    std::vector<Tensor<2, 3>>
    rotations(const FieldVector &u) const;

    /** w_i <- Q_b w_i (Q_b^T with @p transpose) at every owned node i of body b. */
    void
    turn(const std::vector<Tensor<2, 3>> &Q, FieldVector &w, bool transpose) const;

    unsigned int
    n_bodies() const
    {
      return mean_position.size();
    }
    /** The index of the body of material id @p id in rotations(). */
    unsigned int
    body_of(dealii::types::material_id id) const
    {
      return body_index.at(id);
    }

  private:
    struct Node
    {
      std::array<unsigned int, 3> local; ///< local indices of its x, y, z DoFs
      unsigned int                body;  ///< index into mean_position
      Tensor<1, 3>                X;     ///< reference position
    };
    std::map<dealii::types::material_id, unsigned int> body_index;
    std::vector<Node>                                  nodes;
    std::vector<Tensor<1, 3>>                          mean_position;
    MPI_Comm                                           communicator;
  };

  /** The orthogonal factor of the polar decomposition of @p H (det H > 0), by Newton's
   *  iteration R <- (R + R^-T)/2, scaled (Higham): quadratic convergence to round-off. */
  Tensor<2, 3>
  orthogonal_factor(const Tensor<2, 3> &H);
} // namespace flexmbd
