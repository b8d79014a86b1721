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
#include <flexmbd/body/internal_force_operator.h>
#include <flexmbd/joints/revolute_joint.h>
#include <flexmbd/kinematics/kinematics_kernel.h>
#include <flexmbd/loads/amplitude.h>
#include <flexmbd/loads/face_moment.h>
#include <flexmbd/loads/rotation_driver.h>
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
   */
  class SolidModel : public SecondOrderSystem
  {
  public:
    struct Body
    {
      std::string                     name;
      material_id                     id;
      std::shared_ptr<const Material> material;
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
     *  above and before those below (joints and face loads need the DoFs). */
    void
    setup();

    /** An attachment on @p face with axis @p axis (after setup()). */
    std::shared_ptr<Attachment>
    make_attachment(const std::string  &name,
                    boundary_id         face,
                    const Tensor<1, 3> &axis,
                    const Tensor<1, 3> &inplane_direction = Tensor<1, 3>()) const;

    /** A joint or a face moment (after setup(); the sparsity grows to hold their couplings). */
    void
    add_joint(std::shared_ptr<const RevoluteJoint> joint);
    void
    add_face_moment(std::shared_ptr<const FaceMoment> moment);
    void
    add_rotation_driver(std::shared_ptr<const RotationDriver> driver);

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
     * sweep with @p bulk_viscosity, and each element's own largest frequency for the
     * element-by-element stable increment.
     */
    void
    setup_explicit(const InternalForceOperator::BulkViscosity &bulk_viscosity);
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
             const TangentCoefficients *tangent) override;
    void
    solve_tangent(FieldVector &x, const FieldVector &b) override;
    const FieldVector &
    lumped_mass() const override
    {
      return lumped;
    }
    void
    evaluate_explicit(double             t,
                      const FieldVector &u,
                      const FieldVector &v,
                      SystemForces      &forces) override;
    FrequencyEstimate
    estimate_frequencies(double t, const FieldVector &u, bool global) override;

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
      return partitioner->n_ghost_indices();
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
      return dofs;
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
    const Material &
    material(material_id id) const;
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
      return mass_matrix;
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
    /** Whether any joint is enforced by Nitsche's method. */
    bool
    has_nitsche_joints() const;
    /** The tangent of the last evaluate() that assembled one, over all DoFs. */
    const dealii::TrilinosWrappers::SparseMatrix &
    last_tangent() const
    {
      return tangent_matrix;
    }
    const LinearSolver &
    linear_solver() const
    {
      return solver;
    }
    /** Seconds spent assembling and factorizing/solving, since setup. */
    double assembly_seconds = 0.0;
    double solver_seconds   = 0.0;

  private:
    struct PrescribedMotion
    {
      std::vector<unsigned int>            dofs; ///< owned by this rank
      std::vector<unsigned int>            components;
      std::vector<dealii::Point<3>>        points;
      std::shared_ptr<dealii::Function<3>> value;
      std::shared_ptr<const Amplitude>     amplitude;
      boundary_id                          face;
      std::array<bool, 3>                  mask;
    };
    struct DeadLoad
    {
      FieldVector                      unit_vector; ///< the load at A = 1
      std::shared_ptr<const Amplitude> amplitude;
    };
    struct PendingLoad
    {
      bool                             is_traction;
      unsigned int                     id;
      Tensor<1, 3>                     vector;
      std::shared_ptr<const Amplitude> amplitude;
    };

    void
    assemble_mass();
    /** Add the dead loads, joints, face moments and drivers at (t, u); with
     *  @p tangent_factor != 0 their tangents too, times that factor. */
    /** forces.damping += alpha_R M v (nothing without alpha_R or a velocity). */
    void
    add_mass_damping(const FieldVector &v, SystemForces &forces) const;
    /** @p u must have its ghosts (ghosted()). */
    void
    add_loads_and_couplings(double             t,
                            const FieldVector &u,
                            SystemForces      &forces,
                            double             tangent_factor);
    /** Largest eigenvalue of M_L^-1 A over the free DoFs (A symmetric), by 40 Lanczos
     *  steps. */
    double
    largest_eigenvalue(const std::function<void(FieldVector &, const FieldVector &)> &A) const;
    void
    assemble_loads();

    const dealii::Triangulation<3>         &triangulation;
    std::vector<Body>                       body_list;
    std::map<material_id, const Material *> materials;
    Formulation                             formulation;
    std::unique_ptr<KinematicsKernel>       kinematics;
    Damping                                 damping;
    dealii::FESystem<3>                     fe;
    dealii::MappingQ1<3>                    mapping;
    dealii::QGauss<3>                       quadrature;
    dealii::QGauss<2>                       face_quadrature;
    dealii::DoFHandler<3>                   dofs;
    MPI_Comm                                mpi_communicator;
    dealii::IndexSet                        owned_dofs, relevant_dofs; ///< relevant: of own cells
    /** Owned DoFs with the ghosts every field needs: relevant DoFs and coupling DoFs. */
    std::shared_ptr<const dealii::Utilities::MPI::Partitioner> partitioner;
    /** Per local index (owned, then ghosts) of the partitioner: prescribed? */
    std::vector<bool>                      prescribed;
    std::vector<unsigned int>              prescribed_owned;   ///< local indices, owned ones
    dealii::TrilinosWrappers::SparseMatrix mass_matrix;        ///< consistent mass
    dealii::TrilinosWrappers::SparseMatrix tangent_matrix;     ///< c_M M + c_C C + c_K K
    dealii::TrilinosWrappers::SparseMatrix constrained_matrix; ///< the same, prescribed rows/
                                                               ///< columns by the identity
    mutable FieldVector                   ghost_u, ghost_v;    ///< ghosted copies (scratch)
    mutable std::unique_ptr<SerialMatrix> mass_copy;           ///< serial_mass()
    LinearSolver                          solver;
    bool                                  tangent_assembled  = false;
    bool                                  tangent_factorized = false;
    TangentCoefficients                   factorized_coefficients;
    std::vector<PrescribedMotion>         motions;
    std::vector<PendingLoad>              pending_loads;
    std::vector<DeadLoad>                 loads;
    std::vector<std::shared_ptr<const RevoluteJoint>>  joints;
    std::vector<std::shared_ptr<const FaceMoment>>     face_moments;
    std::vector<std::shared_ptr<const RotationDriver>> drivers;
    std::vector<std::vector<unsigned int>>             coupled_dofs; ///< extra sparsity blocks
    FieldVector current_displacement; ///< for the Eulerian mapping (UL)
    FieldVector lumped;               ///< HRZ lumped mass (theory Eq. 25), mass scaling in
    std::vector<dealii::Vector<double>>    cell_lumped;            ///< per (local) cell, unscaled
    std::vector<double>                    cell_frequency_squared; ///< omega_e^2, unscaled
    std::vector<double>                    cell_mass_scale;        ///< mass-scaling factors
    std::unique_ptr<InternalForceOperator> explicit_forces;
    /** The implicit schemes' residual-only evaluations (no bulk viscosity), when enabled. */
    std::unique_ptr<InternalForceOperator> residual_forces;
    FieldVector                            no_bulk_viscosity, zero_velocity; ///< scratch
    /** Rebuild the lumped vector from the cells' lumped masses and scale factors. */
    void
    assemble_lumped_mass();

    void
    build_sparsity();
    /** The partitioner with the current couplings' DoFs as ghosts, and the prescribed flags
     *  over its ghosts. */
    void
    build_partitioner();
    /** Add a dense block over @p coupled to the sparsity (joints, face loads). */
    void
    add_coupling(const std::vector<unsigned int> &coupled);
  };
} // namespace flexmbd
