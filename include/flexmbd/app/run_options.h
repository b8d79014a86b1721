#pragma once

namespace flexmbd
{
  /** How `flexmbd run` runs an analysis (the command line's options). */
  struct RunOptions
  {
    bool restart = false; ///< --restart: continue from the newest checkpoint
  };
} // namespace flexmbd
