#include <flexmbd/app/history_input.h>
#include <flexmbd/base/input_error.h>
#include <flexmbd/base/text.h>
#include <flexmbd/postprocessing/field_sampler.h>

#include <algorithm>
#include <ctime>
#include <optional>
#include <sstream>

#include <unistd.h>

namespace flexmbd
{
  namespace history_input
  {
    namespace
    {
      /** Probe @p probe's Chord: the indices of its two other probes (or none). */
      std::string
      point_text(const dealii::Tensor<1, 3> &p)
      {
        std::ostringstream s;
        s << p[0] << ", " << p[1] << ", " << p[2];
        return s.str();
      }

      std::vector<unsigned int>
      chord_of(const std::string                  &file,
               const std::vector<std::string>     &probe_names,
               const std::vector<ProbeParameters> &probes,
               const ProbeParameters              &probe)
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
        check_input(chord.empty() || chord.size() == 2,
                    ctx + "/Chord: name exactly two other probes (got " +
                        std::to_string(chord.size()) + ")");
        if (chord.empty())
          return chord;
        check_input(chord[0] != chord[1],
                    ctx + "/Chord: names probe " + probe.chord[0] +
                        " twice; a chord needs two different probes");
        // Two probes at one reference point give a chord without a direction (a face probe's
        // point is only known on the mesh, and is not compared here).
        const ProbeParameters &a = probes[chord[0]], &b = probes[chord[1]];
        check_input(!a.face.empty() || !b.face.empty() ||
                        (a.point - b.point).norm() > 1e-12 * std::max(1.0, a.point.norm()),
                    ctx + "/Chord: probes " + a.name + " and " + b.name +
                        " are at the same point (" + point_text(a.point) +
                        "); the chord through them has no direction");
        return chord;
      }

      /** Probe @p probe's Rotating frame: its joint's driven rotation about the joint's axis
       *  through the reference point of the joint's Face (or none). */
      std::optional<RotatingFrame>
      frame_of(const std::string        &file,
               const FiniteElementModel &model,
               const ProbeParameters    &probe)
      {
        if (probe.rotating_frame.empty())
          return std::nullopt;
        const std::string ctx    = file + ": Probe " + probe.name + "/Rotating frame";
        const auto       &joints = model.components().joints;
        const auto it = std::find_if(joints.begin(), joints.end(), [&](const JointParameters &j) {
          return j.name == probe.rotating_frame;
        });
        std::vector<std::string> names;
        for (const auto &j : joints)
          names.push_back(j.name);
        check_input(it != joints.end(),
                    ctx + ": '" + probe.rotating_frame + "' is not a joint (Joints = " +
                        (names.empty() ? std::string("none") : text::join(names, ", ")) + ")");
        check_input(!it->driver_amplitude.empty(),
                    ctx + ": Joint " + it->name +
                        " has no motion driver (give it a Driver amplitude and a Driven "
                        "rotation); the frame turns with the driver's prescribed angle");
        const double value     = it->driven_rotation;
        const auto   amplitude = model.amplitude(it->driver_amplitude,
                                               file + ": Joint " + it->name + "/Driver amplitude");
        return RotatingFrame(
            model.face_reference_point(it->face, file + ": Joint " + it->name + "/Face"),
            it->axis,
            [value, amplitude](const double t) { return value * amplitude->value(t); });
      }
    } // namespace

    HistoryLayout
    layout(const std::string              &file,
           const FiniteElementModel       &model,
           const std::vector<std::string> &joints,
           const std::vector<std::string> &drivers)
    {
      const ModelComponents &parts = model.components();
      HistoryLayout          l;
      l.probes = parts.probe_names();
      for (const auto &p : parts.probes)
        {
          l.chords.push_back(chord_of(file, l.probes, parts.probes, p));
          l.frames.push_back(frame_of(file, model, p));
        }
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
            // The centre first, so that a Point outside the bodies is reported as such (the
            // section's samples would fail at a corner of it).
            const FieldSampler centre(
                solid, dealii::Point<3>(s.point), "Station " + s.name + "/Point");
            check_input(!solid.is_rigid(centre.body()),
                        "Station " + s.name +
                            "/Point: it lies in a rigid body (Model = Rigid), which has no "
                            "stress to report");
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
            const std::string message = e.what();
            throw InputError(file + ": " + message +
                             (message.find("/Point") == std::string::npos &&
                                      message.find("not inside any body") != std::string::npos
                                  ? " (a sample point of the section: Half width and Half "
                                    "height reach outside the body)"
                                  : ""));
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
