#pragma once

#include <deal.II/base/function.h>
#include <deal.II/base/index_set.h>
#include <deal.II/base/partitioner.h>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/fe/fe_system.h>
#include <deal.II/fe/mapping_q1.h>
#include <deal.II/grid/tria.h>
#include <deal.II/lac/trilinos_sparse_matrix.h>
#include <deal.II/lac/vector.h>

#include <flexmbd/base/field_vector.h>
#include <flexmbd/body/cell_assembly.h>
#include <flexmbd/body/constrained_tangent.h>
#include <flexmbd/body/corotated_tangent.h>
#include <flexmbd/body/dead_loads.h>
#include <flexmbd/body/dof_layout.h>
#include <flexmbd/body/homogeneous_strain.h>
#include <flexmbd/body/internal_force_operator.h>
#include <flexmbd/body/rigid_body_kinematics.h>
#include <flexmbd/body/solid_mass.h>
#include <flexmbd/body/stable_increment_estimate.h>
#include <flexmbd/body/substructure_kinematics.h>
#include <flexmbd/joints/attachment.h>
#include <flexmbd/joints/coupling.h>
#include <flexmbd/kinematics/kinematics_kernel.h>
#include <flexmbd/loads/amplitude.h>
#include <flexmbd/materials/material.h>
#include <flexmbd/solvers/linear_solver.h>
#include <flexmbd/solvers/serial_matrix.h>
#include <flexmbd/time_integration/second_order_system.h>

#include <array>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace flexmbd
{
  using dealii::types::boundary_id;
  using dealii::types::material_id;

  /**
   * The flexible bodies of a model as one 3D continuum: FE_Q(k)^3 on the reference
   * triangulation (several disconnected bodies, one material id each), a kinematics kernel
   * (TL, UL or linear), consistent mass, Rayleigh damping, dead loads and prescribed motions
   * on named faces. Implements the SecondOrderSystem an integrator advances.
   *
   * The triangulation is never moved: UL evaluates through an Eulerian mapping of the
   * current displacement (doc/theory.md Sec. 2), so TL and UL runs and the reduced bases all
   * refer to the same reference mesh.
   *
   * Distributed over MPI when the triangulation is (doc/parallel.md): each rank assembles its
   * own cells into Trilinos matrices and FieldVectors whose rows it owns; the couplings
   * (joints, face loads, drivers) are evaluated alike on every rank from ghost copies of
   * their faces' DoFs and add their share to the owned entries.
   *
   * A facade over its parts: DofLayout (DoFs, sparsity, prescribed motions), SolidMass,
   * DeadLoads, CellAssembly (the assembled forces and tangent), ConstrainedTangent (the
   * prescribed rows and columns, the factorization), StableIncrementEstimate, the couplings
   * (Coupling: joints and face loads) and the matrix-free InternalForceOperator.
   */
  class SolidModel : public SecondOrderSystem
  {
  public:
    struct Body
    {
      std::string                     name;
      material_id                     id;
      std::shared_ptr<const Material> material;
      /** Rigid (Body NAME/Model = Rigid): its nodes follow four of them (natural coordinates,
       *  RigidBodyKinematics), its cells' material stiffened by @p rigid_stiffness_factor so
       *  that their homogeneous strain stays negligible. Implicit schemes only. */
      bool   rigid                  = false;
      double rigid_stiffness_factor = 1000.0;
      /** A substructure (Body NAME/Model = Substructure): reduced by Craig–Bampton, moving in
       *  a floating frame (SubstructureKinematics, set_up_substructures()); its cells are not
       *  integrated, its frame's strain penalty is its material stiffened by
       *  @p rigid_stiffness_factor. Implicit schemes only. */
      bool substructure = false;
    };

    struct Damping
    {
      double mass_coefficient      = 0.0; ///< alpha_R (1/s)
      double stiffness_coefficient = 0.0; ///< beta_R (s)
    };

    SolidModel(const dealii::Triangulation<3> &triangulation,
               const std::vector<Body>        &bodies,
               unsigned int                    degree,
               Formulation                     formulation,
               const Damping                  &damping,
               const LinearSolver::Parameters &linear_solver);

    /** An InputError unless the elements' polynomial degree @p degree is 1 or 2. */
    static void
    check_degree(unsigned int degree);
    /** An InputError unless @p linear_solver runs on the ranks of @p communicator. */
    static void
    check_linear_solver(const LinearSolver::Parameters &linear_solver, MPI_Comm communicator);

    /**
     * Prescribe components of u on a face: u_c(X, t) = A(t) g_c(X, t) for every c with
     * @p components[c]; @p value has 3 components (a FunctionParser of x, y, z, t).
     */
    void
    add_prescribed_motion(boundary_id                          face,
                          const std::array<bool, 3>           &components,
                          std::shared_ptr<dealii::Function<3>> value,
                          std::shared_ptr<const Amplitude>     amplitude);

    /** A dead traction (force per reference area) on a face, scaled by A(t). */
    void
    add_traction(boundary_id                      face,
                 const Tensor<1, 3>              &traction,
                 std::shared_ptr<const Amplitude> amplitude);

    /** A dead body force (force per reference volume) on one body, scaled by A(t). */
    void
    add_body_force(material_id                      body,
                   const Tensor<1, 3>              &force_per_volume,
                   std::shared_ptr<const Amplitude> amplitude);

    /** Distribute DoFs, build the sparsity, mass and load vectors. Call once, after the adds
     *  above and before those below (couplings need the DoFs). */
    void
    setup();

    /**
     * Make the bodies of @p bodies (each one marked substructure) move by their reduced modes
     * in their floating frames: after setup() and after the reductions that read the full
     * model's stiffness, before the couplings. The bodies' volume and frame penalty are
     * filled in here. From then on their cells are not integrated. Collective.
     */
    void
    set_up_substructures(std::vector<SubstructureKinematics::Body> bodies);
    /** The substructures' kinematics (null: none). */
    const SubstructureKinematics *
    substructure_kinematics() const
    {
      return substructures.get();
    }
    /**
     * The fields of the mesh at the state (@p u_state, @p v_state) into @p u, @p v (sized as
     * the state; @p v_state empty: no velocity): the state itself, with the substructures'
     * nodes at their motion (a state's substructure entries are their coordinates). What the
     * outputs read. Collective.
     */
    void
    mesh_fields(const FieldVector &u_state,
                const FieldVector &v_state,
                FieldVector       &u,
                FieldVector       &v,
                FieldVector       *stress_field = nullptr) const;
    /**
     * What the stresses of body @p id are evaluated with from the @p stress_field of
     * mesh_fields(): the model's kinematics for an FE body; for a substructure the small
     * strain of its modes' displacement in its frame (modal stress recovery, as the reduced
     * bodies of the Multibody analysis: the modes are linear, and the Green–Lagrange strain of
     * their own local rotations is no stress of theirs), turned to the global axes by
     * orientation().
     */
    const KinematicsKernel &
    stress_kernel(material_id id) const;
    /** The orientation of body @p id's frame at the last state (the identity for FE and rigid
     *  bodies, whose stresses are in the global axes already). */
    Tensor<2, 3>
    orientation(material_id id) const;

    /** An attachment on @p face with axis @p axis (after setup()). */
    std::shared_ptr<Attachment>
    make_attachment(const std::string  &name,
                    boundary_id         face,
                    const Tensor<1, 3> &axis,
                    const Tensor<1, 3> &inplane_direction = Tensor<1, 3>()) const;

    /** A coupling: a joint, a face moment, a driver (after setup(); the sparsity grows to
     *  hold its block, the fields to hold its DoFs as ghosts). The couplings are evaluated in
     *  the order they were added. */
    void
    add_coupling(std::shared_ptr<const Coupling> coupling);

    /** Interpolate a rigid velocity v_0 + omega x (X - X_0) into @p v. */
    void
    interpolate_rigid_velocity(const Tensor<1, 3> &translation,
                               const Tensor<1, 3> &angular_velocity,
                               const Tensor<1, 3> &center,
                               FieldVector        &v) const;

    /** Per DoF: its component, the x DoF of the same node, and the node's reference position
     *  (what fields over the nodes, such as the floating-frame invariants, need). */
    struct NodalLayout
    {
      std::vector<unsigned int>     component, x_dof;
      std::vector<dealii::Point<3>> position;
    };
    NodalLayout
    nodal_layout() const;

    /** 1^T M 1 over the x-components of one body: its mass. */
    double
    mass_of(material_id body) const;

    /**
     * Prepare explicit integration (after the joints and loads): the matrix-free force
     * sweep with @p bulk_viscosity run by @p kernel (automatic: the widest SIMD path this
     * processor has), and each element's own largest frequency for the element-by-element
     * stable increment.
     */
    void
    setup_explicit(const InternalForceOperator::BulkViscosity &bulk_viscosity,
                   ForceKernelPath                             kernel = ForceKernelPath::automatic);
    /** The kernel the explicit sweep runs (after setup_explicit()). */
    ForceKernelPath
    explicit_force_kernel() const;
    /**
     * Evaluate the forces of the implicit schemes' iterations that assemble no tangent
     * (modified Newton with a kept tangent) by the matrix-free sweep of the explicit solver:
     * the same quadrature and the same forces, to round-off, at a fraction of the cost.
     */
    void
    setup_residual_sweep();

    /**
     * Fixed mass scaling (Abaqus' "target time increment"): the lumped mass of every element
     * whose own stable increment 2/omega_e is below @p target_increment is scaled by
     * (target / dt_e)^2, so its increment becomes the target. Returns the added mass.
     */
    double
    scale_mass_to_increment(double target_increment);

    // SecondOrderSystem
    unsigned int
    n_dofs() const override;
    void
    initialize_vector(FieldVector &v) const override;
    void
    set_prescribed_values(double t, FieldVector &u) const override;
    void
    zero_prescribed_entries(FieldVector &r) const override;
    bool
    is_prescribed(unsigned int i) const override;
    void
    mass_vmult(FieldVector &out, const FieldVector &in) const override;
    void
    evaluate(double                     t,
             const FieldVector         &u,
             const FieldVector         &v,
             SystemForces              &forces,
             const TangentCoefficients *coefficients) override;
    void
    solve_tangent(FieldVector &x, const FieldVector &b) override;
    const FieldVector &
    lumped_mass() const override
    {
      return mass_model.lumped();
    }
    void
    evaluate_explicit(double             t,
                      const FieldVector &u,
                      const FieldVector &v,
                      SystemForces      &forces) override;
    FrequencyEstimate
    estimate_frequencies(double t, const FieldVector &u, bool global) override;
    bool
    turn_tangent(const FieldVector &u_tangent, const FieldVector &u) override;
    void
    solve_turned_tangent(FieldVector &z, const FieldVector &r) override;

    /** The MPI communicator of the mesh (MPI_COMM_SELF for a serial one). */
    MPI_Comm
    communicator() const
    {
      return mpi_communicator;
    }
    /** Ghost entries of this rank's fields (DoFs it reads but another rank owns). */
    unsigned int
    n_ghost_dofs() const
    {
      return layout.partitioner()->n_ghost_indices();
    }
    /** @p u with its ghost entries (the DoFs of this rank's cells and of every coupling)
     *  filled in: what the samplers and couplings read. Collective. */
    const FieldVector &
    ghosted(const FieldVector &u) const;
    bool
    has_constant_tangent() const override
    {
      return formulation == Formulation::geometrically_linear;
    }

    const dealii::DoFHandler<3> &
    dof_handler() const
    {
      return layout.dof_handler();
    }
    const dealii::Mapping<3> &
    reference_mapping() const
    {
      return mapping;
    }
    const KinematicsKernel &
    kernel() const
    {
      return *kinematics;
    }
    /** The material of body @p id as given (a rigid body's cells use it stiffened). */
    const Material &
    material(material_id id) const;
    /** Whether body @p id is rigid. */
    bool
    is_rigid(material_id id) const;
    /** Whether body @p id is a substructure. */
    bool
    is_substructure(material_id id) const;
    /** The rigid bodies' kinematics (null: none), after setup(). */
    const RigidBodyKinematics *
    rigid_body_kinematics() const
    {
      return rigid_bodies.get();
    }
    const std::vector<Body> &
    bodies() const
    {
      return body_list;
    }
    unsigned int
    degree() const
    {
      return fe.degree;
    }
    Formulation
    kinematic_formulation() const
    {
      return formulation;
    }
    /** The consistent mass matrix, over all DoFs (rows distributed). */
    const dealii::TrilinosWrappers::SparseMatrix &
    mass() const
    {
      return mass_model.consistent();
    }
    /** A deal.II copy of the mass matrix, for the serial reductions (one rank only; made on
     *  the first call). */
    const dealii::SparseMatrix<double> &
    serial_mass() const;
    /** Which DoFs are prescribed (Dirichlet), over all DoFs: one rank only (the reductions). */
    std::vector<bool>
    prescribed_dofs() const;
    /** true for every DoF that does not belong to @p body (the bodies are disconnected). */
    std::vector<bool>
    dofs_outside(material_id body) const;
    /** The tangent of the last evaluate() that assembled one, over all DoFs. */
    const dealii::TrilinosWrappers::SparseMatrix &
    last_tangent() const
    {
      return system_tangent.matrix();
    }
    const LinearSolver &
    linear_solver() const
    {
      return system_tangent.linear_solver();
    }
    /** Seconds spent assembling and factorizing/solving, since setup. */
    double assembly_seconds = 0.0;
    double solver_seconds   = 0.0;

  private:
    /** The body of material id @p id (null: none). */
    const Body *
    body_of(material_id id) const;
    /** The rigid bodies' kinematics, after the DoFs are numbered. */
    void
    set_up_rigid_bodies();
    /** The rigid bodies' mass and strain stiffness on their masters, after the mass. */
    void
    set_up_rigid_mass_and_stiffness();
    /** Their tangent blocks at @p u: c_mass T^T M T plus the strain's, weighted like the
     *  cells' tangent. */
    std::vector<DenseBlock>
    rigid_body_blocks(const FieldVector                  &u,
                      double                              c_mass,
                      const CellAssembly::TangentWeights &weights) const;
    /** @p field with the rigid bodies' followers filled in (T u_hat, in @p scratch) and the
     *  substructures' nodes at their motion (their displacement, or with @p velocity their
     *  velocity, at the last SubstructureKinematics::set_state()), or @p field itself
     *  without condensed bodies (or for an empty field). */
    const FieldVector &
    expanded(const FieldVector &field, FieldVector &scratch, bool velocity = false) const;
    /** The forces moved from the condensed bodies' followers to their coordinates (T^T f);
     *  with @p geometric_weight the substructures keep their moments for the tangent. */
    void
    condense_forces(SystemForces &forces, double geometric_weight) const;
    /** Of the couplings flagged in @p flags, a matrix over their DoFs (empty if none). */
    void
    reinit_coupling_matrix(const std::vector<bool>                &flags,
                           dealii::TrilinosWrappers::SparseMatrix &matrix) const;

    /** forces.damping += alpha_R M v (nothing without alpha_R or a velocity). */
    void
    add_mass_damping(const FieldVector &v, SystemForces &forces) const;
    /** Add the dead loads and the couplings' forces at (t, u) (@p u with its ghosts); with
     *  @p tangent_factor != 0 the couplings' tangents too, times that factor. */
    void
    add_loads_and_couplings(double             t,
                            const FieldVector &u,
                            SystemForces      &forces,
                            double             tangent_factor);
    /** The sparsity of the cells and couplings: the mass and tangent matrices sized for it,
     *  the mass assembled, the ghosted scratch on the current partitioner. */
    void
    build_matrices();
    /** The ghosted copy of @p v_owned for the cells (an empty one stays empty). */
    const FieldVector &
    ghosted_velocity(const FieldVector &v_owned) const;

    const dealii::Triangulation<3>              &triangulation;
    std::vector<Body>                            body_list;
    std::map<material_id, const Material *>      materials;
    Formulation                                  formulation;
    std::unique_ptr<KinematicsKernel>            kinematics;
    std::unique_ptr<KinematicsKernel>            small_strain; ///< substructures' stresses
    Damping                                      damping;
    dealii::FESystem<3>                          fe;
    dealii::MappingQ1<3>                         mapping;
    dealii::QGauss<3>                            quadrature;
    dealii::QGauss<2>                            face_quadrature;
    MPI_Comm                                     mpi_communicator;
    DofLayout                                    layout;
    SolidMass                                    mass_model;
    DeadLoads                                    dead_loads;
    CellAssembly                                 cells;
    ConstrainedTangent                           system_tangent;
    StableIncrementEstimate                      stable_increment;
    std::vector<std::shared_ptr<const Coupling>> couplings;
    mutable FieldVector                          ghost_u, ghost_v; ///< ghosted copies (scratch)
    std::unique_ptr<InternalForceOperator>       explicit_forces;
    /** The implicit schemes' residual-only evaluations (no bulk viscosity), when enabled. */
    std::unique_ptr<InternalForceOperator> residual_forces;
    FieldVector                            no_bulk_viscosity, zero_velocity; ///< scratch
    /** The tangent turned with the bodies, made on the first turn_tangent() (the couplings
     *  are all there then). */
    std::unique_ptr<CorotatedTangent> corotated_tangent;
    /** The rigid bodies' nodes (null without rigid bodies) and the stiffened materials of
     *  their cells. */
    std::unique_ptr<RigidBodyKinematics>         rigid_bodies;
    std::vector<std::shared_ptr<const Material>> stiffened_materials;
    std::vector<dealii::FullMatrix<double>>      rigid_mass;    ///< T^T M T on each one's masters
    std::vector<HomogeneousStrain>               rigid_strain;  ///< each one's strain stiffness
    std::vector<bool>                            on_rigid_body; ///< per coupling: on a rigid face?
    /** The tangents of the couplings on rigid bodies (over their DoFs), and condensed. */
    dealii::TrilinosWrappers::SparseMatrix rigid_coupling_tangent;
    std::unique_ptr<Epetra_CrsMatrix>      condensed_coupling_tangent;
    mutable FieldVector expanded_u, expanded_v, expanded_mass_argument; ///< T u_hat (scratch)
    /** The substructures (null: none), the couplings on their faces (flags), their tangents
     *  (over their DoFs) and condensed (J^T H J). */
    std::unique_ptr<SubstructureKinematics> substructures;
    std::vector<bool>                       on_substructure;
    dealii::TrilinosWrappers::SparseMatrix  substructure_coupling_tangent;
    std::unique_ptr<Epetra_CrsMatrix>       condensed_substructure_couplings;
  };
} // namespace flexmbd
