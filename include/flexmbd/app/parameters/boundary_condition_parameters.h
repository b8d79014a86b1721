#pragma once

#include <deal.II/base/parameter_handler.h>

#include <flexmbd/app/model_input.h>

#include <array>
#include <string>

namespace flexmbd
{
  /**
   * A prescribed displacement (`subsection Boundary condition NAME`).
   * Declared with its patterns, read once and checked (doc/parameters.md).
   */
  struct BoundaryConditionParameters
  {
    std::string         name;
    std::string         face;
    std::array<bool, 3> components{{false, false, false}}; ///< x, y, z prescribed
    std::string         values;                            ///< three ';'-separated expressions
    std::string         amplitude;                         ///< empty: 1

    /** The entries of one such subsection (the caller enters it). */
    static void
    declare(dealii::ParameterHandler &prm);

    /** Read and check the subsection of @p name; an InputError names the file and entry. */
    void
    parse(const ModelInput &input, const std::string &name);
  };
} // namespace flexmbd
