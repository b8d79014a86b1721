#pragma once

#include <deal.II/base/parameter_handler.h>

#include <flexmbd/app/model_input.h>

#include <map>
#include <string>

namespace flexmbd
{
  /**
   * Subsection Mesh: a gmsh .geo with its parameters, or a ready .msh.
   * Declared with its patterns, read once and checked (doc/parameters.md).
   */
  struct MeshParameters
  {
    std::string                   geometry_file;       ///< path, relative to the .prm resolved
    std::string                   mesh_file;           ///< path, relative to the .prm resolved
    std::map<std::string, double> geometry_parameters; ///< n_along, n_across and the others

    static void
    declare(dealii::ParameterHandler &prm);

    /** Read and check the entries; an InputError names the file and the entry. */
    void
    parse(const ModelInput &input);
  };
} // namespace flexmbd
