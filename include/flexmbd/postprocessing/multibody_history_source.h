#pragma once

#include <deal.II/lac/full_matrix.h>

#include <flexmbd/multibody/multibody_state.h>
#include <flexmbd/multibody/multibody_system.h>
#include <flexmbd/postprocessing/history_source.h>

#include <vector>

namespace flexmbd
{
  /**
   * The history quantities of a multibody model, the same as an FE model's: probes (a face's
   * mean point or a material point) recovered from the frame and the modes, von Mises at the
   * stations from the modal stress shapes, and per joint the relative angle, the gap, the tilt,
   * the reaction force on face a and the moment that keeps the axes aligned (from the
   * multipliers), and the driving moments of the motion drivers.
   */
  class MultibodyHistorySource : public HistorySource
  {
  public:
    struct Probe
    {
      unsigned int               body = 0;
      int                        face = -1; ///< an interface, or -1: a material point
      Tensor<1, 3>               X;         ///< reference position
      dealii::FullMatrix<double> modes;     ///< point: 3 x n displacement per mode
    };
    struct Station
    {
      int                        body = -1; ///< -1: on a rigid body (no stress)
      dealii::FullMatrix<double> modal;     ///< n x 6 n_samples: stress shapes of the modes
    };

    MultibodyHistorySource(const MultibodySystem &system,
                           std::vector<Probe>     probes,
                           std::vector<Station>   stations);

    /** The state the next row is computed from (kept by reference). */
    void
    set_state(const MultibodyState &state)
    {
      current = &state;
    }

    double
    time() const override
    {
      return current->time;
    }
    EnergyAccount
    energies() const override;
    ProbeValue
    probe(unsigned int i) const override;
    double
    station_von_mises(unsigned int i) const override;
    JointValue
    joint(unsigned int i) const override;
    /** The driving moment of the @p i-th driven joint (MultibodySystem::drive_moment). */
    double
    driver_moment(unsigned int i) const override;

  private:
    const MultibodySystem    &system;
    std::vector<Probe>        probes;
    std::vector<Station>      stations;
    std::vector<unsigned int> driven; ///< the driven joints, in joint order
    const MultibodyState     *current = nullptr;
  };
} // namespace flexmbd
