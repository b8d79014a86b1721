#pragma once

#include <deal.II/grid/tria.h>

#include <flexmbd/app/model_input.h>
#include <flexmbd/app/model_output.h>
#include <flexmbd/body/solid_model.h>
#include <flexmbd/loads/amplitude.h>
#include <flexmbd/mesh/physical_names.h>
#include <flexmbd/rom/craig_bampton.h>
#include <flexmbd/rom/reduced_model.h>
#include <flexmbd/time_integration/implicit_integrator.h>

#include <chrono>
#include <map>
#include <memory>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

namespace flexmbd
{
  /**
   * One run of a model from its .prm: mesh (gmsh when needed), bodies and materials, loads
   * and prescribed motions by name, the integrator, and the outputs of design.md Sec. 6.
   * Every name the .prm uses is checked against the mesh and the other sections before any
   * output is written.
   */
  class Simulation
  {
  public:
    Simulation(const ModelInput &input, std::ostream &out);

    /** Parse, mesh, check and count DoFs; print the summary (--dry-run). */
    void
    print_summary() const;

    /** Integrate to the end time, writing the outputs. */
    void
    run();

    const SolidModel &
    model() const
    {
      return *solid;
    }

  private:
    /** What a run reports in run_info.json and its last line. */
    struct RunRecord
    {
      std::string                                 integrator;
      unsigned int                                increments = 0;
      EnergyAccount                               energies; ///< of the last accepted state
      double                                      output_seconds = 0.0;
      std::vector<std::pair<std::string, double>> numbers; ///< integrator-specific
      std::string                                 summary;
    };

    IntegrationState
    initial_state() const;
    void
    run_implicit(IntegrationState &state, ModelOutput &output, RunRecord &record);
    void
    run_explicit(IntegrationState &state, ModelOutput &output, RunRecord &record);
    /** K of the model linearized at t = 0, over all DoFs, with or without the couplings. */
    const dealii::SparseMatrix<double> &
    reference_stiffness(bool with_couplings);
    /** Scheme = Frequency: modes of the model linearized at t = 0 (frequencies.csv, VTU). */
    void
    run_frequency(const std::string &directory);
    /** Scheme = Reduction: Craig–Bampton reduction of one body to its reduced-model file. */
    void
    run_reduction(const std::string &directory);
    /** A body reduced free at its reference state, with its stress shapes at the stations. */
    struct Reduction
    {
      ReducedModel                  model;
      std::unique_ptr<CraigBampton> rom;
    };
    Reduction
    reduce_body(const std::string                              &body,
                const std::vector<std::shared_ptr<Attachment>> &faces,
                unsigned int                                    n_normal_modes,
                const std::string                              &context);
    /** Schemes Multibody HHT and Multibody BDF: the model as rigid and reduced bodies
     *  (source/app/multibody_run.cc). */
    void
    run_multibody(const std::string &directory);
    /** Wall seconds since @p start. */
    static double
    seconds_since(std::chrono::steady_clock::time_point start);
    /** One progress line, at most every Output/Progress interval wall seconds. */
    void
    report_progress(const IntegrationState &state,
                    double                  dt,
                    unsigned int            increments,
                    const std::string      &extra,
                    bool                    force);

    void
    build_mesh();
    void
    build_amplitudes();
    void
    build_model();
    void
    build_joints_and_face_loads();
    std::shared_ptr<const Amplitude>
    amplitude(const std::string &name, const std::string &context) const;

    const ModelInput                                       &input;
    std::ostream                                           &out;
    std::string                                             mesh_file;
    dealii::Triangulation<3>                                triangulation;
    std::unique_ptr<PhysicalNames>                          names;
    std::map<std::string, std::shared_ptr<const Amplitude>> amplitudes;
    std::map<std::string, material_id>                      body_ids;
    std::unique_ptr<SolidModel>                             solid;
    std::vector<std::shared_ptr<const RevoluteJoint>>       joints;
    std::vector<std::shared_ptr<const RotationDriver>>      drivers;
    std::chrono::steady_clock::time_point                   wall_start;
    double                                                  last_progress = 0.0;
  };
} // namespace flexmbd
