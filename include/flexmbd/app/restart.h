#pragma once

#include <flexmbd/app/run_options.h>
#include <flexmbd/base/checkpoint.h>
#include <flexmbd/base/interruption.h>
#include <flexmbd/postprocessing/frame_schedule.h>
#include <flexmbd/postprocessing/model_history.h>
#include <flexmbd/postprocessing/run_info.h>
#include <flexmbd/postprocessing/vtu_writer.h>

#include <string>
#include <utility>
#include <vector>

namespace flexmbd
{
  /**
   * Checkpoints seen from an analysis (doc/outputs.md): which model wrote one, and finding
   * the one to restart from.
   */
  namespace restart
  {
    /** What identifies the model a checkpoint belongs to: (what, value) pairs, such as
     *  ("DoFs", "3528"); a restart refuses a checkpoint whose identity differs. */
    using Identity = std::vector<std::pair<std::string, std::string>>;

    void
    put_identity(Checkpoint &checkpoint, const Identity &identity);

    /**
     * The newest checkpoint in @p directory, checked against @p identity: an InputError
     * naming @p prm_file when there is none, or when it was written by another model (saying
     * what differs).
     */
    Checkpoint
    read(const std::string &prm_file, const std::string &directory, const Identity &identity);

    /** The analysis' part of a checkpoint: @p identity, the history's bookkeeping and, with
     *  a VTU series (@p vtu not null), its frames and the next frame time. */
    void
    save_outputs(Checkpoint          &checkpoint,
                 const Identity      &identity,
                 const ModelHistory  &history,
                 const VtuWriter     *vtu,
                 const FrameSchedule &frames);

    /** A restart: the VTU frames and the next frame time back from @p checkpoint (a series the
     *  checkpoint has none of starts afresh). */
    void
    load_frames(const Checkpoint &checkpoint, VtuWriter &vtu, FrameSchedule &frames);

    /** run_info.json "interrupted", then the Interrupted again with @p prm_file and how to
     *  continue in its message. */
    [[noreturn]] void
    report_interruption(RunInfo           &info,
                        double             time_reached,
                        const std::string &prm_file,
                        const Interrupted &interruption);

    /** The `#` line a restarted history.csv gets: when, from which checkpoint, which process. */
    std::string
    history_note(const Checkpoint &checkpoint);

    /** An InputError naming @p prm_file when @p options ask for a restart of @p analysis
     *  (the .prm's Analysis value), which has no time loop to continue. */
    void
    refuse(const RunOptions &options, const std::string &prm_file, const std::string &analysis);

    /** What to type to continue an interrupted run of @p prm_file. */
    std::string
    how_to_continue(const std::string &prm_file);
  } // namespace restart
} // namespace flexmbd
