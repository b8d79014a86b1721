#include <flexmbd/kinematics/kinematics_kernel.h>
#include <flexmbd/postprocessing/multibody_history_source.h>

#include <cmath>

namespace flexmbd
{
  MultibodyHistorySource::MultibodyHistorySource(const MultibodySystem &system,
                                                 std::vector<Probe>     probes,
                                                 std::vector<Station>   stations)
      : system(system)
      , probes(std::move(probes))
      , stations(std::move(stations))
  {
    for (unsigned int j = 0; j < system.joints().size(); ++j)
      if (system.joints()[j].is_driven())
        driven.push_back(j);
  }

  double
  MultibodyHistorySource::driver_moment(const unsigned int i) const
  {
    return system.drive_moment(driven[i], current->lambda);
  }

  EnergyAccount
  MultibodyHistorySource::energies() const
  {
    const MultibodyState &s = *current;
    EnergyAccount         e;
    e.external_work       = s.external_work;
    e.kinetic             = system.kinetic_energy(s.q, s.v);
    e.internal            = system.strain_energy(s.q, s.time, &s.v, &s.lambda);
    e.damping_dissipation = s.damping_dissipation;
    return e;
  }

  HistorySource::ProbeValue
  MultibodyHistorySource::probe(const unsigned int i) const
  {
    // x = R + A (X - X0 + Phi eta), v = R' + A (omega x (X - X0 + Phi eta) + Phi eta').
    const MultibodyState &s      = *current;
    const auto           &bodies = system.bodies();
    const auto           &p      = probes[i];
    const auto           &pose   = s.q[p.body];
    const unsigned int    o      = system.offset(p.body);
    Tensor<1, 3>          local, local_rate, omega, Rdot;
    for (unsigned int d = 0; d < 3; ++d)
      {
        omega[d] = s.v[o + 3 + d];
        Rdot[d]  = s.v[o + d];
      }
    // A face moves with its interface coordinates (with their second-order part, if any).
    const dealii::FullMatrix<double> &modes =
        p.face >= 0 ? bodies[p.body].interfaces()[p.face].translation_jacobian(pose.eta) : p.modes;
    local = p.face >= 0 ? bodies[p.body].interfaces()[p.face].offset +
                              bodies[p.body].interfaces()[p.face].translation(pose.eta)
                        : p.X - bodies[p.body].origin();
    for (unsigned int d = 0; d < 3; ++d)
      for (unsigned int k = 0; k < modes.n(); ++k)
        {
          if (p.face < 0)
            local[d] += modes(d, k) * pose.eta[k];
          local_rate[d] += modes(d, k) * s.v[o + 6 + k];
        }
    ProbeValue value;
    value.position     = pose.R + pose.A * local;
    value.displacement = value.position - p.X;
    value.velocity     = Rdot + pose.A * (cross_product_3d(omega, local) + local_rate);
    return value;
  }

  double
  MultibodyHistorySource::station_von_mises(const unsigned int i) const
  {
    // Small strain in the frame: the von Mises stress of the modal stress is invariant.
    const auto &st     = stations[i];
    double      vm_max = 0.0;
    if (st.body < 0)
      return vm_max;
    const auto &eta = current->q[st.body].eta;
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
        vm_max = std::max(vm_max, von_mises_stress(sigma));
      }
    return vm_max;
  }

  HistorySource::JointValue
  MultibodyHistorySource::joint(const unsigned int j) const
  {
    // The force on face a is -lambda of the point equations; dropped equations carry no
    // multiplier (0).
    const MultibodyState &s      = *current;
    const auto           &bodies = system.bodies();
    const auto           &joint  = system.joints()[j];
    double                lambda[5];
    for (unsigned int r = 0; r < 5; ++r)
      {
        const int k = system.kept_row(j, r);
        lambda[r]   = k >= 0 ? s.lambda[k] : 0.0;
      }
    JointValue value;
    value.angle       = joint.angle(bodies, s.q);
    value.gap         = joint.gap(bodies, s.q);
    value.tilt        = joint.tilt(bodies, s.q);
    value.force       = Tensor<1, 3>({-lambda[0], -lambda[1], -lambda[2]});
    value.tilt_moment = std::hypot(lambda[3], lambda[4]);
    return value;
  }
} // namespace flexmbd
