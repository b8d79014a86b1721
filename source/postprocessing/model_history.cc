#include <flexmbd/base/input_error.h>
#include <flexmbd/base/text.h>
#include <flexmbd/postprocessing/model_history.h>

#include <cmath>

namespace flexmbd
{
  ModelHistory::ModelHistory(const HistoryLayout &layout, const HistorySource &source)
      : source(source)
      , positions(layout.probes.size())
      , references(layout.probes.size())
      , joint_angles(layout.joints.size(), 0.0)
  {
    columns.add_column("time", "time", [this]() { return this->source.time(); });
    columns.add_columns({"W_ext", "E_kin", "E_int", "E_joint", "E_visc", "E_damp", "E_total"},
                        std::vector<std::string>(7, "energy"),
                        [this](double *v) {
                          const EnergyAccount e = this->source.energies();
                          v[0]                  = e.external_work;
                          v[1]                  = e.kinetic;
                          v[2]                  = e.internal;
                          v[3]                  = e.joint;
                          v[4]                  = e.viscous_dissipation;
                          v[5]                  = e.damping_dissipation;
                          v[6]                  = e.total();
                        });
    for (unsigned int i = 0; i < layout.probes.size(); ++i)
      {
        std::vector<std::string> names;
        for (const char *q : {"_ux", "_uy", "_uz", "_vx", "_vy", "_vz"})
          names.push_back(layout.probes[i] + q);
        columns.add_columns(names,
                            {"length", "length", "length", "velocity", "velocity", "velocity"},
                            [this, i](double *v) {
                              const auto p  = this->source.probe(i);
                              positions[i]  = p.position;
                              references[i] = p.position - p.displacement;
                              for (unsigned int d = 0; d < 3; ++d)
                                {
                                  v[d]     = p.displacement[d];
                                  v[3 + d] = p.velocity[d];
                                }
                            });
      }
    // After all probes: a chord's deflection uses the positions of this row.
    for (unsigned int i = 0; i < layout.probes.size(); ++i)
      if (!layout.chords[i].empty())
        {
          const unsigned int a = layout.chords[i][0], b = layout.chords[i][1];
          columns.add_column(layout.probes[i] + "_defl", "length", [this, i, a, b]() {
            return chord_deflection(positions[i], positions[a], positions[b]);
          });
        }
    // The probe's motion relative to its driven joint's rigid rotation (doc/theory.md, Sec. 6).
    for (unsigned int i = 0; i < layout.frames.size(); ++i)
      if (layout.frames[i])
        {
          std::vector<std::string> names;
          for (const char *q : {"_frame_ux", "_frame_uy", "_frame_uz"})
            names.push_back(layout.probes[i] + q);
          columns.add_columns(names,
                              {"length", "length", "length"},
                              [this, i, frame = *layout.frames[i]](double *v) {
                                const Tensor<1, 3> u = frame.displacement(
                                    positions[i], references[i], this->source.time());
                                for (unsigned int d = 0; d < 3; ++d)
                                  v[d] = u[d];
                              });
        }
    for (unsigned int i = 0; i < layout.stations.size(); ++i)
      columns.add_column(layout.stations[i] + "_vm", "stress", [this, i]() {
        return this->source.station_von_mises(i);
      });
    for (unsigned int k = 0; k < layout.joints.size(); ++k)
      {
        std::vector<std::string> names;
        for (const char *q : {"_angle", "_gap", "_tilt", "_Fx", "_Fy", "_Fz", "_Mtilt"})
          names.push_back(layout.joints[k] + q);
        columns.add_columns(names,
                            {"rad", "length", "rad", "force", "force", "force", "force*length"},
                            [this, k](double *v) {
                              const auto j = this->source.joint(k);
                              // Unwrap: the joint turns by less than pi between two output rows.
                              joint_angles[k] += std::remainder(
                                  j.angle - std::remainder(joint_angles[k], 2 * M_PI), 2 * M_PI);
                              v[0] = joint_angles[k];
                              v[1] = j.gap;
                              v[2] = j.tilt;
                              v[3] = j.force[0];
                              v[4] = j.force[1];
                              v[5] = j.force[2];
                              v[6] = j.tilt_moment;
                            });
      }
    for (unsigned int i = 0; i < layout.drivers.size(); ++i)
      columns.add_column(layout.drivers[i] + "_drive_moment", "force*length", [this, i]() {
        return this->source.driver_moment(i);
      });
  }

  void
  ModelHistory::open(const std::string &file, const std::vector<std::string> &provenance)
  {
    columns.open(file, provenance);
  }

  void
  ModelHistory::resume(const std::string &file, const Checkpoint &c, const std::string &note)
  {
    const auto &angles = c.get("history/joint_angles");
    check_input(angles.size() == joint_angles.size() &&
                    c.text("history/columns") == text::join(columns.column_names(), ","),
                "the checkpoint " + c.file() +
                    " was written with other history columns (probes, stations, joints)");
    joint_angles = angles;
    last_time    = c.number("history/last_time");
    columns.resume(file, static_cast<unsigned long>(c.number("history/bytes")), note);
  }

  void
  ModelHistory::save(Checkpoint &c) const
  {
    c.put("history/bytes", static_cast<double>(columns.bytes_written()));
    c.put("history/joint_angles", joint_angles);
    c.put("history/last_time", last_time);
    c.put_text("history/columns", text::join(columns.column_names(), ","));
  }

  void
  ModelHistory::write_last_good_row()
  {
    if (source.time() <= last_time)
      return;
    try
      {
        write_row();
      }
    catch (const SolverError &)
      {
        // not finite itself: the rows written so far are the last good ones
      }
  }

  void
  ModelHistory::write_row()
  {
    last_time = source.time();
    source.begin_row();
    columns.write_row();
  }

  double
  ModelHistory::chord_deflection(const Tensor<1, 3> &x,
                                 const Tensor<1, 3> &x1,
                                 const Tensor<1, 3> &x2)
  {
    const double cx = x2[0] - x1[0], cy = x2[1] - x1[1];
    return (cx * (x[1] - x1[1]) - cy * (x[0] - x1[0])) / std::hypot(cx, cy);
  }
} // namespace flexmbd
