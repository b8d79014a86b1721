#include <flexmbd/app/parameters/boundary_condition_parameters.h>
#include <flexmbd/app/parameters/vector_pattern.h>
#include <flexmbd/base/input_error.h>
#include <flexmbd/base/text.h>

namespace flexmbd
{
  using dealii::ParameterHandler;
  namespace Patterns = dealii::Patterns;

  void
  BoundaryConditionParameters::declare(ParameterHandler &prm)
  {
    prm.declare_entry("Face",
                      "",
                      Patterns::Anything(),
                      "Surface physical group where the displacement is prescribed.");
    prm.declare_entry("Components",
                      "x, y, z",
                      Patterns::MultipleSelection("x|y|z"),
                      "Which displacement components are prescribed (subset of x, y, z).");
    prm.declare_entry("Values",
                      "0; 0; 0",
                      Patterns::Anything(),
                      "Three expressions in x, y, z (reference coordinates) and t, separated "
                      "by ';': the prescribed displacement (length), times the amplitude.");
    prm.declare_entry("Amplitude",
                      "",
                      Patterns::Anything(),
                      "Name of an amplitude that scales Values; empty: 1.");
  }

  void
  BoundaryConditionParameters::parse(const ModelInput &input, const std::string &item)
  {
    name                    = item;
    const std::string s     = "Boundary condition " + name + "/";
    const std::string where = input.file() + ": Boundary condition " + name;
    face                    = input.get(s + "Face");
    const auto listed       = input.get_list(s + "Components");
    check_input(!listed.empty(), where + "/Components: give at least one of x, y, z");
    for (const auto &c : listed) // x, y or z (the entry's pattern)
      components[c[0] - 'x'] = true;
    values    = input.get(s + "Values");
    amplitude = input.get(s + "Amplitude");
  }
} // namespace flexmbd
