#include <flexmbd/postprocessing/fe_history_source.h>

namespace flexmbd
{
  FeHistorySource::FeHistorySource(std::vector<Probe>                                 probes,
                                   std::vector<StressStation>                         stations,
                                   std::vector<std::shared_ptr<const RevoluteJoint>>  joints,
                                   std::vector<std::shared_ptr<const RotationDriver>> drivers)
      : probes(std::move(probes))
      , stations(std::move(stations))
      , joints(std::move(joints))
      , drivers(std::move(drivers))
  {
  }

  void
  FeHistorySource::set_state(const IntegrationState &s, const EnergyAccount &e)
  {
    state          = &s;
    energy_account = &e;
  }

  double
  FeHistorySource::time() const
  {
    return state->time;
  }

  EnergyAccount
  FeHistorySource::energies() const
  {
    return *energy_account;
  }

  Tensor<1, 3>
  FeHistorySource::probe_value(const Probe &p, const dealii::Vector<double> &field) const
  {
    return p.point ? p.point->value(field) : p.face->translation(field);
  }

  HistorySource::ProbeValue
  FeHistorySource::probe(const unsigned int i) const
  {
    ProbeValue value;
    value.displacement = probe_value(probes[i], state->u);
    value.velocity     = probe_value(probes[i], state->v);
    value.position     = probes[i].X + value.displacement;
    return value;
  }

  double
  FeHistorySource::station_von_mises(const unsigned int i) const
  {
    return stations[i].von_mises(state->u);
  }

  HistorySource::JointValue
  FeHistorySource::joint(const unsigned int i) const
  {
    const auto &j = *joints[i];
    JointValue  value;
    value.angle       = j.relative_angle(state->u);
    value.force       = j.reaction_force(state->u);
    value.gap         = j.gap(state->u);
    value.tilt        = j.tilt(state->u);
    value.tilt_moment = j.reaction_moment(state->u);
    return value;
  }

  double
  FeHistorySource::driver_moment(const unsigned int i) const
  {
    return drivers[i]->moment(state->time, state->u);
  }
} // namespace flexmbd
