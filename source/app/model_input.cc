#include <deal.II/base/exceptions.h>

#include <flexmbd/app/analysis_registry.h>
#include <flexmbd/app/model_input.h>
#include <flexmbd/app/parameters/discretization_parameters.h>
#include <flexmbd/app/parameters/initial_conditions_parameters.h>
#include <flexmbd/app/parameters/linear_solver_parameters.h>
#include <flexmbd/app/parameters/mesh_parameters.h>
#include <flexmbd/app/parameters/newton_parameters.h>
#include <flexmbd/app/parameters/output_parameters.h>
#include <flexmbd/app/parameters/time_integration_parameters.h>
#include <flexmbd/app/parameters/vector_pattern.h>
#include <flexmbd/base/input_error.h>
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

    void
    declare_body(ParameterHandler &prm)
    {
      prm.declare_entry("Physical group",
                        "",
                        Patterns::Anything(),
                        "Name of the volume physical group in the mesh that is this body; "
                        "empty: the body's own name.");
      prm.declare_entry("Material model",
                        "St. Venant-Kirchhoff",
                        Patterns::Selection("St. Venant-Kirchhoff|Neo-Hookean"),
                        "Hyperelastic law (doc/theory.md, Eqs. 4-5).");
      prm.declare_entry(
          "Young's modulus", "70000", Patterns::Double(0), "E (MPa in the mm-t-s system), > 0.");
      prm.declare_entry("Poisson's ratio", "0.29", Patterns::Double(-1, 0.5), "nu, in (-1, 0.5).");
      prm.declare_entry("Density",
                        "7.8e-9",
                        Patterns::Double(0),
                        "Mass density (t/mm^3 in the mm-t-s system), > 0.");
      prm.declare_entry("Multibody model",
                        "Reduced",
                        Patterns::Selection("Reduced|Rigid"),
                        "Multibody schemes: Reduced, a Craig-Bampton body in a floating frame; "
                        "Rigid, mass, centre and inertia integrated from its mesh.");
      prm.declare_entry("Reduced model file",
                        "",
                        Patterns::Anything(),
                        "Reduced: the body's reduced-model file (doc/formats.md), relative to "
                        "the .prm; it must have been reduced from the same mesh and material "
                        "with every face the joints, moments and face probes use as an "
                        "interface. Empty: reduce the body at the start of the run (subsection "
                        "Reduction's shift and modal damping) and write BODY.rom.h5 in the "
                        "output directory.");
      prm.declare_entry("Number of normal modes",
                        "4",
                        Patterns::Integer(0),
                        "Reduced, when reduced in the run: N fixed-interface modes besides the "
                        "6 per interface constraint modes (6 of those become the frame's rigid "
                        "motion; 6 x interfaces - 6 + N flexible modes).");
    }

    void
    declare_amplitude(ParameterHandler &prm)
    {
      prm.declare_entry("Type",
                        "Constant",
                        Patterns::Selection("Constant|Step|Smooth step|Table|Sum"),
                        "Constant: A = Value. Step: 3x^2 - 2x^3 and Smooth step: "
                        "10x^3 - 15x^4 + 6x^5, with x = (t - Start time)/(End time - Start "
                        "time), from Start value to End value. Table: piecewise linear from a "
                        "CSV file of 'time, value' rows. Sum: a linear combination of other "
                        "amplitudes (Terms).");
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
      prm.declare_entry("Terms",
                        "",
                        Patterns::Anything(),
                        "Sum: comma-separated 'coefficient*NAME' terms, e.g. '1*UP, -1*DOWN'.");
    }

    void
    declare_boundary_condition(ParameterHandler &prm)
    {
      prm.declare_entry("Face",
                        "",
                        Patterns::Anything(),
                        "Surface physical group where the displacement is prescribed.");
      prm.declare_entry("Components",
                        "x, y, z",
                        Patterns::MultipleSelection("x|y|z"),
                        "Which displacement components are prescribed (subset of x, y, z).");
      prm.declare_entry("Values",
                        "0; 0; 0",
                        Patterns::Anything(),
                        "Three expressions in x, y, z (reference coordinates) and t, separated "
                        "by ';': the prescribed displacement (length), times the amplitude.");
      prm.declare_entry("Amplitude",
                        "",
                        Patterns::Anything(),
                        "Name of an amplitude that scales Values; empty: 1.");
    }

    void
    declare_load(ParameterHandler &prm)
    {
      prm.declare_entry("Type",
                        "Traction",
                        Patterns::Selection("Traction|Body force|Gravity|Moment"),
                        "Traction: force per reference area on Face (MPa), dead. Body force: "
                        "force per reference volume on Body (N/mm^3), dead. Gravity: an "
                        "acceleration (mm/s^2) times the density, on Body. Moment: a moment "
                        "about the direction of Vector, of magnitude |Vector| (N mm), on Face, "
                        "working through the face's rotation angle (it turns with the face).");
      prm.declare_entry("Face", "", Patterns::Anything(), "Traction: surface physical group.");
      prm.declare_entry("Body",
                        "",
                        Patterns::Anything(),
                        "Body force, Gravity: the body's name; empty: every body.");
      prm.declare_entry("Vector", "0, 0, 0", vector_pattern(), "The load vector, x, y, z.");
      prm.declare_entry("Amplitude",
                        "",
                        Patterns::Anything(),
                        "Name of an amplitude that scales the load; empty: 1.");
    }

    void
    declare_probe(ParameterHandler &prm)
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
    declare_joint(ParameterHandler &prm)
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
                        "by a rotational penalty kappa I_zeta; history.csv gets NAME_drive_moment "
                        "(the driving moment on the first body, force length).");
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
    declare_station(ParameterHandler &prm)
    {
      prm.declare_entry("Point",
                        "0, 0, 0",
                        vector_pattern(),
                        "Centre of the cross-section (reference coordinates).");
      prm.declare_entry("Axis", "1, 0, 0", vector_pattern(), "Bar axis: the section's normal.");
      prm.declare_entry("Up",
                        "0, 0, 1",
                        vector_pattern(),
                        "A direction in the section giving its second side (not parallel to "
                        "Axis).");
      prm.declare_entry("Half width",
                        "5",
                        Patterns::Double(0),
                        "Half the section's extent along Up x Axis (length).");
      prm.declare_entry(
          "Half height", "5", Patterns::Double(0), "Half the section's extent along Up (length).");
      prm.declare_entry("Samples per side",
                        "5",
                        Patterns::Integer(1, 50),
                        "Grid of n x n sample points over the section; history.csv gets NAME_vm, "
                        "the largest von Mises stress among them.");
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

    const std::vector<void (*)(ParameterHandler &)> declarers = {&declare_body,
                                                                 &declare_amplitude,
                                                                 &declare_boundary_condition,
                                                                 &declare_load,
                                                                 &declare_probe,
                                                                 &declare_station,
                                                                 &declare_joint};
    for (std::size_t k = 0; k < named_sections().size(); ++k)
      for (const auto &name : names[k])
        {
          prm.enter_subsection(named_sections()[k].second + " " + name);
          declarers[k](prm);
          prm.leave_subsection();
        }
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
      for (std::size_t k = 0; k < named_sections().size(); ++k)
        {
          names[k] = text::split(lists.get(named_sections()[k].first));
          std::set<std::string> unique(names[k].begin(), names[k].end());
          check_input(unique.size() == names[k].size(),
                      file + ": '" + named_sections()[k].first + "' lists a name twice");
        }
      apply(lists, true);
      for (std::size_t k = 0; k < named_sections().size(); ++k)
        for (const auto &name : text::split(lists.get(named_sections()[k].first)))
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
    std::ofstream out(file);
    prm.print_parameters(out, ParameterHandler::PRM);
  }
} // namespace flexmbd
