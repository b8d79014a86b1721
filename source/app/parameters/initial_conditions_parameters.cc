#include <flexmbd/app/parameters/initial_conditions_parameters.h>
#include <flexmbd/app/parameters/vector_pattern.h>
#include <flexmbd/base/input_error.h>
#include <flexmbd/base/text.h>

namespace flexmbd
{
  using dealii::ParameterHandler;
  namespace Patterns = dealii::Patterns;

  void
  InitialConditionParameters::declare(ParameterHandler &prm)
  {
    prm.enter_subsection("Initial conditions");
    prm.declare_entry("Velocity",
                      "0, 0, 0",
                      vector_pattern(),
                      "Rigid initial velocity: translation v_0 (length/s) ...");
    prm.declare_entry("Angular velocity",
                      "0, 0, 0",
                      vector_pattern(),
                      "... plus omega x (X - Center), omega in rad/s.");
    prm.declare_entry("Center", "0, 0, 0", vector_pattern(), "Centre of the rigid spin.");
    prm.declare_entry("Velocity field",
                      "",
                      Patterns::Anything(),
                      "Optional: three expressions in x, y, z separated by ';', added to the "
                      "rigid velocity (e.g. a mode shape for a free vibration).");
    prm.leave_subsection();
  }

  void
  InitialConditionParameters::parse(const ModelInput &input)
  {
    const std::string s     = "Initial conditions/";
    const std::string where = input.file() + ": " + s;
    velocity                = text::parse_point(input.get(s + "Velocity"), where + "Velocity");
    angular_velocity =
        text::parse_point(input.get(s + "Angular velocity"), where + "Angular velocity");
    center         = text::parse_point(input.get(s + "Center"), where + "Center");
    velocity_field = input.get(s + "Velocity field");
  }
} // namespace flexmbd
