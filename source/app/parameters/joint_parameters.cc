#include <flexmbd/app/parameters/joint_parameters.h>
#include <flexmbd/app/parameters/vector_pattern.h>
#include <flexmbd/base/input_error.h>
#include <flexmbd/base/text.h>

namespace flexmbd
{
  using dealii::ParameterHandler;
  namespace Patterns = dealii::Patterns;

  void
  JointParameters::declare(ParameterHandler &prm)
  {
    prm.declare_entry("Type",
                      "Revolute",
                      Patterns::Selection("Revolute|Fixed"),
                      "Revolute: the two faces share their mean translation and axis "
                      "director, rotation about the axis free. Fixed: all six relative "
                      "motions.");
    prm.declare_entry("Face", "", Patterns::Anything(), "Surface physical group of body a.");
    prm.declare_entry("Other face",
                      "",
                      Patterns::Anything(),
                      "Surface physical group of body b; empty: the ground.");
    prm.declare_entry("Axis", "0, 0, 1", vector_pattern(), "Hinge axis direction.");
    prm.declare_entry("Enforcement",
                      "Penalty",
                      Patterns::Selection("Penalty|Nitsche"),
                      "Penalty: Pi = kappa/2 |g|^2 with kappa = gamma E |face| / h. Nitsche: "
                      "adds -lambda(u).g with lambda the faces' stress resultants, so the "
                      "constraint holds without kappa -> infinity (doc/theory.md, Sec. 6).");
    prm.declare_entry("Driven rotation",
                      "0",
                      Patterns::Double(),
                      "Revolute only: a motion driver. The relative rotation about the axis "
                      "follows Driven rotation x A(t) (rad) with A the Driver amplitude, held "
                      "by a rotational penalty kappa I_zeta (Analysis = Transient) or by a sixth "
                      "joint equation (Analysis = Multibody); history.csv gets "
                      "NAME_drive_moment (the driving moment on the first body, force length).");
    prm.declare_entry("Driver amplitude",
                      "",
                      Patterns::Anything(),
                      "Amplitude of the driven rotation; empty: no driver.");
    prm.declare_entry("Penalty factor",
                      "100",
                      Patterns::Double(),
                      "gamma > 0, dimensionless; E is the larger Young's modulus of the two "
                      "bodies, |face| the face area, h the cell height at the face. history.csv "
                      "gets NAME_angle (relative rotation, rad), NAME_gap (length) and "
                      "NAME_tilt (rad).");
  }

  void
  JointParameters::parse(const ModelInput &input, const std::string &item)
  {
    name                    = item;
    const std::string s     = "Joint " + name + "/";
    const std::string where = input.file() + ": Joint " + name;
    fixed                   = input.get(s + "Type") == "Fixed";
    face                    = input.get(s + "Face");
    other_face              = input.get(s + "Other face");
    axis                    = text::parse_point(input.get(s + "Axis"), where + "/Axis");
    nitsche                 = input.get(s + "Enforcement") == "Nitsche";
    driven_rotation         = input.get_double(s + "Driven rotation");
    driver_amplitude        = input.get(s + "Driver amplitude");
    penalty_factor          = input.get_double(s + "Penalty factor");
    check_input(axis.norm() > 0.0, where + "/Axis: the axis has zero length");
    check_input(penalty_factor > 0.0,
                where + "/Penalty factor must be > 0 (got " + input.get(s + "Penalty factor") +
                    ")");
    check_input(!face.empty(), where + "/Face: name the face of body a");
    check_input(face != other_face, where + ": Face and Other face are the same face");
    check_input(!fixed || driver_amplitude.empty(),
                where + ": only a Revolute joint can be driven");
  }
} // namespace flexmbd
