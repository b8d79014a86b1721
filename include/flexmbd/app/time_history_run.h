#pragma once

#include <flexmbd/app/parameters/output_parameters.h>
#include <flexmbd/app/parameters/time_integration_parameters.h>
#include <flexmbd/app/restart.h>
#include <flexmbd/app/run_options.h>
#include <flexmbd/base/checkpoint.h>
#include <flexmbd/postprocessing/frame_schedule.h>
#include <flexmbd/postprocessing/model_history.h>
#include <flexmbd/postprocessing/run_info.h>
#include <flexmbd/postprocessing/vtu_writer.h>
#include <flexmbd/time_integration/time_loop.h>

#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace flexmbd
{
  class SolidModel;

  /**
   * What every run over time does around its integration, once for the transient FE and the
   * multibody analyses (doc/outputs.md): with --restart, the newest checkpoint read and checked
   * against the model's identity; history.csv opened (or resumed, cut back to the
   * checkpoint); the VTU series and its frame times (resumed too); the checkpoints' outputs
   * part; and run_info.json through "running", then "completed", "failed" (the last good
   * history row kept, the time reached) or "interrupted" (how to continue).
   *
   * Use: construct (reads the checkpoint), open_outputs(), fill info(), integrate(), set the
   * closing entries, complete(). Not copied: the checkpointing refers to this.
   */
  class TimeHistoryRun
  {
  public:
    /** The TimeLoop's settings from the .prm's Time integration and Output: to @p end_time
     *  from @p initial_increment, cutbacks down to @p minimum_increment (s). */
    static TimeLoop::Parameters
    loop_parameters(const TimeIntegrationParameters &time,
                    const OutputParameters          &output,
                    double                           initial_increment,
                    double                           minimum_increment);

    /** A run of @p prm_file writing to @p directory; with options.restart, the newest
     *  checkpoint there, refused unless it matches @p identity. */
    TimeHistoryRun(const std::string &prm_file,
                   const std::string &directory,
                   const RunOptions  &options,
                   restart::Identity  identity);

    TimeHistoryRun(const TimeHistoryRun &) = delete;
    TimeHistoryRun &
    operator=(const TimeHistoryRun &) = delete;

    /** The checkpoint to continue from; null: a fresh run. */
    const Checkpoint *
    restart_from() const
    {
      return checkpoint.get();
    }

    /**
     * history.csv (with @p provenance above its header, or resumed from the checkpoint) and,
     * when @p vtu_interval > 0, the VTU series of @p solid's mesh with a frame every
     * @p vtu_interval (s).
     */
    void
    open_outputs(ModelHistory                   &history,
                 const std::vector<std::string> &provenance,
                 const SolidModel               &solid,
                 double                          vtu_interval);

    /** Whether a VTU frame is due at @p time (then it is taken: write it to vtu()). */
    bool
    frame_due(double time);

    VtuWriter &
    vtu()
    {
      return *vtu_writer;
    }

    /** Where the TimeLoop's checkpoints go and the outputs' part of them. */
    const TimeLoop::Checkpointing &
    checkpointing() const
    {
      return checkpoint_settings;
    }

    /** run_info.json's entries so far. */
    RunInfo &
    info()
    {
      return run_info;
    }

    /**
     * run_info.json "running", then @p integration. An Interrupted is reported
     * ("interrupted", how to continue) and thrown on; a SolverError leaves the last good
     * history row and "failed" with @p time_reached (s), and is thrown on unchanged.
     */
    void
    integrate(const std::function<void()> &integration, const double &time_reached);

    /** The checkpoints @p loop wrote and their wall seconds, into run_info.json. */
    void
    record_checkpoints(const TimeLoop &loop);

    /** run_info.json "completed". */
    void
    complete() const;

  private:
    std::string                 prm_file;
    restart::Identity           identity;
    std::unique_ptr<Checkpoint> checkpoint;
    ModelHistory               *history = nullptr;
    std::unique_ptr<VtuWriter>  vtu_writer;
    FrameSchedule               frames;
    TimeLoop::Checkpointing     checkpoint_settings;
    RunInfo                     run_info;
  };
} // namespace flexmbd
