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
        for (const auto &other : input.get_list(s + "Chord"))
          {
            const auto it = std::find(probe_names.begin(), probe_names.end(), other);
            check_input(it != probe_names.end() && other != name,
                        ctx + "/Chord: '" + other + "' is not another probe");
            p.chord.push_back(it - probe_names.begin());
          }
        check_input(p.chord.empty() || p.chord.size() == 2,
                    ctx + "/Chord: name exactly two other probes");
        probes.push_back(std::move(p));
      }
    stations                         = build_stations(input, solid);
    std::vector<std::string> columns = {
        "time", "W_ext", "E_kin", "E_int", "E_joint", "E_visc", "E_damp", "E_total"};
    for (const auto &p : probes)
      for (const char *q : {"_ux", "_uy", "_uz", "_vx", "_vy", "_vz"})
        columns.push_back(p.name + q);
    for (const auto &p : probes)
      if (!p.chord.empty())
        columns.push_back(p.name + "_defl");
    for (const auto &s : stations)
      columns.push_back(s.name() + "_vm");
    for (const auto &j : joints)
      for (const char *q : {"_angle", "_gap", "_tilt", "_Fx", "_Fy", "_Fz", "_Mtilt"})
        columns.push_back(j->name() + q);
    for (const auto &d : drivers)
      columns.push_back(d->name() + "_drive_moment");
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
          // Signed in-plane distance from the line through the chord's two probes.
          const auto         position = [&](const Probe &q) { return q.X + q.value(state.u); };
          const Tensor<1, 3> x        = position(p);
          const Tensor<1, 3> x1       = position(probes[p.chord[0]]);
          const Tensor<1, 3> x2       = position(probes[p.chord[1]]);
          Tensor<1, 3>       c        = x2 - x1;
          c[2]                        = 0.0;
          Tensor<1, 3> r              = x - x1;
          r[2]                        = 0.0;
          row.push_back((c[0] * r[1] - c[1] * r[0]) / c.norm());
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
