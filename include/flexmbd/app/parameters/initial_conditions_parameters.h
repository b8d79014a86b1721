#pragma once

#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/tensor.h>

#include <flexmbd/app/model_input.h>

#include <string>

namespace flexmbd
{
  /**
   * Subsection Initial conditions: a rigid initial velocity field, and optionally an added field.
   * Declared with its patterns, read once and checked (doc/parameters.md).
   */
  struct InitialConditionParameters
  {
    dealii::Tensor<1, 3> velocity;         ///< v0 (length/s)
    dealii::Tensor<1, 3> angular_velocity; ///< omega (rad/s)
    dealii::Tensor<1, 3> center;           ///< of the rigid spin
    std::string          velocity_field;   ///< three ';'-separated expressions, or empty

    static void
    declare(dealii::ParameterHandler &prm);

    /** Read and check the entries; an InputError names the file and the entry. */
    void
    parse(const ModelInput &input);
  };
} // namespace flexmbd
