#pragma once

#include <deal.II/base/parameter_handler.h>

#include <flexmbd/app/analysis.h>
#include <flexmbd/app/model_input.h>

#include <functional>
#include <memory>
#include <ostream>
#include <string>
#include <vector>

namespace flexmbd
{
  /** A registered analysis: its name (the value of the `Analysis` entry), what it does, the
   *  subsections only it reads, and how to make one from a parsed .prm. */
  struct AnalysisType
  {
    std::string                                                                  name;
    std::string                                                                  description;
    std::function<void(dealii::ParameterHandler &)>                              declare_parameters;
    std::function<std::unique_ptr<Analysis>(const ModelInput &, std::ostream &)> create;
  };

  /** Every analysis flexmbd has, in the order of the documentation. */
  const std::vector<AnalysisType> &
  analysis_types();

  /** The analysis the .prm's `Analysis` entry names, parsed, checked and built. */
  std::unique_ptr<Analysis>
  create_analysis(const ModelInput &input, std::ostream &out);
} // namespace flexmbd
