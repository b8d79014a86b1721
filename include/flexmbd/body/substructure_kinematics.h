#pragma once

#include <deal.II/base/index_set.h>
#include <deal.II/base/tensor.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/fe/mapping.h>
#include <deal.II/lac/full_matrix.h>
#include <deal.II/lac/trilinos_sparse_matrix.h>
#include <deal.II/lac/vector.h>

#include <flexmbd/base/field_vector.h>
#include <flexmbd/body/dense_block.h>

#include <array>
#include <memory>
#include <string>
#include <vector>

#include <Epetra_CrsMatrix.h>

namespace flexmbd
{
  using dealii::Tensor;

  /**
   * The substructures of a finite-element model (Body NAME/Model = Substructure; doc/theory.md
   * Sec. 3.2): bodies reduced by Craig–Bampton that move in a floating frame, beside the full
   * nonlinear FE bodies of the same mesh and with the same joints. A material point of a
   * substructure moves to
   *
   *   x(X) = X_0 + u_0 + F (X - X_0 + sum_j Phi_j(X) eta_j),
   *
   * with the frame's origin moved by u_0 and its orientation F, and the flexible modes Phi_j of
   * the reduced model (mean axes or attached frame) with amplitudes eta_j in the frame (each
   * mode scaled to a largest nodal displacement of 1, so that eta_j is a length and its
   * residual a force, of the scale of the nodes' residuals). The
   * frame is carried by natural coordinates, the displacements u_0 .. u_3 of four frame points
   * X_0 and X_0 + L e_k (k = x, y, z): F = I + sum_k (u_k - u_0) (x) e_k / L. They are additive,
   * so every implicit scheme advances them as it does displacements, through any large
   * rotation; what keeps F a rotation is a stiff penalty on its Green–Lagrange strain (the
   * body's material stiffened by Rigid stiffness factor), as for a rigid body.
   *
   * The body's 12 + n generalized coordinates z = (u_0 .. u_3, eta) live in 12 + n of its own
   * DoFs, the carriers; its other DoFs follow (held like prescribed ones). What the kinematics
   * keeps exactly:
   *  - the inertia: the kinetic energy 1/2 int rho |x'|^2 over the body's own FE mass, written
   *    with the Gram matrix G of the scalar fields 1, X - X_0 and the modes' components, so the
   *    mass z'^T M(z) z' (M depends on F and eta) and the Coriolis forces of the modes' motion
   *    in the turning frame, 2 F' Phi eta', are those of the mesh;
   *  - the elastic energy of the modes, 1/2 sum_j lambda_j eta_j^2 (linear in the frame: the
   *    thesis' corotated reduced stiffness), and their modal damping;
   *  - the joints and loads: they act on the body's nodes, whose motion x(X) is expanded from
   *    z, and their nodal forces f are condensed by J^T f, J = dx/dz.
   * Not kept: the geometric stiffening of the modes by their own loads, and the dependence of
   * the mass on z in the tangent (the residual has it).
   */
  class SubstructureKinematics
  {
  public:
    /** One substructure: what its reduced model gives on this mesh. */
    struct Body
    {
      dealii::types::material_id          id;
      std::string                         name;
      Tensor<1, 3>                        origin;      ///< X_0, the frame's origin
      std::vector<dealii::Vector<double>> modes;       ///< Phi_j over all DoFs of the mesh
      std::vector<double>                 eigenvalues; ///< lambda_j = omega_j^2 (1/s^2)
      std::vector<double>                 damping;     ///< modal damping ratios zeta_j
      double                              volume = 0;  ///< of its mesh
      double                              mu     = 0;  ///< stiffened Lame constants of the
      double                              lambda = 0;  ///< frame's strain penalty
    };

    /**
     * Collect each body's nodes on this rank, its Gram matrix over @p mass (the consistent
     * mass, block-diagonal in the components) and its carriers (the first 12 + n of its DoFs
     * over all ranks). An InputError if a body shares nodes with another one. Collective.
     */
    SubstructureKinematics(const dealii::DoFHandler<3>                  &dofs,
                           const dealii::Mapping<3>                     &mapping,
                           const dealii::IndexSet                       &owned,
                           const std::vector<Body>                      &bodies,
                           const dealii::TrilinosWrappers::SparseMatrix &mass,
                           MPI_Comm                                      communicator);
    ~SubstructureKinematics();

    unsigned int
    n_bodies() const;
    /** Body @p b's carriers: the DoFs that hold its coordinates z. */
    const std::vector<unsigned int> &
    carriers(unsigned int b) const;
    /** Body @p b's material id. */
    dealii::types::material_id
    body_id(unsigned int b) const;
    /** The indices of the bodies that @p dofs (global indices) touch. */
    std::vector<unsigned int>
    bodies_touched(const std::vector<unsigned int> &dofs) const;
    /** Every DoF of the substructures, over all ranks. */
    const dealii::IndexSet &
    substructure_dofs() const;
    /** Whether DoF @p i (any global index) is a substructure's DoF but not a carrier. */
    bool
    is_follower(dealii::types::global_dof_index i) const;
    /** Zero @p f's entries at this rank's followers. */
    void
    zero_followers(FieldVector &f) const;
    /** Zero @p f's entries at this rank's DoFs of the bodies (carriers included). */
    void
    zero_bodies(FieldVector &f) const;

    /** Take the coordinates z and z' from the carriers of @p u and @p v (owned entries; an
     *  empty @p v is at rest). Everything below is at this state. Collective. */
    void
    set_state(const FieldVector &u, const FieldVector &v);

    /** Write the nodes' displacement x(X) - X over the owned DoFs of the bodies (carriers
     *  included: the result is a field of the mesh, no longer a state). */
    void
    expand_displacement(FieldVector &u) const;
    /** The same for the nodes' velocity x' = J z'. */
    void
    expand_velocity(FieldVector &v) const;

    /** The nodes' displacement and velocity (@p v empty: none) at the state of @p u_state and
     *  @p v_state, without taking it (the fields of the outputs); with @p modal also the
     *  displacement in the frame of the modes alone, Phi eta (what their stress is recovered
     *  from). Collective. */
    void
    expand_state(const FieldVector &u_state,
                 const FieldVector &v_state,
                 FieldVector       &u,
                 FieldVector       &v,
                 FieldVector       *modal = nullptr) const;
    /** The body with material id @p id, or -1. */
    int
    find_body(dealii::types::material_id id) const;

    /** Set the carriers of @p v to a rigid motion v_0 + omega x (X - X_c) of the bodies, their
     *  modes at rest (the bodies' other DoFs zero). */
    void
    rigid_velocity(const Tensor<1, 3> &translation,
                   const Tensor<1, 3> &angular_velocity,
                   const Tensor<1, 3> &center,
                   FieldVector        &v) const;

    /** f <- J^T f at the carriers, zero at the bodies' other DoFs (f compressed). With
     *  @p weight != 0, f's nodal forces, times it, join the moments that the tangent's
     *  second derivative of x takes (geometric_blocks). Collective. */
    void
    condense(FieldVector &f, double weight = 0.0);
    /** Forget the moments of condense() (before a new evaluation). */
    void
    clear_moments();

    /** Add the bodies' own forces at the carriers: the frame's strain penalty and the modes'
     *  stiffness to @p internal, with the Coriolis forces; the modal damping (and beta_R of
     *  the modes' stiffness) to @p damping. Returns their strain energy (all ranks). */
    double
    add_forces(FieldVector &internal, FieldVector &damping, double beta_rayleigh) const;

    /** out += M(z) in at the carriers (in's carriers; collective). */
    void
    add_mass_vmult(FieldVector &out, const FieldVector &in) const;

    /** Each body's tangent block over its carriers: c_mass M(z) + c_damping D_modal +
     *  c_material (penalty + Lambda) + c_geometric times the moments' second derivative. */
    std::vector<DenseBlock>
    blocks(double c_mass, double c_damping, double c_material) const;

    /** J^T K J (its own pattern: the rows and columns of the bodies' followers empty, those
     *  of other DoFs as K's; J at set_state()). @p K's rows at the bodies' DoFs must be those
     *  of couplings only (Epetra's products). Collective. */
    std::unique_ptr<Epetra_CrsMatrix>
    condense(const dealii::TrilinosWrappers::SparseMatrix &K) const;

    /** Body @p b's frame points in the reference configuration: X_0, X_0 + L e_x, e_y, e_z
     *  (their displacements are its first 12 coordinates). */
    std::array<Tensor<1, 3>, 4>
    frame_points(unsigned int b) const;
    /** Body @p b's frame orientation F at the state. */
    Tensor<2, 3>
    frame_orientation(unsigned int b) const;

  private:
    struct BodyData;
    std::vector<std::unique_ptr<BodyData>>       body_data;
    dealii::IndexSet                             all_dofs, follower_dofs;
    dealii::IndexSet                             owned;
    std::vector<dealii::types::global_dof_index> owned_followers;
    MPI_Comm                                     communicator;
    /** J over the rows the couplings' tangents have (the identity elsewhere), its pattern
     *  made on the first condense() of a matrix; the rows' values at each call. */
    mutable dealii::TrilinosWrappers::SparseMatrix jacobian;
    /** Per row of jacobian at a substructure: (body, node, component). */
    mutable std::vector<std::array<unsigned int, 3>> jacobian_rows;
  };
} // namespace flexmbd
