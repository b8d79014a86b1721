#pragma once

#include <flexmbd/base/checkpoint.h>
#include <flexmbd/postprocessing/history_recorder.h>
#include <flexmbd/postprocessing/history_source.h>
#include <flexmbd/postprocessing/rotating_frame.h>

#include <optional>
#include <string>
#include <vector>

namespace flexmbd
{
  /**
   * The names that make up a model's history.csv (doc/outputs.md): its probes (each with a
   * chord of two other probes, or none; each with a driven joint's rotating frame, or none),
   * stress stations, joints and motion drivers.
   */
  struct HistoryLayout
  {
    std::vector<std::string>               probes;
    std::vector<std::vector<unsigned int>> chords; ///< per probe: two probe indices, or empty
    /** Per probe: the frame of its `Rotating frame` (NAME_frame_u*), or none; may be shorter
     *  than probes (none for the rest). */
    std::vector<std::optional<RotatingFrame>> frames;
    std::vector<std::string>                  stations;
    std::vector<std::string>                  joints;
    std::vector<std::string>                  drivers;
  };

  /**
   * The standard history.csv of every time-dependent analysis, FE or multibody: time, the
   * energies, per probe u and v, a chord deflection per probe with a chord, the displacement
   * in its rotating frame per probe with a frame, per station von Mises, per joint angle
   * (unwrapped), gap, tilt, reaction force and tilt moment, per driver its moment. Each column is
   * registered once here, from a HistorySource.
   */
  class ModelHistory
  {
  public:
    ModelHistory(const HistoryLayout &layout, const HistorySource &source);

    /** Write the header to @p file. */
    void
    open(const std::string &file, const std::vector<std::string> &provenance);

    /** Continue @p file from @p checkpoint (a restart): rows after it are dropped, the
     *  unwrapped joint angles taken back; `# @p note` is appended. */
    void
    resume(const std::string &file, const Checkpoint &checkpoint, const std::string &note);
    /** What the next rows depend on: the file's length, the unwrapped angles, the last time. */
    void
    save(Checkpoint &checkpoint) const;

    /** One row at the source's current state. */
    void
    write_row();

    /** After a failure: a row at the source's state (the last accepted one) unless a row was
     *  written at its time; a value that is not finite leaves the rows so far as the last good
     *  ones. */
    void
    write_last_good_row();

    /** Time of the last row written (-1 before the first). */
    double
    last_row_time() const
    {
      return last_time;
    }

    /** Signed in-plane (x, y) distance of @p x from the line through @p x1 and @p x2. */
    static double
    chord_deflection(const Tensor<1, 3> &x, const Tensor<1, 3> &x1, const Tensor<1, 3> &x2);

    const HistoryRecorder &
    recorder() const
    {
      return columns;
    }

  private:
    const HistorySource      &source;
    HistoryRecorder           columns;
    std::vector<Tensor<1, 3>> positions;    ///< of the probes, in this row
    std::vector<Tensor<1, 3>> references;   ///< the probes' reference positions, in this row
    std::vector<double>       joint_angles; ///< unwrapped
    double                    last_time = -1.0;
  };
} // namespace flexmbd
