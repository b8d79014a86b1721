#pragma once

#include <deal.II/base/parameter_handler.h>

#include <flexmbd/app/analysis.h>
#include <flexmbd/app/finite_element_model.h>
#include <flexmbd/app/model_input.h>
#include <flexmbd/app/parameters/newton_parameters.h>
#include <flexmbd/app/parameters/output_parameters.h>
#include <flexmbd/app/parameters/time_integration_parameters.h>
#include <flexmbd/app/restart.h>
#include <flexmbd/app/solver_hints.h>
#include <flexmbd/app/time_history_run.h>
#include <flexmbd/app/transient_substructures.h>
#include <flexmbd/body/internal_force_operator.h>
#include <flexmbd/postprocessing/fe_history_source.h>
#include <flexmbd/postprocessing/model_history.h>
#include <flexmbd/postprocessing/run_info.h>
#include <flexmbd/time_integration/explicit_integrator.h>
#include <flexmbd/time_integration/explicit_stepper.h>
#include <flexmbd/time_integration/implicit_integrator.h>
#include <flexmbd/time_integration/time_loop.h>

#include <memory>
#include <ostream>

namespace flexmbd
{
  /**
   * `Analysis = Transient`: the FE model over time, implicitly (HHT, Newmark, static load
   * stepping, with Newton) or explicitly (central differences with a lumped mass), on the
   * shared TimeLoop; writes history.csv, the VTU series and run_info.json.
   */
  class TransientAnalysis : public Analysis
  {
  public:
    /** Subsection Explicit. */
    static void
    declare_parameters(dealii::ParameterHandler &prm);

    TransientAnalysis(const ModelInput &input, std::ostream &out);

    void
    run(const RunOptions &options) override;

  private:
    const FiniteElementModel &
    finite_element_model() const override
    {
      return model;
    }
    /** The ranks' shares, exchange times and memory, into run_info.json. */
    void
    record_ranks(RunInfo &info) const;
    /** The history columns and their source (probes, chords, stations located). */
    void
    build_outputs();
    /** history.csv row and VTU frame (when due) at the current state. */
    void
    write_outputs();
    /** Subsection Explicit, read whatever the scheme (so every entry is checked). */
    void
    parse_explicit();
    /** What a checkpoint of this model must match. */
    restart::Identity
    identity() const;
    /** @p stepper on @p loop to the end time; a SolverError gets the file and @p hint(its
     *  message): the entry to change. */
    void
    run_loop(TimeLoop          &loop,
             TimeStepper       &stepper,
             const Checkpoint  *restart_from,
             const SolverHints &hints);
    /** Krylov-accelerated Newton's iterations and renewals, into run_info and the log. */
    void
    record_krylov(const TangentRenewal &krylov, RunInfo &info);
    void
    run_implicit(RunInfo &info, const Checkpoint *restart_from);
    void
    run_explicit(RunInfo &info, const Checkpoint *restart_from);

    const ModelInput                       &input;
    std::ostream                           &out;
    FiniteElementModel                      model;
    std::unique_ptr<TransientSubstructures> substructures; ///< Model = Substructure bodies
    TimeIntegrationParameters               time;
    NewtonParameters                        newton;
    const OutputParameters                 &output; ///< the FE model's
    /** Subsection Explicit. */
    struct ExplicitSettings
    {
      InternalForceOperator::BulkViscosity bulk;
      ForceKernelPath                      force_kernel        = ForceKernelPath::automatic;
      double                               mass_scaling_target = 0.0;
      ExplicitIntegrator::Parameters       integrator;
      ExplicitStepper::Parameters          stepper;
    } explicit_settings;
    bool                             explicit_scheme;
    IntegrationState                 state;
    EnergyAccount                    energies;
    std::unique_ptr<FeHistorySource> history_source;
    std::unique_ptr<ModelHistory>    history;
    std::unique_ptr<TimeHistoryRun>  scaffold; ///< during run()
  };
} // namespace flexmbd
