#pragma once

#include <flexmbd/app/finite_element_model.h>
#include <flexmbd/app/model_input.h>
#include <flexmbd/app/multibody_fields.h>
#include <flexmbd/app/parameters/reduction_parameters.h>
#include <flexmbd/app/reduced_body_source.h>
#include <flexmbd/joints/attachment.h>
#include <flexmbd/multibody/multibody_state.h>
#include <flexmbd/multibody/multibody_system.h>
#include <flexmbd/postprocessing/model_history.h>
#include <flexmbd/postprocessing/multibody_history_source.h>
#include <flexmbd/rom/reduced_model.h>

#include <map>
#include <memory>
#include <ostream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace flexmbd
{
  /**
   * The .prm's model as a multibody system (doc/theory.md Sec. 10), as FiniteElementModel is
   * for the FE analyses: from the same mesh, bodies, joints, moment loads, probes and stations,
   * the rigid bodies (mass and inertia from the mesh) and the reduced floating-frame bodies
   * (from their reduced-model files, or reduced here by Craig–Bampton), the revolute joints as
   * constraints with their drivers, the moments on interface faces, and what the outputs
   * need: the history source (probes and stations recovered from frames and modes), the
   * fields for the VTU frames and the initial state. The constructor reads and checks the
   * input (reduced-model files against the mesh included); build() makes the system.
   */
  class MultibodyModel
  {
  public:
    /** Read and check the model of @p input; notes (entries not used) go to @p out. */
    MultibodyModel(const ModelInput &input, std::ostream &out);

    /** The mesh, bodies and components the multibody model is made from. */
    const FiniteElementModel &
    finite_element_model() const
    {
      return model;
    }

    /**
     * The bodies (reducing those without a file, their files written to @p directory), the
     * joints and moments, and the system set up (redundant joint equations dropped); prints
     * the model's summary. Once, before any of the accessors below.
     */
    void
    build(const std::string &directory);

    const MultibodySystem &
    system() const
    {
      return multibody;
    }

    /** The history.csv columns: probes, chords, joints and drivers, stations. */
    HistoryLayout
    history_layout() const;

    /** Probes and stations recovered from frames and modes. */
    std::unique_ptr<MultibodyHistorySource>
    history_source() const;

    /** The FE displacement and velocity fields of a state, for VTU frames (refers to this). */
    MultibodyFields
    fields() const;

    /** The initial state: rigid velocity field v + w x (X - center), at rest modally. */
    MultibodyState
    initial_state() const;

    /** What a checkpoint of this system must match: modes per body, velocities, constraints. */
    std::vector<std::pair<std::string, std::string>>
    identity() const;

    /** Wall seconds spent reducing bodies in build(). */
    double
    reduction_seconds() const
    {
      return seconds_reducing;
    }

  private:
    using FaceUse = InterfaceUse;
    struct JointInput
    {
      std::string                      name, face_a, face_b, body_a, body_b;
      Tensor<1, 3>                     axis;
      double                           driven_rotation = 0.0;
      std::shared_ptr<const Amplitude> driver; ///< null: no motion driver
    };
    struct MomentInput
    {
      std::string                      name, face, body;
      Tensor<1, 3>                     moment;
      std::shared_ptr<const Amplitude> amplitude;
    };

    /** Refuse what the multibody model cannot represent. */
    void
    check_supported() const;
    /** Joints and moment loads from the .prm, and the faces they attach the bodies by. */
    void
    read_joints_and_moments();
    /** The body of @p face, registering the face as one its body is attached by. */
    std::string
    use_face(const std::string &face, const Tensor<1, 3> &axis, const std::string &context);
    /** Reduced-model files named in the .prm, read and checked against this mesh. */
    void
    read_reduced_models();
    /** Locate the probes and stations on the mesh and check the chords (before the run). */
    void
    check_outputs() const;
    void
    add_rigid_body(const std::string &name);
    void
    add_reduced_body(const BodyParameters &body, const std::string &directory);
    /** The body's reduced model: from its file, or reduced now (and saved to @p directory). */
    std::unique_ptr<ReducedModel>
    reduced_model(const BodyParameters &body, const std::string &directory);
    /** The revolute joints and the moments between the bodies added. */
    void
    add_joints_and_moments();
    /** The system's size and bodies, to the screen. */
    void
    print_system() const;

    const ModelInput   &input;
    std::ostream       &out;
    FiniteElementModel  model;
    ReductionParameters reduction; ///< shift and modal damping of the bodies reduced here
    double              redundancy_tolerance = 1e-9; ///< Multibody/Redundancy tolerance
    std::map<std::string, std::vector<FaceUse>>          uses;
    std::vector<JointInput>                              joint_inputs;
    std::vector<MomentInput>                             moment_inputs;
    std::map<std::string, std::unique_ptr<ReducedModel>> files; ///< read from the .prm's files
    MultibodySystem                                      multibody;
    std::map<std::string, unsigned int>                  index_of;
    std::vector<std::vector<Vector<double>>>             mode_fields; ///< per body, flexible
    std::vector<const ReducedModel *>                    reduced_of;
    std::vector<std::unique_ptr<ReducedModel>>           reduced_models;
    std::ostringstream                                   body_summary;
    double                                               seconds_reducing = 0.0;
  };
} // namespace flexmbd
