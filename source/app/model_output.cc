#include <flexmbd/app/model_output.h>
#include <flexmbd/base/input_error.h>
#include <flexmbd/base/text.h>

#include <algorithm>
#include <cmath>

namespace flexmbd
{
  using namespace dealii;

  ModelOutput::ModelOutput(const ModelInput                                         &input,
                           const SolidModel                                         &solid,
                           const PhysicalNames                                      &names,
                           const std::vector<std::shared_ptr<const RevoluteJoint>>  &joints,
                           const std::vector<std::shared_ptr<const RotationDriver>> &drivers,
                           const std::string                                        &dir,
                           const std::string                                        &mesh_file)
      : joints(joints)
      , drivers(drivers)
      , joint_angles(joints.size(), 0.0)
  {
    const std::string file        = input.file();
    const auto        probe_names = input.get_list("Probes");
    for (const auto &name : probe_names)
      {
        const std::string s   = "Probe " + name + "/";
        const std::string ctx = file + ": Probe " + name;
        Probe             p;
        p.name                 = name;
        const std::string face = input.get(s + "Face");
        if (face.empty())
          {
            p.X     = text::parse_point(input.get(s + "Point"), ctx + "/Point");
            p.point = std::make_unique<FieldSampler>(solid, Point<3>(p.X), ctx);
          }
        else
          {
            p.face = solid.make_attachment(
                face, names.tag(face, 2, ctx + "/Face"), Tensor<1, 3>({0, 0, 1}));
            p.X = p.face->reference_point();
          }
        p.chord = chord_of(input, name);
        probes.push_back(std::move(p));
      }
    stations = build_stations(input, solid);
    std::vector<std::string> station_names, joint_names, driver_names;
    std::vector<bool>        has_chord;
    for (const auto &p : probes)
      has_chord.push_back(!p.chord.empty());
    for (const auto &st : stations)
      station_names.push_back(st.name());
    for (const auto &j : joints)
      joint_names.push_back(j->name());
    for (const auto &d : drivers)
      driver_names.push_back(d->name());
    const auto columns =
        history_columns(probe_names, has_chord, station_names, joint_names, driver_names);
    history = std::make_unique<HistoryWriter>(
        dir + "/history.csv",
        std::vector<std::string>{"flexmbd " + std::string(FLEXMBD_VERSION),
                                 "input: " + file,
                                 "mesh: " + mesh_file,
                                 "units: the model's (mm, t, s -> N, MPa, mJ in the examples)"},
        columns);
    vtu_interval = input.get_double("Output/VTU interval");
    if (vtu_interval > 0.0)
      vtu = std::make_unique<VtuWriter>(solid, dir);
  }

  std::vector<std::string>
  ModelOutput::history_columns(const std::vector<std::string> &probes,
                               const std::vector<bool>        &has_chord,
                               const std::vector<std::string> &stations,
                               const std::vector<std::string> &joints,
                               const std::vector<std::string> &drivers)
  {
    std::vector<std::string> columns = {
        "time", "W_ext", "E_kin", "E_int", "E_joint", "E_visc", "E_damp", "E_total"};
    for (const auto &p : probes)
      for (const char *q : {"_ux", "_uy", "_uz", "_vx", "_vy", "_vz"})
        columns.push_back(p + q);
    for (unsigned int i = 0; i < probes.size(); ++i)
      if (has_chord[i])
        columns.push_back(probes[i] + "_defl");
    for (const auto &s : stations)
      columns.push_back(s + "_vm");
    for (const auto &j : joints)
      for (const char *q : {"_angle", "_gap", "_tilt", "_Fx", "_Fy", "_Fz", "_Mtilt"})
        columns.push_back(j + q);
    for (const auto &d : drivers)
      columns.push_back(d + "_drive_moment");
    return columns;
  }

  std::vector<unsigned int>
  ModelOutput::chord_of(const ModelInput &input, const std::string &name)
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

  double
  ModelOutput::chord_deflection(const Tensor<1, 3> &x,
                                const Tensor<1, 3> &x1,
                                const Tensor<1, 3> &x2)
  {
    const double cx = x2[0] - x1[0], cy = x2[1] - x1[1];
    return (cx * (x[1] - x1[1]) - cy * (x[0] - x1[0])) / std::hypot(cx, cy);
  }

  std::vector<StressStation>
  ModelOutput::build_stations(const ModelInput &input, const SolidModel &solid)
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
                Point<3>(text::parse_point(input.get(s + "Point"), ctx + "/Point")),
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

  void
  ModelOutput::write_row(const IntegrationState &state, const EnergyAccount &e)
  {
    last_time               = state.time;
    std::vector<double> row = {state.time,
                               e.external_work,
                               e.kinetic,
                               e.internal,
                               e.joint,
                               e.viscous_dissipation,
                               e.damping_dissipation,
                               e.total()};
    for (const auto &p : probes)
      {
        const Tensor<1, 3> u = p.value(state.u), v = p.value(state.v);
        row.insert(row.end(), {u[0], u[1], u[2], v[0], v[1], v[2]});
      }
    for (const auto &p : probes)
      if (!p.chord.empty())
        {
          const auto position = [&](const Probe &q) { return q.X + q.value(state.u); };
          row.push_back(chord_deflection(
              position(p), position(probes[p.chord[0]]), position(probes[p.chord[1]])));
        }
    for (const auto &s : stations)
      row.push_back(s.von_mises(state.u));
    for (unsigned int k = 0; k < joints.size(); ++k)
      {
        // Unwrap: the joint turns by less than pi between two output rows.
        const double raw = joints[k]->relative_angle(state.u);
        joint_angles[k] +=
            std::remainder(raw - std::remainder(joint_angles[k], 2 * M_PI), 2 * M_PI);
        const Tensor<1, 3> F = joints[k]->reaction_force(state.u);
        row.insert(row.end(),
                   {joint_angles[k],
                    joints[k]->gap(state.u),
                    joints[k]->tilt(state.u),
                    F[0],
                    F[1],
                    F[2],
                    joints[k]->reaction_moment(state.u)});
      }
    for (const auto &d : drivers)
      row.push_back(d->moment(state.time, state.u));
    history->write_row(row);
  }

  void
  ModelOutput::write_frame_if_due(const IntegrationState &state)
  {
    if (vtu && state.time >= next_vtu - 1e-9 * vtu_interval)
      {
        vtu->write(state.time, state.u, state.v);
        while (next_vtu <= state.time + 1e-9 * vtu_interval)
          next_vtu += vtu_interval;
      }
  }
} // namespace flexmbd
