#pragma once

#include <deal.II/base/parameter_handler.h>

#include <flexmbd/app/analysis.h>
#include <flexmbd/app/finite_element_model.h>
#include <flexmbd/app/model_input.h>
#include <flexmbd/app/parameters/output_parameters.h>
#include <flexmbd/app/parameters/reduction_parameters.h>
#include <flexmbd/app/parameters/time_integration_parameters.h>
#include <flexmbd/app/restart.h>
#include <flexmbd/joints/attachment.h>
#include <flexmbd/multibody/multibody_bdf.h>
#include <flexmbd/multibody/multibody_state.h>
#include <flexmbd/multibody/multibody_system.h>
#include <flexmbd/postprocessing/multibody_history_source.h>
#include <flexmbd/postprocessing/run_info.h>
#include <flexmbd/rom/reduced_model.h>
#include <flexmbd/time_integration/time_loop.h>

#include <map>
#include <memory>
#include <ostream>
#include <string>
#include <vector>

namespace flexmbd
{
  /**
   * `Analysis = Multibody`: the .prm's model as a multibody system of rigid and reduced
   * (floating-frame Craig–Bampton) bodies with the joints as constraints, integrated by HHT
   * (on the shared TimeLoop) or by SUNDIALS IDA's BDF (doc/theory.md Sec. 10). Same mesh,
   * bodies, joints, moment loads, probes and stations as the FE model; the same history.csv.
   */
  class MultibodyAnalysis : public Analysis
  {
  public:
    /** Subsection Multibody. */
    static void
    declare_parameters(dealii::ParameterHandler &prm);

    MultibodyAnalysis(const ModelInput &input, std::ostream &out);

    void
    print_summary(std::ostream &out) const override;

    void
    run(const RunOptions &options) override;

  private:
    /** A face the multibody model attaches to, with the entry that first named it. */
    struct FaceUse
    {
      std::string                 face;
      std::shared_ptr<Attachment> attachment;
      std::string                 context;
    };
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
    /** The bodies (reducing those without a file), joints and moments of the system. */
    void
    build_system(const std::string &directory);
    void
    add_rigid_body(const std::string &name);
    void
    add_reduced_body(const BodyParameters &body, const std::string &directory);
    /** Locate the probes and stations on the mesh and check the chords (before the run). */
    void
    check_outputs() const;
    /** Probes and stations recovered from frames and modes. */
    std::unique_ptr<MultibodyHistorySource>
    build_history_source() const;
    /** The initial state: rigid velocity field v + w x (X - center), at rest modally. */
    MultibodyState
    initial_state() const;
    /** HHT on the TimeLoop or IDA; @p write_output at the output times. */
    void
    integrate(MultibodyState                &state,
              RunInfo                       &info,
              const std::function<void()>   &write_output,
              const TimeLoop::Checkpointing &checkpointing,
              const Checkpoint              *restart_from);
    /** What a checkpoint of this model must match. */
    restart::Identity
    identity() const;

    const ModelInput         &input;
    std::ostream             &out;
    FiniteElementModel        model;
    TimeIntegrationParameters time;
    ReductionParameters       reduction; ///< shift and modal damping of the bodies reduced here
    double                    redundancy_tolerance = 1e-9; ///< Multibody/Redundancy tolerance
    double                    hht_tolerance        = 1e-9; ///< Multibody/Newton tolerance
    unsigned int              hht_max_iterations   = 10;   ///< Multibody/Maximum iterations
    MultibodyBDF::Parameters  bdf_parameters;              ///< subsection Multibody
    const OutputParameters   &output;                      ///< the FE model's
    bool                      bdf;
    std::map<std::string, std::vector<FaceUse>>          uses;
    std::vector<JointInput>                              joint_inputs;
    std::vector<MomentInput>                             moment_inputs;
    std::map<std::string, std::unique_ptr<ReducedModel>> files; ///< read from the .prm's files
    MultibodySystem                                      system;
    std::map<std::string, unsigned int>                  index_of;
    std::vector<std::vector<Vector<double>>>             mode_fields; ///< per body, flexible
    std::vector<const ReducedModel *>                    reduced_of;
    std::vector<std::unique_ptr<ReducedModel>>           reduced_models;
    std::ostringstream                                   body_summary;
    double                                               reduction_seconds = 0.0;
  };
} // namespace flexmbd
