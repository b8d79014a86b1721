#include <flexmbd/postprocessing/fe_history_source.h>

namespace flexmbd
{
  FeHistorySource::FeHistorySource(const SolidModel                                  &model,
                                   std::vector<Probe>                                 probes,
                                   std::vector<StressStation>                         stations,
                                   std::vector<std::shared_ptr<const RevoluteJoint>>  joints,
                                   std::vector<std::shared_ptr<const RotationDriver>> drivers)
      : model(model)
      , probes(std::move(probes))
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

  void
  FeHistorySource::begin_row() const
  {
    // The fields of the mesh: a substructure's nodes at the motion of its coordinates.
    for (FieldVector *w : {&u, &v, &u_stress})
      if (w->size() != model.n_dofs())
        model.initialize_vector(*w);
    v = 0.0;
    model.mesh_fields(state->u, state->v, u, v, &u_stress);
    for (FieldVector *w : {&u, &v, &u_stress})
      w->update_ghost_values();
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
  FeHistorySource::probe_value(const Probe &p, const FieldVector &field) const
  {
    // A face probe's face need not be a coupling's (whose DoFs every rank holds as ghosts):
    // its mean comes from the owners (collective, like the point probe's value()).
    return p.point ? p.point->value(field) : p.face->translation_over_ranks(field);
  }

  HistorySource::ProbeValue
  FeHistorySource::probe(const unsigned int i) const
  {
    ProbeValue value;
    value.displacement = probe_value(probes[i], u);
    value.velocity     = probe_value(probes[i], v);
    value.position     = probes[i].X + value.displacement;
    return value;
  }

  double
  FeHistorySource::station_von_mises(const unsigned int i) const
  {
    return stations[i].von_mises(u_stress);
  }

  HistorySource::JointValue
  FeHistorySource::joint(const unsigned int i) const
  {
    const auto &j = *joints[i];
    JointValue  value;
    value.angle       = j.relative_angle(u);
    value.force       = j.reaction_force(u);
    value.gap         = j.gap(u);
    value.tilt        = j.tilt(u);
    value.tilt_moment = j.reaction_moment(u);
    return value;
  }

  double
  FeHistorySource::driver_moment(const unsigned int i) const
  {
    return drivers[i]->moment(state->time, u);
  }
} // namespace flexmbd
