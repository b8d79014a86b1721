#pragma once

#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/tensor.h>

#include <flexmbd/app/model_input.h>

#include <string>

namespace flexmbd
{
  /**
   * A stress station (`subsection Station NAME`): a cross-section sampled for von Mises.
   * Declared with its patterns, read once and checked (doc/parameters.md).
   */
  struct StationParameters
  {
    std::string          name;
    dealii::Tensor<1, 3> point, axis, up;
    double               half_width = 5.0, half_height = 5.0;
    unsigned int         samples_per_side = 5;

    /** The entries of one such subsection (the caller enters it). */
    static void
    declare(dealii::ParameterHandler &prm);

    /** Read and check the subsection of @p name; an InputError names the file and entry. */
    void
    parse(const ModelInput &input, const std::string &name);
  };
} // namespace flexmbd
