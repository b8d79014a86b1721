#pragma once

#include <deal.II/base/parameter_handler.h>

#include <flexmbd/app/analysis.h>
#include <flexmbd/app/model_input.h>
#include <flexmbd/app/multibody_model.h>
#include <flexmbd/app/parameters/output_parameters.h>
#include <flexmbd/app/parameters/time_integration_parameters.h>
#include <flexmbd/app/restart.h>
#include <flexmbd/app/time_history_run.h>
#include <flexmbd/multibody/multibody_bdf.h>
#include <flexmbd/multibody/multibody_state.h>

#include <functional>
#include <ostream>

namespace flexmbd
{
  /**
   * `Analysis = Multibody`: the .prm's model as a multibody system of rigid and reduced
   * (floating-frame Craig–Bampton) bodies with the joints as constraints (MultibodyModel),
   * integrated by HHT (on the shared TimeLoop) or by SUNDIALS IDA's BDF (doc/theory.md
   * Sec. 10), with the same history.csv as the FE analysis, VTU frames and run_info.json
   * (TimeHistoryRun).
   */
  class MultibodyAnalysis : public Analysis
  {
  public:
    /** Subsection Multibody. */
    static void
    declare_parameters(dealii::ParameterHandler &prm);

    MultibodyAnalysis(const ModelInput &input, std::ostream &out);

    void
    run(const RunOptions &options) override;

  private:
    const FiniteElementModel &
    finite_element_model() const override
    {
      return model.finite_element_model();
    }

    /** Time integration, refused unless a multibody scheme (HHT, BDF) can take it. */
    static TimeIntegrationParameters
    parse_time(const ModelInput &input);
    /** HHT on the TimeLoop or IDA; @p write_output at the output times. */
    void
    integrate(MultibodyState              &state,
              TimeHistoryRun              &run,
              const std::function<void()> &write_output);
    /** What a checkpoint of this model and scheme must match. */
    restart::Identity
    identity() const;

    const ModelInput         &input;
    std::ostream             &out;
    TimeIntegrationParameters time;
    bool                      bdf; ///< Scheme = BDF (else HHT)
    MultibodyModel            model;
    const OutputParameters   &output;                    ///< the FE model's
    double                    hht_tolerance      = 1e-9; ///< Multibody/Newton tolerance
    unsigned int              hht_max_iterations = 10;   ///< Multibody/Maximum iterations
    MultibodyBDF::Parameters  bdf_parameters;            ///< subsection Multibody
  };
} // namespace flexmbd
