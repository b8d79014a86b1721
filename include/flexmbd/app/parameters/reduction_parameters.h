#pragma once

#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/tensor.h>

#include <flexmbd/app/model_input.h>

#include <string>
#include <vector>

namespace flexmbd
{
  /**
   * Subsection Reduction: the body and interfaces of Analysis = Reduction, and the eigen shift
   * and modal damping that every Craig–Bampton reduction uses (also the Multibody analysis'
   * reductions of bodies without a reduced-model file). Declared with its patterns, read once
   * and checked (doc/parameters.md).
   */
  struct ReductionParameters
  {
    std::string              body;
    std::vector<std::string> interfaces;
    dealii::Tensor<1, 3>     interface_axis;
    unsigned int             n_normal_modes  = 10;
    double                   shift_frequency = 0.0; ///< Hz; 0: automatic
    std::string              output_file;           ///< path resolved against the .prm
    double                   modal_damping  = -1.0; ///< ratio of the flexible modes; < 0: Adams
    bool                     mode_shape_vtu = true;
    bool                     geometric_stiffening = true; ///< in the multibody integration

    static void
    declare(dealii::ParameterHandler &prm);

    /** Read and check the entries; an InputError names the file and the entry. */
    void
    parse(const ModelInput &input);
  };
} // namespace flexmbd
