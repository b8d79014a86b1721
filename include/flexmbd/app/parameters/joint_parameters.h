#pragma once

#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/tensor.h>

#include <flexmbd/app/model_input.h>

#include <string>

namespace flexmbd
{
  /**
   * A joint (`subsection Joint NAME`): revolute or fixed, between two faces or a face and the
   * ground. Declared with its patterns, read once and checked (doc/parameters.md).
   */
  struct JointParameters
  {
    std::string          name;
    bool                 fixed = false;    ///< Type = Fixed (else Revolute)
    std::string          face, other_face; ///< other_face empty: the ground
    dealii::Tensor<1, 3> axis;
    bool                 nitsche         = false; ///< Enforcement = Nitsche (else Penalty)
    double               driven_rotation = 0.0;
    std::string          driver_amplitude; ///< empty: no motion driver
    double               penalty_factor = 100.0;

    /** The entries of one such subsection (the caller enters it). */
    static void
    declare(dealii::ParameterHandler &prm);

    /** Read and check the subsection of @p name; an InputError names the file and entry. */
    void
    parse(const ModelInput &input, const std::string &name);
  };
} // namespace flexmbd
