#pragma once

#include <flexmbd/app/model_input.h>
#include <flexmbd/body/solid_model.h>
#include <flexmbd/joints/attachment.h>
#include <flexmbd/joints/revolute_joint.h>
#include <flexmbd/loads/rotation_driver.h>
#include <flexmbd/mesh/physical_names.h>
#include <flexmbd/postprocessing/field_sampler.h>
#include <flexmbd/postprocessing/history_writer.h>
#include <flexmbd/postprocessing/stress_station.h>
#include <flexmbd/postprocessing/vtu_writer.h>
#include <flexmbd/time_integration/integration_state.h>

#include <memory>
#include <string>
#include <vector>

namespace flexmbd
{
  /**
   * What a run writes while it integrates, whatever the integrator (design.md Sec. 6): the
   * history.csv rows (energies, probes with chord deflections, stations, joints, drivers) and
   * the PVD/VTU frames, built by name from the .prm.
   */
  class ModelOutput
  {
  public:
    ModelOutput(const ModelInput                                         &input,
                const SolidModel                                         &solid,
                const PhysicalNames                                      &names,
                const std::vector<std::shared_ptr<const RevoluteJoint>>  &joints,
                const std::vector<std::shared_ptr<const RotationDriver>> &drivers,
                const std::string                                        &directory,
                const std::string                                        &mesh_file);

    /**
     * The history.csv columns (design.md Sec. 6), shared by the FE and the multibody runs:
     * energies, per probe u and v, a deflection per probe with a chord, per station von Mises,
     * per joint angle, gap, tilt, reaction force and tilt moment, per driver its moment.
     */
    static std::vector<std::string>
    history_columns(const std::vector<std::string> &probes,
                    const std::vector<bool>        &has_chord,
                    const std::vector<std::string> &stations,
                    const std::vector<std::string> &joints,
                    const std::vector<std::string> &drivers);

    /** Probe @p name's Chord: the indices of its two other probes (or none). */
    static std::vector<unsigned int>
    chord_of(const ModelInput &input, const std::string &name);

    /** Signed in-plane (x, y) distance of @p x from the line through @p x1 and @p x2. */
    static double
    chord_deflection(const Tensor<1, 3> &x, const Tensor<1, 3> &x1, const Tensor<1, 3> &x2);

    /** The stress stations the .prm names (Stations), checked against the mesh. */
    static std::vector<StressStation>
    build_stations(const ModelInput &input, const SolidModel &solid);

    /** One history row at @p state with the energies @p e. */
    void
    write_row(const IntegrationState &state, const EnergyAccount &e);

    /** A VTU frame when one is due at the state's time. */
    void
    write_frame_if_due(const IntegrationState &state);

    /** Time of the last row written (-1 before the first). */
    double
    last_row_time() const
    {
      return last_time;
    }

  private:
    /** A material point or a face mean; a chord adds the deflection. */
    struct Probe
    {
      std::string                   name;
      std::unique_ptr<FieldSampler> point;
      std::shared_ptr<Attachment>   face;
      Tensor<1, 3>                  X;
      std::vector<unsigned int>     chord;
      Tensor<1, 3>
      value(const Vector<double> &field) const
      {
        return point ? point->value(field) : face->translation(field);
      }
    };

    std::vector<Probe>                                 probes;
    std::vector<StressStation>                         stations;
    std::vector<std::shared_ptr<const RevoluteJoint>>  joints;
    std::vector<std::shared_ptr<const RotationDriver>> drivers;
    std::vector<double>                                joint_angles;
    std::unique_ptr<HistoryWriter>                     history;
    std::unique_ptr<VtuWriter>                         vtu;
    double                                             vtu_interval = 0.0;
    double                                             next_vtu     = 0.0;
    double                                             last_time    = -1.0;
  };
} // namespace flexmbd
