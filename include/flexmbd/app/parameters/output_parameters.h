#pragma once

#include <deal.II/base/parameter_handler.h>

#include <flexmbd/app/model_input.h>

#include <string>

namespace flexmbd
{
  /**
   * The output folder (top-level Output directory) and subsection Output: when rows, frames and
   * progress lines are written. Declared with its patterns, read once and checked
   * (doc/parameters.md).
   */
  struct OutputParameters
  {
    std::string directory         = "output";
    double      output_interval   = 0.0;   ///< s between history rows; 0: every increment
    double      vtu_interval      = 0.0;   ///< s between VTU frames; 0: none
    double      progress_interval = 0.0;   ///< wall s between progress lines; 0: every row
    double checkpoint_interval    = 600.0; ///< wall s between checkpoints; 0: end, failure, signal

    static void
    declare(dealii::ParameterHandler &prm);

    /** Read and check the entries; an InputError names the file and the entry. */
    void
    parse(const ModelInput &input);
  };
} // namespace flexmbd
