#pragma once

#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/tensor.h>

#include <flexmbd/app/model_input.h>

#include <string>
#include <vector>

namespace flexmbd
{
  /**
   * A probe (`subsection Probe NAME`): a material point or a face mean, with an optional chord
   * and an optional rotating frame (a driven joint's).
   * Declared with its patterns, read once and checked (doc/parameters.md).
   */
  struct ProbeParameters
  {
    std::string              name;
    dealii::Tensor<1, 3>     point; ///< reference coordinates, when no face is given
    std::string              face;
    std::vector<std::string> chord;          ///< two other probes, or none
    std::string              rotating_frame; ///< a driven joint, or empty

    /** The entries of one such subsection (the caller enters it). */
    static void
    declare(dealii::ParameterHandler &prm);

    /** Read and check the subsection of @p name; an InputError names the file and entry. */
    void
    parse(const ModelInput &input, const std::string &name);
  };
} // namespace flexmbd
