#include <deal.II/base/exceptions.h>

#include <flexmbd/app/analysis_registry.h>
#include <flexmbd/app/model_components.h>
#include <flexmbd/app/model_input.h>
#include <flexmbd/app/parameters/discretization_parameters.h>
#include <flexmbd/app/parameters/initial_conditions_parameters.h>
#include <flexmbd/app/parameters/linear_solver_parameters.h>
#include <flexmbd/app/parameters/mesh_parameters.h>
#include <flexmbd/app/parameters/newton_parameters.h>
#include <flexmbd/app/parameters/output_parameters.h>
#include <flexmbd/app/parameters/time_integration_parameters.h>
#include <flexmbd/base/input_error.h>
#include <flexmbd/base/root_process.h>
#include <flexmbd/base/text.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

namespace flexmbd
{
  using dealii::ParameterHandler;
  namespace Patterns = dealii::Patterns;

  namespace
  {
    /** deal.II's exception text without the source-location block: the part a user needs. */
    std::string
    user_message(const std::exception &e)
    {
      std::string       s   = e.what();
      const std::string key = "Additional information:";
      const auto        pos = s.find(key);
      if (pos != std::string::npos)
        s = s.substr(pos + key.size());
      const auto stack = s.find("Stacktrace:");
      if (stack != std::string::npos)
        s = s.substr(0, stack);
      std::string out;
      bool        space = false;
      for (const char c : s)
        if (c == '\n' || c == ' ' || c == '\t')
          space = !out.empty();
        else
          {
            if (space)
              out += ' ';
            out += c;
            space = false;
          }
      while (!out.empty() && (out.back() == '-' || out.back() == ' '))
        out.pop_back();
      return out;
    }

    /** A pointer for inputs written before the analysis became its own entry. */
    std::string
    migration_hint(const std::string &message)
    {
      if (message.find("Scheme") == std::string::npos)
        return "";
      for (const char *old : {"Frequency", "Reduction", "Multibody"})
        if (message.find(old) != std::string::npos)
          return " (the analysis is its own top-level entry now: set Analysis = Frequency or "
                 "Reduction, or Analysis = Multibody with Time integration/Scheme = HHT or BDF)";
      return "";
    }

    void
    enter(ParameterHandler &prm, const std::vector<std::string> &sections)
    {
      for (const auto &s : sections)
        prm.enter_subsection(s);
    }
    void
    leave(ParameterHandler &prm, const std::size_t n)
    {
      for (std::size_t i = 0; i < n; ++i)
        prm.leave_subsection();
    }

    /** Split "A/B/Entry" into ({A, B}, Entry). */
    std::pair<std::vector<std::string>, std::string>
    split_path(const std::string &path)
    {
      std::vector<std::string> parts;
      std::stringstream        s(path);
      std::string              piece;
      while (std::getline(s, piece, '/'))
        parts.push_back(text::trim(piece));
      const std::string entry = parts.back();
      parts.pop_back();
      return {parts, entry};
    }

  } // namespace

  const std::vector<std::pair<std::string, std::string>> &
  ModelInput::named_sections()
  {
    static const std::vector<std::pair<std::string, std::string>> sections = {
        {"Bodies", "Body"},
        {"Amplitudes", "Amplitude"},
        {"Boundary conditions", "Boundary condition"},
        {"Loads", "Load"},
        {"Probes", "Probe"},
        {"Stations", "Station"},
        {"Joints", "Joint"}};
    return sections;
  }

  void
  ModelInput::declare(ParameterHandler &prm, const std::vector<std::vector<std::string>> &names)
  {
    std::string analyses, analyses_doc;
    for (const auto &type : analysis_types())
      {
        analyses += (analyses.empty() ? "" : "|") + type.name;
        analyses_doc += " " + type.name + ": " + type.description + ".";
      }
    prm.declare_entry(
        "Analysis", "Transient", Patterns::Selection(analyses), "What to compute." + analyses_doc);
    for (const auto &type : analysis_types())
      type.declare_parameters(prm);
    prm.declare_entry("Bodies",
                      "",
                      Patterns::Anything(),
                      "Names of the flexible bodies; each has a 'subsection Body NAME'. Every "
                      "volume physical group of the mesh must belong to one body.");
    prm.declare_entry("Amplitudes",
                      "",
                      Patterns::Anything(),
                      "Names of amplitude curves; each has a 'subsection Amplitude NAME'.");
    prm.declare_entry("Boundary conditions",
                      "",
                      Patterns::Anything(),
                      "Names of prescribed displacements; each has a 'subsection Boundary "
                      "condition NAME'.");
    prm.declare_entry(
        "Loads", "", Patterns::Anything(), "Names of loads; each has a 'subsection Load NAME'.");
    prm.declare_entry("Probes",
                      "",
                      Patterns::Anything(),
                      "Names of probe points; each has a 'subsection Probe NAME'.");
    prm.declare_entry("Stations",
                      "",
                      Patterns::Anything(),
                      "Names of stress stations; each has a 'subsection Station NAME'.");
    prm.declare_entry(
        "Joints", "", Patterns::Anything(), "Names of joints; each has a 'subsection Joint NAME'.");

    MeshParameters::declare(prm);

    DiscretizationParameters::declare(prm);

    TimeIntegrationParameters::declare(prm);

    NewtonParameters::declare(prm);

    LinearSolverParameters::declare(prm);

    InitialConditionParameters::declare(prm);

    OutputParameters::declare(prm);

    ModelComponents::declare(prm, names);
  }

  void
  ModelInput::print_parameters(std::ostream &out)
  {
    ParameterHandler                      prm;
    std::vector<std::vector<std::string>> names(named_sections().size(), {"NAME"});
    declare(prm, names);
    prm.print_parameters(out, ParameterHandler::Description);
  }

  ModelInput::ModelInput(const std::string &file, const std::vector<std::string> &overrides)
      : input_file(file)
  {
    check_input(std::filesystem::exists(file), "input file '" + file + "' does not exist");
    input_dir = std::filesystem::path(file).parent_path().string();

    std::vector<std::pair<std::string, std::string>> sets;
    for (const auto &o : overrides)
      {
        const auto eq = o.find('=');
        check_input(eq != std::string::npos && eq > 0,
                    "--set '" + o + "': expected \"Subsection/Entry=value\"");
        sets.emplace_back(text::trim(o.substr(0, eq)), text::trim(o.substr(eq + 1)));
      }
    const auto apply = [&](ParameterHandler &handler, const bool lists_only) {
      for (const auto &[path, value] : sets)
        {
          const auto [sections, entry] = split_path(path);
          if (lists_only && !sections.empty())
            continue;
          const std::string what    = file + ": --set \"" + path + "=" + value + "\": ";
          std::size_t       entered = 0;
          try
            {
              for (const auto &section : sections)
                {
                  handler.enter_subsection(section);
                  ++entered;
                }
              bool declared = true;
              try
                {
                  handler.get(entry);
                }
              catch (const std::exception &)
                {
                  declared = false;
                }
              if (declared)
                handler.set(entry, value);
              leave(handler, entered);
              if (!declared && !lists_only)
                throw InputError(what + "no such entry" + migration_hint(path + " " + value));
            }
          catch (const InputError &)
            {
              throw;
            }
          catch (const std::exception &e)
            {
              leave(handler, entered);
              if (!lists_only)
                throw InputError(what + "the value does not fit the entry (" + user_message(e) +
                                 ")" + migration_hint(path + " " + value));
            }
        }
    };

    // Pass 1: the name lists only.
    std::vector<std::vector<std::string>> names(named_sections().size());
    {
      ParameterHandler lists;
      declare(lists, names);
      try
        {
          std::ifstream in(file);
          lists.parse_input(in, file, "", /*skip_undefined*/ true);
        }
      catch (const std::exception &e)
        {
          throw InputError(file + ": " + user_message(e) + migration_hint(user_message(e)));
        }
      // Sections of the file's own lists stay declared when --set shortens a list, so the
      // file still parses; only the names listed after the overrides are used.
      // A list names each part once, in the file and after --set.
      const auto listed = [&](const std::size_t k) {
        const auto            list = text::split(lists.get(named_sections()[k].first));
        std::set<std::string> unique;
        for (const auto &name : list)
          check_input(unique.insert(name).second,
                      file + ": '" + named_sections()[k].first + "' lists a name twice (" + name +
                          ")");
        return list;
      };
      for (std::size_t k = 0; k < named_sections().size(); ++k)
        names[k] = listed(k);
      apply(lists, true);
      for (std::size_t k = 0; k < named_sections().size(); ++k)
        for (const auto &name : listed(k))
          if (std::find(names[k].begin(), names[k].end(), name) == names[k].end())
            names[k].push_back(name);
    }

    // Pass 2: everything, strictly.
    declare(prm, names);
    try
      {
        std::ifstream in(file);
        prm.parse_input(in, file, "", /*skip_undefined*/ false);
      }
    catch (const std::exception &e)
      {
        throw InputError(file + ": " + user_message(e) + migration_hint(user_message(e)));
      }
    apply(prm, false);
  }

  std::string
  ModelInput::get(const std::string &path) const
  {
    const auto [sections, entry] = split_path(path);
    enter(prm, sections);
    const std::string value = prm.get(entry);
    leave(prm, sections.size());
    return value;
  }

  double
  ModelInput::get_double(const std::string &path) const
  {
    return text::parse_double(get(path), input_file + ": " + path);
  }

  int
  ModelInput::get_integer(const std::string &path) const
  {
    return static_cast<int>(get_double(path));
  }

  bool
  ModelInput::get_bool(const std::string &path) const
  {
    const std::string v = get(path);
    return v == "true" || v == "yes" || v == "1";
  }

  std::vector<std::string>
  ModelInput::get_list(const std::string &path) const
  {
    return text::split(get(path));
  }

  std::string
  ModelInput::get_path(const std::string &path) const
  {
    const std::string value = get(path);
    if (value.empty() || std::filesystem::path(value).is_absolute())
      return value;
    return (std::filesystem::path(input_dir) / value).lexically_normal().string();
  }

  void
  ModelInput::write_effective(const std::string &file) const
  {
    if (!is_root_process(MPI_COMM_WORLD))
      return;
    std::ofstream out(file);
    prm.print_parameters(out, ParameterHandler::PRM);
  }
} // namespace flexmbd
