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
    prm.declare_entry("Rotating frame",
                      "",
                      Patterns::Anything(),
                      "A joint with a motion driver (Driver amplitude): adds NAME_frame_ux, "
                      "NAME_frame_uy, NAME_frame_uz, the probe's displacement relative to the "
                      "driver's prescribed rigid rotation, R(theta_p)^T (x - c) - (X - c), with "
                      "theta_p(t) = Driven rotation x A(t) about the joint's Axis through the "
                      "reference point c of its Face (the centroid), components along the global "
                      "axes of the reference configuration (length). E.g. a spinning beam's tip: "
                      "its axial stretch and its lag behind the driven hub.");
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
    rotating_frame          = text::trim(input.get(s + "Rotating frame"));
  }
} // namespace flexmbd
