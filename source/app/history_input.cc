#include <flexmbd/app/history_input.h>
#include <flexmbd/base/input_error.h>

#include <algorithm>
#include <ctime>

#include <unistd.h>

namespace flexmbd
{
  namespace history_input
  {
    namespace
    {
      /** Probe @p probe's Chord: the indices of its two other probes (or none). */
      std::vector<unsigned int>
      chord_of(const std::string              &file,
               const std::vector<std::string> &probe_names,
               const ProbeParameters          &probe)
      {
        const std::string         ctx = file + ": Probe " + probe.name;
        std::vector<unsigned int> chord;
        for (const auto &other : probe.chord)
          {
            const auto it = std::find(probe_names.begin(), probe_names.end(), other);
            check_input(it != probe_names.end() && other != probe.name,
                        ctx + "/Chord: '" + other + "' is not another probe");
            chord.push_back(it - probe_names.begin());
          }
        check_input(chord.empty() || (chord.size() == 2 && chord[0] != chord[1]),
                    ctx + "/Chord: name exactly two other probes");
        return chord;
      }
    } // namespace

    HistoryLayout
    layout(const std::string              &file,
           const ModelComponents          &parts,
           const std::vector<std::string> &joints,
           const std::vector<std::string> &drivers)
    {
      HistoryLayout l;
      l.probes = parts.probe_names();
      for (const auto &p : parts.probes)
        l.chords.push_back(chord_of(file, l.probes, p));
      for (const auto &s : parts.stations)
        l.stations.push_back(s.name);
      l.joints  = joints;
      l.drivers = drivers;
      return l;
    }

    std::vector<StressStation>
    build_stations(const std::string &file, const ModelComponents &parts, const SolidModel &solid)
    {
      std::vector<StressStation> stations;
      for (const auto &s : parts.stations)
        try
          {
            stations.emplace_back(solid,
                                  s.name,
                                  dealii::Point<3>(s.point),
                                  s.axis,
                                  s.up,
                                  s.half_width,
                                  s.half_height,
                                  s.samples_per_side);
          }
        catch (const InputError &e)
          {
            throw InputError(file + ": " + e.what());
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
      // Which run wrote the file: a rerun into the same folder replaces it whole.
      const std::time_t now = std::time(nullptr);
      char              started[32];
      std::strftime(started, sizeof(started), "%Y-%m-%d %H:%M:%S UTC", std::gmtime(&now));
      lines.push_back("run: started " + std::string(started) + ", process " +
                      std::to_string(::getpid()));
      lines.insert(lines.end(), extra.begin(), extra.end());
      lines.push_back("units: the model's (mm, t, s -> N, MPa, mJ in the examples)");
      return lines;
    }
  } // namespace history_input
} // namespace flexmbd
