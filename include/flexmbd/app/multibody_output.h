#pragma once

#include <flexmbd/multibody/multibody_state.h>
#include <flexmbd/multibody/multibody_system.h>
#include <flexmbd/postprocessing/history_writer.h>

#include <memory>
#include <string>
#include <vector>

namespace flexmbd
{
  /**
   * history.csv of a multibody run, column for column the one of the FE runs (ModelOutput):
   * energies, probes (a face's mean point or a material point, recovered from the frame and
   * the modes) with chord deflections, von Mises at the stations from the modal stress shapes,
   * and per joint the relative angle, the gap, the tilt, the reaction force on face a and the
   * moment that keeps the axes aligned (from the multipliers).
   */
  class MultibodyOutput
  {
  public:
    struct Probe
    {
      std::string               name;
      unsigned int              body = 0;
      int                       face = -1; ///< an interface, or -1: a material point
      Tensor<1, 3>              X;         ///< reference position
      FullMatrix<double>        modes;     ///< point: 3 x n displacement per mode
      std::vector<unsigned int> chord;
    };
    struct Station
    {
      std::string        name;
      int                body = -1; ///< -1: on a rigid body (no stress)
      FullMatrix<double> modal;     ///< n x 6 n_samples: stress shapes of the flexible modes
    };

    MultibodyOutput(const MultibodySystem          &system,
                    std::vector<Probe>              probes,
                    std::vector<Station>            stations,
                    const std::string              &file,
                    const std::vector<std::string> &provenance);

    void
    write_row(const MultibodyState &state);

    double
    last_row_time() const
    {
      return last_time;
    }

  private:
    const MultibodySystem         &system;
    std::vector<Probe>             probes;
    std::vector<Station>           stations;
    std::vector<double>            joint_angles;
    std::unique_ptr<HistoryWriter> history;
    double                         last_time = -1.0;
  };
} // namespace flexmbd
