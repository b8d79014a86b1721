#include <flexmbd/app/parameters/load_parameters.h>
#include <flexmbd/app/parameters/vector_pattern.h>
#include <flexmbd/base/input_error.h>
#include <flexmbd/base/named_choice.h>
#include <flexmbd/base/text.h>

namespace flexmbd
{
  namespace
  {
    using Type = LoadParameters::Type;
    constexpr NamedChoices<Type, 4> type_names{{{Type::traction, "Traction"},
                                                {Type::body_force, "Body force"},
                                                {Type::gravity, "Gravity"},
                                                {Type::moment, "Moment"}}};
  } // namespace

  using dealii::ParameterHandler;
  namespace Patterns = dealii::Patterns;

  void
  LoadParameters::declare(ParameterHandler &prm)
  {
    prm.declare_entry("Type",
                      "Traction",
                      Patterns::Selection("Traction|Body force|Gravity|Moment"),
                      "Traction: force per reference area on Face (MPa), dead. Body force: "
                      "force per reference volume on Body (N/mm^3), dead. Gravity: an "
                      "acceleration (mm/s^2) times the density, on Body. Moment: a moment "
                      "about the direction of Vector, of magnitude |Vector| (N mm), on Face, "
                      "working through the face's rotation angle (it turns with the face).");
    prm.declare_entry("Face", "", Patterns::Anything(), "Traction: surface physical group.");
    prm.declare_entry("Body",
                      "",
                      Patterns::Anything(),
                      "Body force, Gravity: the body's name; empty: every body.");
    prm.declare_entry("Vector", "0, 0, 0", vector_pattern(), "The load vector, x, y, z.");
    prm.declare_entry("Amplitude",
                      "",
                      Patterns::Anything(),
                      "Name of an amplitude that scales the load; empty: 1.");
  }

  std::string
  LoadParameters::type_name(const Type type)
  {
    return choice_name(type_names, type);
  }

  void
  LoadParameters::parse(const ModelInput &input, const std::string &item)
  {
    name                    = item;
    const std::string s     = "Load " + name + "/";
    const std::string where = input.file() + ": Load " + name;
    type                    = parse_choice(type_names, input.get(s + "Type"));
    face                    = input.get(s + "Face");
    body                    = input.get(s + "Body");
    vector                  = text::parse_point(input.get(s + "Vector"), where + "/Vector");
    amplitude               = input.get(s + "Amplitude");
    if (type == Type::moment)
      {
        check_input(vector.norm() > 0.0,
                    where + "/Vector: a moment needs a nonzero vector (its direction is the axis)");
        check_input(!face.empty(), where + "/Face: name the face the moment acts on");
      }
  }
} // namespace flexmbd
