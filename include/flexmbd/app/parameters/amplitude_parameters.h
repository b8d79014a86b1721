#pragma once

#include <deal.II/base/parameter_handler.h>

#include <flexmbd/app/model_input.h>

#include <map>
#include <string>
#include <utility>
#include <vector>

namespace flexmbd
{
  /**
   * An amplitude curve (`subsection Amplitude NAME`).
   * Declared with its patterns, read once and checked (doc/parameters.md).
   */
  struct AmplitudeParameters
  {
    std::string name;
    /** Amplitude NAME/Type. */
    enum class Type
    {
      constant,
      step,
      smooth_step,
      table,
      function,
      sum
    };
    /** The entry's spelling of @p type ("Smooth step"). */
    static std::string
    type_name(Type type);

    Type        type  = Type::constant;
    double      value = 1.0, start_time = 0.0, end_time = 1.0, start_value = 0.0, end_value = 1.0;
    std::string table_file;                                ///< path resolved against the .prm
    std::string expression;                                ///< Function: A(t)
    std::map<std::string, double>               constants; ///< Function: named constants
    std::vector<std::pair<double, std::string>> terms;     ///< Sum: coefficient x amplitude

    /** The entries of one such subsection (the caller enters it). */
    static void
    declare(dealii::ParameterHandler &prm);

    /** Read and check the subsection of @p name; an InputError names the file and entry. */
    void
    parse(const ModelInput &input, const std::string &name);
  };
} // namespace flexmbd
