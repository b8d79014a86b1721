#include <flexmbd/app/restart.h>
#include <flexmbd/base/input_error.h>

#include <ctime>

#include <unistd.h>

namespace flexmbd
{
  namespace restart
  {
    void
    put_identity(Checkpoint &checkpoint, const Identity &identity)
    {
      for (const auto &[what, value] : identity)
        checkpoint.put_text("model/" + what, value);
    }

    Checkpoint
    read(const std::string &prm_file, const std::string &directory, const Identity &identity)
    {
      const std::string file = Checkpoint::newest(directory);
      check_input(!file.empty(),
                  prm_file + ": --restart: there is no checkpoint in " + directory +
                      "/checkpoints (Output directory); run without --restart first");
      Checkpoint checkpoint;
      try
        {
          checkpoint = Checkpoint::read(file);
        }
      catch (const InputError &e)
        {
          throw InputError(prm_file + ": --restart: " + e.what());
        }
      for (const auto &[what, value] : identity)
        {
          const std::string there = checkpoint.text("model/" + what);
          check_input(there == value,
                      prm_file + ": --restart: the checkpoint " + file +
                          " was written by another model: " + what + " is '" + there +
                          "' there and '" + value + "' in " + prm_file);
        }
      return checkpoint;
    }

    void
    save_outputs(Checkpoint          &checkpoint,
                 const Identity      &identity,
                 const ModelHistory  &history,
                 const VtuWriter     *vtu,
                 const FrameSchedule &frames)
    {
      put_identity(checkpoint, identity);
      history.save(checkpoint);
      if (vtu)
        {
          vtu->save(checkpoint);
          checkpoint.put("vtu/next", frames.next_time());
        }
    }

    void
    load_frames(const Checkpoint &checkpoint, VtuWriter &vtu, FrameSchedule &frames)
    {
      if (!checkpoint.has("vtu/next"))
        return;
      vtu.load(checkpoint);
      frames.set_next_time(checkpoint.number("vtu/next"));
    }

    void
    report_interruption(RunInfo           &info,
                        const double       time_reached,
                        const std::string &prm_file,
                        const Interrupted &interruption)
    {
      info.set("time_reached", time_reached);
      info.write("interrupted", interruption.what());
      throw Interrupted(interruption.signal,
                        prm_file + ": " + interruption.what() + "; " + how_to_continue(prm_file));
    }

    std::string
    history_note(const Checkpoint &checkpoint)
    {
      const std::time_t now = std::time(nullptr);
      char              when[32];
      std::strftime(when, sizeof(when), "%Y-%m-%d %H:%M:%S UTC", std::gmtime(&now));
      return "run: restarted " + std::string(when) + " from " + checkpoint.file() +
             " at t = " + std::to_string(checkpoint.number("loop/time")) + " s, process " +
             std::to_string(::getpid());
    }

    void
    refuse(const RunOptions &options, const std::string &prm_file, const std::string &analysis)
    {
      check_input(!options.restart,
                  prm_file + ": --restart continues a transient or multibody run; Analysis = " +
                      analysis + " has no time loop");
    }

    std::string
    how_to_continue(const std::string &prm_file)
    {
      return "continue with: flexmbd run " + prm_file + " --restart (and the same --set options)";
    }
  } // namespace restart
} // namespace flexmbd
