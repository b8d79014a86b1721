#include <flexmbd/app/history_input.h>
#include <flexmbd/base/input_error.h>
#include <flexmbd/base/text.h>

#include <algorithm>

namespace flexmbd
{
  namespace history_input
  {
    namespace
    {
      /** Probe @p name's Chord: the indices of its two other probes (or none). */
      std::vector<unsigned int>
      chord_of(const ModelInput &input, const std::string &name)
      {
        const auto                probe_names = input.get_list("Probes");
        const std::string         ctx         = input.file() + ": Probe " + name;
        std::vector<unsigned int> chord;
        for (const auto &other : input.get_list("Probe " + name + "/Chord"))
          {
            const auto it = std::find(probe_names.begin(), probe_names.end(), other);
            check_input(it != probe_names.end() && other != name,
                        ctx + "/Chord: '" + other + "' is not another probe");
            chord.push_back(it - probe_names.begin());
          }
        check_input(chord.empty() || (chord.size() == 2 && chord[0] != chord[1]),
                    ctx + "/Chord: name exactly two other probes");
        return chord;
      }
    } // namespace

    HistoryLayout
    layout(const ModelInput               &input,
           const std::vector<std::string> &joints,
           const std::vector<std::string> &drivers)
    {
      HistoryLayout l;
      l.probes = input.get_list("Probes");
      for (const auto &p : l.probes)
        l.chords.push_back(chord_of(input, p));
      l.stations = input.get_list("Stations");
      l.joints   = joints;
      l.drivers  = drivers;
      return l;
    }

    std::vector<StressStation>
    build_stations(const ModelInput &input, const SolidModel &solid)
    {
      const std::string          file = input.file();
      std::vector<StressStation> stations;
      for (const auto &name : input.get_list("Stations"))
        {
          const std::string s   = "Station " + name + "/";
          const std::string ctx = file + ": Station " + name;
          try
            {
              stations.emplace_back(
                  solid,
                  name,
                  dealii::Point<3>(text::parse_point(input.get(s + "Point"), ctx + "/Point")),
                  text::parse_point(input.get(s + "Axis"), ctx + "/Axis"),
                  text::parse_point(input.get(s + "Up"), ctx + "/Up"),
                  input.get_double(s + "Half width"),
                  input.get_double(s + "Half height"),
                  input.get_integer(s + "Samples per side"));
            }
          catch (const InputError &e)
            {
              throw InputError(file + ": " + e.what());
            }
        }
      return stations;
    }

    std::vector<std::string>
    provenance(const ModelInput               &input,
               const std::string              &mesh_file,
               const std::vector<std::string> &extra)
    {
      std::vector<std::string> lines = {"flexmbd " + std::string(FLEXMBD_VERSION),
                                        "input: " + input.file(),
                                        "mesh: " + mesh_file};
      lines.insert(lines.end(), extra.begin(), extra.end());
      lines.push_back("units: the model's (mm, t, s -> N, MPa, mJ in the examples)");
      return lines;
    }
  } // namespace history_input
} // namespace flexmbd
