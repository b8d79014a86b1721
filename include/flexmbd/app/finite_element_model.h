#pragma once

#include <deal.II/base/mpi.h>
#include <deal.II/grid/tria.h>

#include <flexmbd/app/model_components.h>
#include <flexmbd/app/model_input.h>
#include <flexmbd/app/parameters/discretization_parameters.h>
#include <flexmbd/app/parameters/initial_conditions_parameters.h>
#include <flexmbd/app/parameters/linear_solver_parameters.h>
#include <flexmbd/app/parameters/mesh_parameters.h>
#include <flexmbd/app/parameters/output_parameters.h>
#include <flexmbd/body/solid_model.h>
#include <flexmbd/joints/revolute_joint.h>
#include <flexmbd/loads/amplitude.h>
#include <flexmbd/loads/rotation_driver.h>
#include <flexmbd/mesh/physical_names.h>
#include <flexmbd/time_integration/integration_state.h>

#include <map>
#include <memory>
#include <ostream>
#include <string>
#include <vector>

namespace flexmbd
{
  /**
   * The FE model a .prm describes, which every analysis starts from: the mesh (gmsh when
   * needed) with its physical names, the amplitudes, the bodies with their materials, the
   * prescribed motions and dead loads. The couplings that only the FE analyses use — penalty
   * or Nitsche joints, motion drivers, follower moments on faces — are added on request
   * (add_couplings()), so a multibody analysis never builds them. Every name is checked
   * against the mesh here, before any output is written.
   */
  class FiniteElementModel
  {
  public:
    FiniteElementModel(const ModelInput &input);

    /** Joints (penalty or Nitsche), their motion drivers and the moment loads on faces. */
    void
    add_couplings();

    /** The mesh, elements, DoFs and bodies (with @p joint_kind describing the joints). */
    void
    print_summary(std::ostream &out) const;

    /** K of the model linearized at t = 0, over all DoFs, with or without the couplings: a
     *  serial copy, for the reductions (one rank). Formed on the first call and kept for the
     *  next ones that ask for the same (every reduced body of a multibody model). */
    const dealii::SparseMatrix<double> &
    reference_stiffness(bool with_couplings);

    /** The initial state of the .prm's Initial conditions (u = 0). */
    IntegrationState
    initial_state() const;

    /** The amplitude @p name (empty: 1); @p context names the entry for the message. */
    std::shared_ptr<const Amplitude>
    amplitude(const std::string &name, const std::string &context) const;

    /** The reference point (centroid) of the attachment face @p face, as joints and drivers on
     *  it define it; @p context names the entry for the message. */
    dealii::Point<3>
    face_reference_point(const std::string &face, const std::string &context) const;

    /** The physical group @p face (dimension 2) of the mesh; @p context names the entry. */
    unsigned int
    face_tag(const std::string &face, const std::string &context) const
    {
      return names->tag(face, 2, context);
    }

    const ModelInput &
    input() const
    {
      return prm;
    }
    SolidModel &
    solid()
    {
      return *solid_model;
    }
    const SolidModel &
    solid() const
    {
      return *solid_model;
    }
    /** The mesh: the serial triangulation on one rank, this rank's part of a
     *  parallel::fullydistributed::Triangulation on several (MeshPartition). */
    const dealii::Triangulation<3> &
    triangulation() const
    {
      return *mesh;
    }
    /** The ranks the model is distributed over. */
    MPI_Comm
    mpi_communicator() const
    {
      return communicator;
    }
    const std::string &
    mesh_file() const
    {
      return msh_file;
    }
    /** Body names and their material ids, in the order of Bodies. */
    const std::vector<std::pair<std::string, material_id>> &
    body_ids() const
    {
      return bodies;
    }
    material_id
    body_id(const std::string &name) const;
    /** The name of the body with material id @p id. */
    const std::string &
    body_name(material_id id) const;
    /** The name of the rigid body (Model = Rigid; with @p substructure the substructure,
     *  Model = Substructure) that has boundary face @p face; empty if none. Collective. */
    std::string
    rigid_body_with_face(unsigned int face, bool substructure = false) const;
    const std::vector<std::shared_ptr<const RevoluteJoint>> &
    joints() const
    {
      return fe_joints;
    }
    const std::vector<std::shared_ptr<const RotationDriver>> &
    drivers() const
    {
      return fe_drivers;
    }
    /** Whether any joint is enforced by Nitsche's method (after add_couplings()). */
    bool
    has_nitsche_joints() const;
    /** Create the output folder and write the effective parameters (parameters.prm) into it,
     *  at the start of every analysis' run; returns the folder. */
    const std::string &
    open_output_directory() const;

    /** The output folder and the output cadence (Output directory, subsection Output). */
    const OutputParameters &
    output_parameters() const
    {
      return output;
    }
    /** The named parts of the .prm (bodies, amplitudes, loads, probes, ...), as parsed. */
    const ModelComponents &
    components() const
    {
      return parts;
    }
    const DiscretizationParameters &
    discretization_parameters() const
    {
      return discretization;
    }
    const LinearSolverParameters &
    linear_solver_parameters() const
    {
      return linear_solver;
    }
    const InitialConditionParameters &
    initial_condition_parameters() const
    {
      return initial_conditions;
    }
    /** Whether the joints are constraints of a multibody model (for the summary). */
    bool joints_are_constraints = false;

  private:
    void
    build_mesh();
    void
    build_amplitudes();
    void
    build_bodies();
    void
    build_prescribed_motions_and_loads();
    void
    add_joint(const JointParameters &joint);
    void
    add_face_moment(const LoadParameters &load);

    const ModelInput                                       &prm;
    MPI_Comm                                                communicator = MPI_COMM_WORLD;
    MeshParameters                                          mesh_parameters;
    DiscretizationParameters                                discretization;
    LinearSolverParameters                                  linear_solver;
    InitialConditionParameters                              initial_conditions;
    ModelComponents                                         parts;
    OutputParameters                                        output;
    std::string                                             msh_file;
    std::unique_ptr<dealii::Triangulation<3>>               mesh;
    std::unique_ptr<PhysicalNames>                          names;
    std::map<std::string, std::shared_ptr<const Amplitude>> amplitudes;
    std::vector<std::pair<std::string, material_id>>        bodies;
    std::unique_ptr<SolidModel>                             solid_model;
    std::unique_ptr<SerialMatrix>                           stiffness_copy;
    bool stiffness_copy_with_couplings = false; ///< what stiffness_copy holds
    std::vector<std::shared_ptr<const RevoluteJoint>>  fe_joints;
    std::vector<std::shared_ptr<const RotationDriver>> fe_drivers;
    /** Faces claimed by joints, with the joint and its axis (a face may serve several joints
     *  only if they agree on the axis). */
    std::map<unsigned int, std::pair<std::string, Tensor<1, 3>>> joint_faces;
  };
} // namespace flexmbd
