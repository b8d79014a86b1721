#pragma once

#include <deal.II/base/parameter_handler.h>

#include <flexmbd/app/analysis.h>
#include <flexmbd/app/finite_element_model.h>
#include <flexmbd/app/model_input.h>
#include <flexmbd/rom/modal_analysis.h>

#include <ostream>

namespace flexmbd
{
  /**
   * `Analysis = Frequency`: the eigenfrequencies and mode shapes of the FE model linearized at
   * t = 0, joints (penalty) and supports included: frequencies.csv with the effective masses,
   * modes.pvd with the shapes (ARPACK shift-invert, doc/theory.md Sec. 8).
   */
  class FrequencyAnalysis : public Analysis
  {
  public:
    /** Subsection Frequency. */
    static void
    declare_parameters(dealii::ParameterHandler &prm);

    FrequencyAnalysis(const ModelInput &input, std::ostream &out);

    void
    run(const RunOptions &options) override;

  private:
    const FiniteElementModel &
    finite_element_model() const override
    {
      return model;
    }

    const ModelInput         &input;
    std::ostream             &out;
    FiniteElementModel        model;
    ModalAnalysis::Parameters parameters;
    bool                      mode_shape_vtu = true;
  };
} // namespace flexmbd
