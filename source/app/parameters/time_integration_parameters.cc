#include <flexmbd/app/parameters/time_integration_parameters.h>
#include <flexmbd/base/input_error.h>
#include <flexmbd/base/named_choice.h>
#include <flexmbd/base/text.h>

namespace flexmbd
{
  namespace
  {
    using Scheme = TimeIntegrationParameters::Scheme;
    constexpr NamedChoices<Scheme, 5> scheme_names{
        {{Scheme::hht, "HHT"},
         {Scheme::newmark, "Newmark"},
         {Scheme::static_loading, "Static"},
         {Scheme::central_difference, "Central difference"},
         {Scheme::bdf, "BDF"}}};
  } // namespace

  using dealii::ParameterHandler;
  namespace Patterns = dealii::Patterns;

  void
  TimeIntegrationParameters::declare(ParameterHandler &prm)
  {
    prm.enter_subsection("Time integration");
    prm.declare_entry("Scheme",
                      "HHT",
                      Patterns::Selection("HHT|Newmark|Static|Central difference|BDF"),
                      "Analysis = Transient: HHT-alpha (Abaqus' convention), Newmark (beta, "
                      "gamma), static load stepping over the same time axis, or explicit "
                      "central differences with a lumped mass (subsection Explicit). Analysis "
                      "= Multibody: HHT-alpha (HHT alpha, Time step size) or SUNDIALS IDA's "
                      "variable-order BDF (subsection Multibody).");
    prm.declare_entry("End time", "1", Patterns::Double(0), "Simulated end time (s), > 0.");
    prm.declare_entry(
        "Time step size", "1e-3", Patterns::Double(0), "The (initial) increment (s), > 0.");
    prm.declare_entry("HHT alpha",
                      "-0.05",
                      Patterns::Double(-1.0 / 3.0 - 1e-12, 0),
                      "alpha in [-1/3, 0]; beta = (1-alpha)^2/4, gamma = 1/2-alpha.");
    prm.declare_entry("Spectral radius",
                      "-1",
                      Patterns::Double(),
                      "If in [0.5, 1]: the high-frequency spectral radius rho_inf, which sets "
                      "alpha = (rho_inf - 1)/(rho_inf + 1) and overrides HHT alpha.");
    prm.declare_entry(
        "Newmark beta", "0.25", Patterns::Double(0), "Newmark only: beta >= (1/2 + gamma)^2/4.");
    prm.declare_entry("Newmark gamma", "0.5", Patterns::Double(0), "Newmark only: gamma >= 1/2.");
    prm.declare_entry("Automatic increments",
                      "false",
                      Patterns::Bool(),
                      "Grow and cut the increment on Newton behaviour and the local error "
                      "estimate, within the minimum and maximum increments.");
    prm.declare_entry("Minimum increment",
                      "1e-9",
                      Patterns::Double(0),
                      "The smallest increment a cutback may reach (s): a failed increment is "
                      "cut (automatic increments: on the error and Newton; fixed increments and "
                      "multibody HHT: halved, then walked back to the fixed grid), and the run "
                      "stops with an error when the cut falls below this.");
    prm.declare_entry(
        "Maximum increment", "1e-2", Patterns::Double(0), "Automatic increments: upper bound (s).");
    prm.declare_entry("Displacement error tolerance",
                      "1e-3",
                      Patterns::Double(0),
                      "Automatic increments: bound on the local error estimate "
                      "dt^2 |beta - 1/6| |a_{n+1} - a_n| (max norm, length).");
    prm.leave_subsection();
  }

  std::string
  TimeIntegrationParameters::name(const Scheme scheme)
  {
    return choice_name(scheme_names, scheme);
  }

  void
  TimeIntegrationParameters::parse(const ModelInput &input)
  {
    const std::string s  = "Time integration/";
    scheme               = parse_choice(scheme_names, input.get(s + "Scheme"));
    end_time             = input.get_double(s + "End time");
    time_step_size       = input.get_double(s + "Time step size");
    hht_alpha            = input.get_double(s + "HHT alpha");
    spectral_radius      = input.get_double(s + "Spectral radius");
    newmark_beta         = input.get_double(s + "Newmark beta");
    newmark_gamma        = input.get_double(s + "Newmark gamma");
    automatic_increments = input.get_bool(s + "Automatic increments");
    minimum_increment    = input.get_double(s + "Minimum increment");
    maximum_increment    = input.get_double(s + "Maximum increment");
    error_tolerance      = input.get_double(s + "Displacement error tolerance");
    check_input(end_time > 0.0, input.file() + ": " + s + "End time must be > 0");
    check_input(time_step_size > 0.0, input.file() + ": " + s + "Time step size must be > 0");
    check_input(spectral_radius < 0.0 || (spectral_radius >= 0.5 && spectral_radius <= 1.0),
                input.file() + ": " + s +
                    "Spectral radius must lie in [0.5, 1], or be negative "
                    "for none (got " +
                    input.get(s + "Spectral radius") + ")");
    check_input(scheme != Scheme::newmark ||
                    (newmark_gamma >= 0.5 &&
                     newmark_beta >= 0.25 * (0.5 + newmark_gamma) * (0.5 + newmark_gamma) - 1e-14),
                input.file() + ": " + s +
                    "Newmark needs Newmark gamma >= 1/2 and Newmark beta "
                    "= (1/2 + gamma)^2/4 or more for unconditional stability (got beta = " +
                    input.get(s + "Newmark beta") + ", gamma = " + input.get(s + "Newmark gamma") +
                    ")");
  }

  double
  TimeIntegrationParameters::effective_alpha() const
  {
    return spectral_radius >= 0.5 && spectral_radius <= 1.0
               ? (spectral_radius - 1.0) / (spectral_radius + 1.0)
               : hht_alpha;
  }
} // namespace flexmbd
