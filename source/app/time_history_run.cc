#include <flexmbd/app/time_history_run.h>
#include <flexmbd/base/input_error.h>
#include <flexmbd/base/interruption.h>

namespace flexmbd
{
  TimeLoop::Parameters
  TimeHistoryRun::loop_parameters(const TimeIntegrationParameters &time,
                                  const OutputParameters          &output,
                                  const double                     initial_increment,
                                  const double                     minimum_increment)
  {
    TimeLoop::Parameters lp;
    lp.end_time            = time.end_time;
    lp.initial_increment   = initial_increment;
    lp.output_interval     = output.output_interval;
    lp.progress_interval   = output.progress_interval;
    lp.minimum_increment   = minimum_increment;
    lp.checkpoint_interval = output.checkpoint_interval;
    return lp;
  }

  TimeHistoryRun::TimeHistoryRun(const std::string &prm_file,
                                 const std::string &directory,
                                 const RunOptions  &options,
                                 restart::Identity  identity)
      : prm_file(prm_file)
      , identity(std::move(identity))
      , run_info(directory + "/run_info.json")
  {
    if (options.restart)
      checkpoint = std::make_unique<Checkpoint>(restart::read(prm_file, directory, this->identity));
    checkpoint_settings.directory = directory;
  }

  void
  TimeHistoryRun::open_outputs(ModelHistory                   &model_history,
                               const std::vector<std::string> &provenance,
                               const SolidModel               &solid,
                               const double                    vtu_interval)
  {
    history                = &model_history;
    const std::string &dir = checkpoint_settings.directory;
    if (checkpoint)
      history->resume(dir + "/history.csv", *checkpoint, restart::history_note(*checkpoint));
    else
      {
        history->open(dir + "/history.csv", provenance);
        Checkpoint::discard_all(dir);
      }
    frames = FrameSchedule(vtu_interval);
    if (vtu_interval > 0.0)
      {
        vtu_writer = std::make_unique<VtuWriter>(solid, dir);
        if (checkpoint)
          restart::load_frames(*checkpoint, *vtu_writer, frames);
      }
    checkpoint_settings.save = [this](Checkpoint &c) {
      restart::save_outputs(c, identity, *history, vtu_writer.get(), frames);
    };
  }

  bool
  TimeHistoryRun::frame_due(const double time)
  {
    return vtu_writer && frames.take(time);
  }

  void
  TimeHistoryRun::integrate(const std::function<void()> &integration, const double &time_reached)
  {
    if (checkpoint)
      run_info.set("restarted_from", checkpoint->file());
    run_info.write("running");
    try
      {
        integration();
      }
    catch (const Interrupted &e)
      {
        restart::report_interruption(run_info, time_reached, prm_file, e);
      }
    catch (const SolverError &e)
      {
        history->write_last_good_row();
        run_info.set("time_reached", time_reached);
        run_info.write("failed", e.what());
        throw;
      }
  }

  void
  TimeHistoryRun::record_checkpoints(const TimeLoop &loop)
  {
    run_info.set("checkpoints", loop.n_checkpoints());
    run_info.set("checkpoint_seconds", loop.checkpoint_seconds());
  }

  void
  TimeHistoryRun::complete() const
  {
    run_info.write("completed");
  }
} // namespace flexmbd
