#include <flexmbd/app/parameters/probe_parameters.h>
#include <flexmbd/app/parameters/vector_pattern.h>
#include <flexmbd/base/input_error.h>
#include <flexmbd/base/text.h>

namespace flexmbd
{
  using dealii::ParameterHandler;
  namespace Patterns = dealii::Patterns;

  void
  ProbeParameters::declare(ParameterHandler &prm)
  {
    prm.declare_entry("Point",
                      "0, 0, 0",
                      vector_pattern(),
                      "Reference coordinates of the material point (length). history.csv gets "
                      "NAME_ux, NAME_uy, NAME_uz, NAME_vx, NAME_vy, NAME_vz.");
    prm.declare_entry("Face",
                      "",
                      Patterns::Anything(),
                      "Instead of a point: a surface physical group whose mean translation "
                      "and velocity are reported (e.g. a bar's end face at a joint).");
    prm.declare_entry("Chord",
                      "",
                      Patterns::Anything(),
                      "Two other probe names: adds NAME_defl, the signed distance of this "
                      "probe's current position from the line through theirs, in the plane "
                      "normal to z (positive to the left of the chord's direction).");
  }

  void
  ProbeParameters::parse(const ModelInput &input, const std::string &item)
  {
    name                    = item;
    const std::string s     = "Probe " + name + "/";
    const std::string where = input.file() + ": Probe " + name;
    point                   = text::parse_point(input.get(s + "Point"), where + "/Point");
    face                    = input.get(s + "Face");
    chord                   = input.get_list(s + "Chord");
  }
} // namespace flexmbd
