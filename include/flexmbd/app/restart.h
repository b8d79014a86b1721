#pragma once

#include <flexmbd/base/checkpoint.h>

#include <string>
#include <utility>
#include <vector>

namespace flexmbd
{
  /** How `flexmbd run` runs an analysis (the command line's options). */
  struct RunOptions
  {
    bool restart = false; ///< --restart: continue from the newest checkpoint
  };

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

    /** The `#` line a restarted history.csv gets: when, from which checkpoint, which process. */
    std::string
    history_note(const Checkpoint &checkpoint);

    /** What to type to continue an interrupted run of @p prm_file. */
    std::string
    how_to_continue(const std::string &prm_file);
  } // namespace restart
} // namespace flexmbd
