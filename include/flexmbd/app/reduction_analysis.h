#pragma once

#include <deal.II/base/parameter_handler.h>

#include <flexmbd/app/analysis.h>
#include <flexmbd/app/finite_element_model.h>
#include <flexmbd/app/model_input.h>
#include <flexmbd/app/parameters/reduction_parameters.h>
#include <flexmbd/joints/attachment.h>

#include <memory>
#include <ostream>
#include <vector>

namespace flexmbd
{
  /**
   * `Analysis = Reduction`: the Craig–Bampton reduction of one body (subsection Reduction) to
   * its reduced-model file (doc/formats.md), with reduced_frequencies.csv and, if asked, the
   * shapes of the orthonormalized modes (reduced_modes.pvd).
   */
  class ReductionAnalysis : public Analysis
  {
  public:
    /** Subsection Reduction (also read by Analysis = Multibody for bodies it reduces). */
    static void
    declare_parameters(dealii::ParameterHandler &prm);

    ReductionAnalysis(const ModelInput &input, std::ostream &out);

    void
    run(const RunOptions &options) override;

  private:
    const FiniteElementModel &
    finite_element_model() const override
    {
      return model;
    }

    const ModelInput                        &input;
    std::ostream                            &out;
    FiniteElementModel                       model;
    ReductionParameters                      reduction;
    std::vector<std::shared_ptr<Attachment>> interfaces;
  };
} // namespace flexmbd
