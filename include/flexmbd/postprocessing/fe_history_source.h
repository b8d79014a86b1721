#pragma once

#include <flexmbd/joints/attachment.h>
#include <flexmbd/joints/revolute_joint.h>
#include <flexmbd/loads/rotation_driver.h>
#include <flexmbd/postprocessing/field_sampler.h>
#include <flexmbd/postprocessing/history_source.h>
#include <flexmbd/postprocessing/stress_station.h>

#include <memory>
#include <vector>

namespace flexmbd
{
  /**
   * The history quantities of an FE model (full fields u, v): probes as material points or
   * face means, von Mises at the stress stations, the penalty/Nitsche joints' measures and
   * reactions, the drivers' moments. The integrator's state and energies are pointed at by
   * set_state() before each row.
   */
  class FeHistorySource : public HistorySource
  {
  public:
    /** A material point (@p point) or a face's mean translation (@p face). */
    struct Probe
    {
      std::shared_ptr<const FieldSampler> point;
      std::shared_ptr<const Attachment>   face;
      Tensor<1, 3>                        X; ///< reference position
    };

    FeHistorySource(const SolidModel                                  &model,
                    std::vector<Probe>                                 probes,
                    std::vector<StressStation>                         stations,
                    std::vector<std::shared_ptr<const RevoluteJoint>>  joints,
                    std::vector<std::shared_ptr<const RotationDriver>> drivers);

    /** The state the next row is computed from (kept by reference). */
    void
    set_state(const IntegrationState &state, const EnergyAccount &energies);

    void
    begin_row() const override;
    double
    time() const override;
    EnergyAccount
    energies() const override;
    ProbeValue
    probe(unsigned int i) const override;
    double
    station_von_mises(unsigned int i) const override;
    JointValue
    joint(unsigned int i) const override;
    double
    driver_moment(unsigned int i) const override;

  private:
    Tensor<1, 3>
    probe_value(const Probe &p, const FieldVector &field) const;

    const SolidModel                                  &model;
    std::vector<Probe>                                 probes;
    std::vector<StressStation>                         stations;
    std::vector<std::shared_ptr<const RevoluteJoint>>  joints;
    std::vector<std::shared_ptr<const RotationDriver>> drivers;
    const IntegrationState                            *state          = nullptr;
    const EnergyAccount                               *energy_account = nullptr;
    mutable FieldVector u, v; ///< the state's fields, ghosted (begin_row())
    /** The field the stresses are recovered from (SolidModel::mesh_fields()), ghosted. */
    mutable FieldVector u_stress;
  };
} // namespace flexmbd
