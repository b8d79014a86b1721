#include <flexmbd/app/parameters/amplitude_parameters.h>
#include <flexmbd/app/parameters/vector_pattern.h>
#include <flexmbd/base/input_error.h>
#include <flexmbd/base/named_choice.h>
#include <flexmbd/base/text.h>

namespace flexmbd
{
  namespace
  {
    using Type = AmplitudeParameters::Type;
    constexpr NamedChoices<Type, 6> type_names{{{Type::constant, "Constant"},
                                                {Type::step, "Step"},
                                                {Type::smooth_step, "Smooth step"},
                                                {Type::table, "Table"},
                                                {Type::function, "Function"},
                                                {Type::sum, "Sum"}}};
  } // namespace

  using dealii::ParameterHandler;
  namespace Patterns = dealii::Patterns;

  void
  AmplitudeParameters::declare(ParameterHandler &prm)
  {
    prm.declare_entry("Type",
                      "Constant",
                      Patterns::Selection("Constant|Step|Smooth step|Table|Function|Sum"),
                      "Constant: A = Value. Step: 3x^2 - 2x^3 and Smooth step: "
                      "10x^3 - 15x^4 + 6x^5, with x = (t - Start time)/(End time - Start "
                      "time), from Start value to End value. Table: piecewise linear from a "
                      "CSV file of 'time, value' rows. Function: a formula of t (Expression). "
                      "Sum: a linear combination of other amplitudes (Terms).");
    prm.declare_entry("Value", "1", Patterns::Double(), "Constant: the value.");
    prm.declare_entry("Start time", "0", Patterns::Double(), "Step, Smooth step: t0 (s).");
    prm.declare_entry("End time", "1", Patterns::Double(), "Step, Smooth step: t1 > t0 (s).");
    prm.declare_entry("Start value", "0", Patterns::Double(), "Step, Smooth step: A(t <= t0).");
    prm.declare_entry("End value", "1", Patterns::Double(), "Step, Smooth step: A(t >= t1).");
    prm.declare_entry("Table file",
                      "",
                      Patterns::Anything(),
                      "Table: CSV file of 'time, value' rows, times increasing; relative to "
                      "the .prm file. '#' lines and one header row are skipped.");
    prm.declare_entry("Expression",
                      "",
                      Patterns::Anything(),
                      "Function: A(t) in muparser syntax, with the time t, the constants pi "
                      "and E and those of Constants, e.g. '0.5*(1-cos(2*pi*t/0.1))' or the sine "
                      "sweep 'sin(2*pi*(f0 + 0.5*k*t)*t)'. Operators + - * / ^, functions sin "
                      "cos tan exp log sqrt abs min max, and 'if(cond, a, b)' or 'cond ? a : "
                      "b'. It must be a finite number at t = 0.");
    prm.declare_entry("Constants",
                      "",
                      Patterns::Anything(),
                      "Function: comma-separated 'name=value' constants used in Expression, "
                      "e.g. 'f0=10, k=200'.");
    prm.declare_entry("Terms",
                      "",
                      Patterns::Anything(),
                      "Sum: comma-separated 'coefficient*NAME' terms, e.g. '1*UP, -1*DOWN'.");
  }

  std::string
  AmplitudeParameters::type_name(const Type type)
  {
    return choice_name(type_names, type);
  }

  void
  AmplitudeParameters::parse(const ModelInput &input, const std::string &item)
  {
    name                    = item;
    const std::string s     = "Amplitude " + name + "/";
    const std::string where = input.file() + ": Amplitude " + name;
    type                    = parse_choice(type_names, input.get(s + "Type"));
    value                   = input.get_double(s + "Value");
    start_time              = input.get_double(s + "Start time");
    end_time                = input.get_double(s + "End time");
    start_value             = input.get_double(s + "Start value");
    end_value               = input.get_double(s + "End value");
    table_file              = input.get_path(s + "Table file");
    if (type == Type::step || type == Type::smooth_step)
      check_input(end_time > start_time, where + ": End time must be greater than Start time");
    if (type == Type::table)
      check_input(!table_file.empty(), where + "/Table file: empty");
    if (type == Type::function)
      {
        constants = text::parse_assignments(input.get(s + "Constants"), where + "/Constants");
        check_input(constants.count("t") == 0,
                    where + "/Constants: 't' is the time and cannot be a constant");
        expression = text::trim(input.get(s + "Expression"));
        check_input(!expression.empty(), where + "/Expression: empty (give A(t), e.g. 'sin(t)')");
      }
    if (type == Type::sum)
      check_input(!input.get_list(s + "Terms").empty(),
                  where + "/Terms: empty; give 'coefficient*NAME' terms, e.g. '1*UP, -1*DOWN'");
    if (type == Type::sum)
      for (const auto &term : input.get_list(s + "Terms"))
        {
          const auto star = term.find('*');
          check_input(star != std::string::npos,
                      where + "/Terms: expected 'coefficient*NAME', got '" + term + "'");
          const std::string other = text::trim(term.substr(star + 1));
          check_input(other != name, where + "/Terms: an amplitude cannot contain itself");
          terms.emplace_back(text::parse_double(term.substr(0, star), where + "/Terms"), other);
        }
  }
} // namespace flexmbd
