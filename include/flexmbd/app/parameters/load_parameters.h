#pragma once

#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/tensor.h>

#include <flexmbd/app/model_input.h>

#include <string>

namespace flexmbd
{
  /**
   * A load (`subsection Load NAME`): a traction, body force, gravity or a moment on a face.
   * Declared with its patterns, read once and checked (doc/parameters.md).
   */
  struct LoadParameters
  {
    std::string name;
    /** Load NAME/Type. */
    enum class Type
    {
      traction,
      body_force,
      gravity,
      moment
    };
    /** The entry's spelling of @p type ("Body force"). */
    static std::string
    type_name(Type type);

    Type                 type = Type::traction;
    std::string          face, body, amplitude;
    dealii::Tensor<1, 3> vector;

    /** The entries of one such subsection (the caller enters it). */
    static void
    declare(dealii::ParameterHandler &prm);

    /** Read and check the subsection of @p name; an InputError names the file and entry. */
    void
    parse(const ModelInput &input, const std::string &name);
  };
} // namespace flexmbd
