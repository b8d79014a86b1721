#include <flexmbd/app/parameters/mesh_parameters.h>
#include <flexmbd/base/input_error.h>
#include <flexmbd/base/text.h>

namespace flexmbd
{
  using dealii::ParameterHandler;
  namespace Patterns = dealii::Patterns;

  void
  MeshParameters::declare(ParameterHandler &prm)
  {
    prm.enter_subsection("Mesh");
    prm.declare_entry("Geometry file",
                      "",
                      Patterns::Anything(),
                      "gmsh .geo script, relative to the .prm file; meshed with gmsh into "
                      "OUTPUT_DIRECTORY/meshes/ (never next to the .geo) when that .msh is "
                      "missing, older than the .geo or made with other parameters.");
    prm.declare_entry("Mesh file",
                      "",
                      Patterns::Anything(),
                      "A ready ASCII .msh (4.1 or 2.2) used instead of the Geometry file.");
    prm.declare_entry("Elements along",
                      "16",
                      Patterns::Integer(1),
                      "Passed to the .geo as n_along: elements along each bar.");
    prm.declare_entry("Elements across",
                      "1",
                      Patterns::Integer(1),
                      "Passed to the .geo as n_across: elements across each bar, both ways.");
    prm.declare_entry("Geometry parameters",
                      "",
                      Patterns::Anything(),
                      "Further .geo parameters as 'name=value' pairs, comma-separated "
                      "(e.g. 'L=400, a=10').");
    prm.leave_subsection();
  }

  void
  MeshParameters::parse(const ModelInput &input)
  {
    const std::string s             = "Mesh/";
    const std::string where         = input.file() + ": " + s;
    geometry_file                   = input.get_path(s + "Geometry file");
    mesh_file                       = input.get_path(s + "Mesh file");
    geometry_parameters["n_along"]  = input.get_integer(s + "Elements along");
    geometry_parameters["n_across"] = input.get_integer(s + "Elements across");
    for (const auto &[name, value] : text::parse_assignments(input.get(s + "Geometry parameters"),
                                                             where + "Geometry parameters"))
      geometry_parameters[name] = value;
    check_input(!mesh_file.empty() || !geometry_file.empty(),
                input.file() + ": Mesh: give a Geometry file or a Mesh file");
  }
} // namespace flexmbd
