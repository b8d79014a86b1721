#include <flexmbd/app/parameters/station_parameters.h>
#include <flexmbd/app/parameters/vector_pattern.h>
#include <flexmbd/base/input_error.h>
#include <flexmbd/base/text.h>

namespace flexmbd
{
  using dealii::ParameterHandler;
  namespace Patterns = dealii::Patterns;

  void
  StationParameters::declare(ParameterHandler &prm)
  {
    prm.declare_entry("Point",
                      "0, 0, 0",
                      vector_pattern(),
                      "Centre of the cross-section (reference coordinates).");
    prm.declare_entry("Axis", "1, 0, 0", vector_pattern(), "Bar axis: the section's normal.");
    prm.declare_entry("Up",
                      "0, 0, 1",
                      vector_pattern(),
                      "A direction in the section giving its second side (not parallel to "
                      "Axis).");
    prm.declare_entry("Half width",
                      "5",
                      Patterns::Double(0),
                      "Half the section's extent along Up x Axis (length).");
    prm.declare_entry(
        "Half height", "5", Patterns::Double(0), "Half the section's extent along Up (length).");
    prm.declare_entry("Samples per side",
                      "5",
                      Patterns::Integer(1, 50),
                      "Grid of n x n sample points over the section; history.csv gets NAME_vm, "
                      "the largest von Mises stress among them.");
  }

  void
  StationParameters::parse(const ModelInput &input, const std::string &item)
  {
    name                    = item;
    const std::string s     = "Station " + name + "/";
    const std::string where = input.file() + ": Station " + name;
    point                   = text::parse_point(input.get(s + "Point"), where + "/Point");
    axis                    = text::parse_point(input.get(s + "Axis"), where + "/Axis");
    up                      = text::parse_point(input.get(s + "Up"), where + "/Up");
    half_width              = input.get_double(s + "Half width");
    half_height             = input.get_double(s + "Half height");
    samples_per_side        = input.get_integer(s + "Samples per side");
  }
} // namespace flexmbd
