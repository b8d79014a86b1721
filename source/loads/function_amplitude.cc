#include <flexmbd/base/input_error.h>
#include <flexmbd/base/text.h>
#include <flexmbd/loads/function_amplitude.h>

#include <cmath>
#include <iostream>
#include <sstream>

namespace flexmbd
{
  namespace
  {
    /**
     * muparser's reason from deal.II's ExcParseError ("... The parser said: REASON"; its
     * "Column" is muparser's error code, not a column) and the position from its report.
     */
    std::string
    parser_reason(const std::exception &e, const std::string &report)
    {
      std::ostringstream info;
      if (const auto *d = dynamic_cast<const dealii::ExceptionBase *>(&e))
        d->print_info(info);
      else
        info << e.what();
      std::string       reason = info.str();
      const std::string said   = "The parser said: ";
      if (const auto p = reason.find(said); p != std::string::npos)
        reason = reason.substr(p + said.size());
      reason                  = text::trim(reason);
      const std::string key   = "Position: <";
      const auto        where = report.find(key);
      if (where != std::string::npos && reason.find("position") == std::string::npos)
        reason += " at position " +
                  report.substr(where + key.size(), report.find('>', where) - where - key.size());
      return reason;
    }
  } // namespace

  FunctionAmplitude::FunctionAmplitude(const std::string                   &expression,
                                       const std::map<std::string, double> &constants)
  {
    std::map<std::string, double> all = {{"pi", dealii::numbers::PI}, {"E", dealii::numbers::E}};
    for (const auto &[name, c] : constants)
      {
        check_input(name != "t", "'t' is the time and cannot be a constant");
        all[name] = c;
      }
    double at_start = 0.0;
    // deal.II prints muparser's report to std::cerr before it throws; keep it for the message
    // instead of letting it precede the input error unasked.
    std::ostringstream report;
    std::streambuf    *cerr = std::cerr.rdbuf(report.rdbuf());
    try
      {
        function.initialize("t", expression, all);
        // Evaluate once: muparser reports unknown names only then, and a bad expression
        // should fail while the input is read, not in the middle of the run.
        at_start = function.value(dealii::Point<1>(0.0));
        std::cerr.rdbuf(cerr);
      }
    catch (const std::exception &e)
      {
        std::cerr.rdbuf(cerr);
        throw InputError("cannot parse '" + expression + "' as a function of t (" +
                         parser_reason(e, report.str()) + ")");
      }
    check_input(std::isfinite(at_start),
                "'" + expression + "' is not a finite number at t = 0 (got " +
                    std::to_string(at_start) + ")");
  }

  double
  FunctionAmplitude::value(const double t) const
  {
    return function.value(dealii::Point<1>(t));
  }
} // namespace flexmbd
