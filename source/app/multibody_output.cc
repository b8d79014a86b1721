#include <flexmbd/app/model_output.h>
#include <flexmbd/app/multibody_output.h>
#include <flexmbd/kinematics/kinematics_kernel.h>

#include <cmath>

namespace flexmbd
{
  MultibodyOutput::MultibodyOutput(const MultibodySystem          &system,
                                   std::vector<Probe>              probes_in,
                                   std::vector<Station>            stations_in,
                                   const std::string              &file,
                                   const std::vector<std::string> &provenance)
      : system(system)
      , probes(std::move(probes_in))
      , stations(std::move(stations_in))
      , joint_angles(system.joints().size(), 0.0)
  {
    std::vector<std::string> probe_names, station_names, joint_names;
    std::vector<bool>        has_chord;
    for (const auto &p : probes)
      {
        probe_names.push_back(p.name);
        has_chord.push_back(!p.chord.empty());
      }
    for (const auto &st : stations)
      station_names.push_back(st.name);
    for (const auto &j : system.joints())
      joint_names.push_back(j.name());
    const auto columns =
        ModelOutput::history_columns(probe_names, has_chord, station_names, joint_names, {});
    history = std::make_unique<HistoryWriter>(file, provenance, columns);
  }

  void
  MultibodyOutput::write_row(const MultibodyState &s)
  {
    last_time                    = s.time;
    const double        kinetic  = system.kinetic_energy(s.q, s.v);
    const double        internal = system.strain_energy(s.q);
    std::vector<double> row      = {s.time,
                                    s.external_work,
                                    kinetic,
                                    internal,
                                    0.0,
                                    0.0,
                                    s.damping_dissipation,
                                    kinetic + internal + s.damping_dissipation - s.external_work};

    // Probe positions x and velocities: x = R + A (X - X0 + Phi eta).
    const auto               &bodies = system.bodies();
    std::vector<Tensor<1, 3>> x(probes.size()), u(probes.size());
    for (unsigned int i = 0; i < probes.size(); ++i)
      {
        const auto        &p    = probes[i];
        const auto        &pose = s.q[p.body];
        const unsigned int o    = system.offset(p.body);
        Tensor<1, 3>       local, local_rate, omega, Rdot;
        for (unsigned int d = 0; d < 3; ++d)
          {
            omega[d] = s.v[o + 3 + d];
            Rdot[d]  = s.v[o + d];
          }
        const FullMatrix<double> &modes =
            p.face >= 0 ? bodies[p.body].interfaces()[p.face].translation_modes : p.modes;
        local = p.face >= 0 ? bodies[p.body].interfaces()[p.face].offset
                            : p.X - bodies[p.body].origin();
        for (unsigned int d = 0; d < 3; ++d)
          for (unsigned int k = 0; k < modes.n(); ++k)
            {
              local[d] += modes(d, k) * pose.eta[k];
              local_rate[d] += modes(d, k) * s.v[o + 6 + k];
            }
        x[i]                 = pose.R + pose.A * local;
        u[i]                 = x[i] - p.X;
        const Tensor<1, 3> v = Rdot + pose.A * (cross_product_3d(omega, local) + local_rate);
        row.insert(row.end(), {u[i][0], u[i][1], u[i][2], v[0], v[1], v[2]});
      }
    for (unsigned int i = 0; i < probes.size(); ++i)
      if (!probes[i].chord.empty())
        {
          row.push_back(
              ModelOutput::chord_deflection(x[i], x[probes[i].chord[0]], x[probes[i].chord[1]]));
        }

    // Von Mises from the modal stress shapes (small strain in the frame: invariant).
    for (const auto &st : stations)
      {
        double vm_max = 0.0;
        if (st.body >= 0)
          {
            const auto &eta = s.q[st.body].eta;
            for (unsigned int p = 0; p < st.modal.n() / 6; ++p)
              {
                SymmetricTensor<2, 3> sigma;
                for (unsigned int k = 0; k < eta.size(); ++k)
                  {
                    sigma[0][0] += eta[k] * st.modal(k, 6 * p + 0);
                    sigma[1][1] += eta[k] * st.modal(k, 6 * p + 1);
                    sigma[2][2] += eta[k] * st.modal(k, 6 * p + 2);
                    sigma[0][1] += eta[k] * st.modal(k, 6 * p + 3);
                    sigma[0][2] += eta[k] * st.modal(k, 6 * p + 4);
                    sigma[1][2] += eta[k] * st.modal(k, 6 * p + 5);
                  }
                const double vm = von_mises_stress(sigma);
                vm_max          = std::max(vm_max, vm);
              }
          }
        row.push_back(vm_max);
      }

    // Joints: the force on face a is -lambda of the point equations; dropped equations carry
    // no multiplier (0).
    const auto &joints = system.joints();
    for (unsigned int j = 0; j < joints.size(); ++j)
      {
        const double raw = joints[j].angle(bodies, s.q);
        joint_angles[j] +=
            std::remainder(raw - std::remainder(joint_angles[j], 2 * M_PI), 2 * M_PI);
        double lambda[5];
        for (unsigned int r = 0; r < 5; ++r)
          {
            const int k = system.kept_row(j, r);
            lambda[r]   = k >= 0 ? s.lambda[k] : 0.0;
          }
        row.insert(row.end(),
                   {joint_angles[j],
                    joints[j].gap(bodies, s.q),
                    joints[j].tilt(bodies, s.q),
                    -lambda[0],
                    -lambda[1],
                    -lambda[2],
                    std::hypot(lambda[3], lambda[4])});
      }
    history->write_row(row);
  }
} // namespace flexmbd
