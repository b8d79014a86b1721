#include <flexmbd/app/parameters/discretization_parameters.h>
#include <flexmbd/base/input_error.h>
#include <flexmbd/base/text.h>

namespace flexmbd
{
  using dealii::ParameterHandler;
  namespace Patterns = dealii::Patterns;

  void
  DiscretizationParameters::declare(ParameterHandler &prm)
  {
    prm.enter_subsection("Discretization");
    prm.declare_entry("Polynomial degree",
                      "2",
                      Patterns::Integer(1, 2),
                      "k of FE_Q(k)^3 on the linear hexahedra: 1 or 2.");
    prm.declare_entry(
        "Formulation",
        "Total Lagrangian",
        Patterns::Selection("Total Lagrangian|Updated Lagrangian|Geometrically linear"),
        "Kinematics (doc/theory.md, Sec. 2). Geometrically linear cannot carry "
        "large rotations.");
    prm.leave_subsection();

    prm.enter_subsection("Damping");
    prm.declare_entry("Mass coefficient",
                      "0",
                      Patterns::Double(0),
                      "Rayleigh alpha_R (1/s): damping force alpha_R M v.");
    prm.declare_entry("Stiffness coefficient",
                      "0",
                      Patterns::Double(0),
                      "Rayleigh beta_R (s): viscous stress beta_R C : (objective strain rate).");
    prm.leave_subsection();
  }

  void
  DiscretizationParameters::parse(const ModelInput &input)
  {
    const std::string s           = "Discretization/";
    degree                        = input.get_integer(s + "Polynomial degree");
    formulation                   = parse_formulation(input.get(s + "Formulation"));
    damping.mass_coefficient      = input.get_double("Damping/Mass coefficient");
    damping.stiffness_coefficient = input.get_double("Damping/Stiffness coefficient");
  }
} // namespace flexmbd
