#include <flexmbd/app/history_input.h>
#include <flexmbd/app/multibody_analysis.h>
#include <flexmbd/app/multibody_fields.h>
#include <flexmbd/app/solver_hints.h>
#include <flexmbd/app/time_history_run.h>
#include <flexmbd/base/input_error.h>
#include <flexmbd/base/wall_clock.h>
#include <flexmbd/multibody/multibody_hht.h>
#include <flexmbd/multibody/multibody_hht_stepper.h>

#include <chrono>
#include <cmath>
#include <iomanip>

namespace flexmbd
{
  using namespace dealii;

  void
  MultibodyAnalysis::declare_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("Multibody");
    prm.declare_entry("Relative tolerance",
                      "1e-8",
                      Patterns::Double(0),
                      "Multibody BDF: IDA's relative error tolerance.");
    prm.declare_entry("Absolute tolerance",
                      "1e-8",
                      Patterns::Double(0),
                      "Multibody BDF: IDA's absolute tolerance on positions (length), Euler "
                      "parameters and modal coordinates; velocities get 1000 x this.");
    prm.declare_entry(
        "Maximum order", "5", Patterns::Integer(1, 5), "Multibody BDF: the highest BDF order.");
    prm.declare_entry("Newton tolerance",
                      "1e-9",
                      Patterns::Double(0),
                      "Multibody HHT: Newton stops when beta h^2 |da| and the constraint "
                      "violation are below this (length, rad).");
    prm.declare_entry("Maximum iterations",
                      "10",
                      Patterns::Integer(1),
                      "Multibody HHT: Newton iterations per step (with a fresh iteration matrix "
                      "once more if the kept one fails); a step that does not converge is "
                      "halved and retried, down to Time integration/Minimum increment.");
    prm.declare_entry("Redundancy tolerance",
                      "1e-9",
                      Patterns::Double(0),
                      "A joint equation whose Jacobian row, less its part in the span of the "
                      "rows before it, is below this x its norm is redundant and dropped "
                      "(found once, at t = 0).");
    prm.leave_subsection();
  }

  MultibodyAnalysis::MultibodyAnalysis(const ModelInput &input, std::ostream &out)
      : input(input)
      , out(out)
      , time(parse_time(input))
      , bdf(time.scheme == TimeIntegrationParameters::Scheme::bdf)
      , model(input, out)
      , output(model.finite_element_model().output_parameters())
  {
    check_input(!bdf || output.output_interval > 0.0,
                input.file() + ": Output/Output interval must be > 0 for Scheme = BDF");
    hht_tolerance = input.get_double("Multibody/Newton tolerance");
    hht_max_iterations =
        static_cast<unsigned int>(input.get_integer("Multibody/Maximum iterations"));
    bdf_parameters.relative_tolerance = input.get_double("Multibody/Relative tolerance");
    bdf_parameters.absolute_tolerance = input.get_double("Multibody/Absolute tolerance");
    bdf_parameters.maximum_order      = input.get_integer("Multibody/Maximum order");
  }

  TimeIntegrationParameters
  MultibodyAnalysis::parse_time(const ModelInput &input)
  {
    const std::string         file = input.file();
    TimeIntegrationParameters time;
    time.parse(input);
    using Scheme = TimeIntegrationParameters::Scheme;
    check_input(time.scheme == Scheme::hht || time.scheme == Scheme::bdf,
                file +
                    ": Time integration/Scheme = " + TimeIntegrationParameters::name(time.scheme) +
                    " is not a multibody integrator: Analysis = Multibody takes HHT or BDF");
    const bool bdf = time.scheme == Scheme::bdf;
    check_input(bdf || !time.automatic_increments,
                file + ": Time integration/Automatic increments: multibody HHT takes fixed "
                       "steps; BDF controls its steps by the error");
    const double end_time = time.end_time;
    const double h        = time.time_step_size;
    check_input(bdf || std::abs(std::lround(end_time / h) * h - end_time) < 1e-9 * end_time,
                file + ": Time integration: multibody HHT needs an End time that is a whole "
                       "number of Time step sizes");
    return time;
  }

  void
  MultibodyAnalysis::integrate(MultibodyState              &state,
                               TimeHistoryRun              &run,
                               const std::function<void()> &write_output)
  {
    RunInfo                 &info     = run.info();
    const MultibodySystem   &system   = model.system();
    const double             end_time = time.end_time;
    const double             interval = output.output_interval;
    MultibodyHHT::Parameters hp;
    hp.alpha          = time.effective_alpha();
    hp.tolerance      = hht_tolerance;
    hp.max_iterations = hht_max_iterations;
    MultibodyHHT hht(system, hp);
    const double misfit = hht.initialize(state);
    if (misfit > 1e-12 * (1.0 + state.v.linfty_norm()))
      out << "  note: the initial velocities violate the joints (|B v0| = " << misfit
          << "); they are replaced by their projection onto the joints' constraints\n";
    // IDA takes its own steps; one increment of the loop is one output interval.
    TimeLoop loop(TimeHistoryRun::loop_parameters(
                      time, output, bdf ? interval : time.time_step_size, time.minimum_increment),
                  out);
    if (bdf)
      {
        MultibodyBDF::Parameters bp = bdf_parameters;
        bp.initial_step             = std::min(time.time_step_size, 1e-5);
        bp.output_interval          = interval;
        MultibodyBDF ida(system, bp, state, end_time);
        loop.run(ida, write_output, &run.checkpointing(), run.restart_from());
        info.set("integrator", "Multibody BDF (SUNDIALS IDA, GGL index 2)");
        info.set("increments", static_cast<double>(ida.n_steps()));
        info.set("jacobians", ida.n_jacobians());
        run.record_checkpoints(loop);
        return;
      }
    MultibodyHHTStepper stepper(hht, state, time.time_step_size);
    loop.run(stepper, write_output, &run.checkpointing(), run.restart_from());
    info.set("integrator", "Multibody HHT (alpha = " + std::to_string(hp.alpha) + ")");
    info.set("increments", loop.n_increments());
    info.set("factorizations", hht.n_factorizations());
    info.set("newton_iterations", hht.n_iterations());
    info.set("cutbacks", loop.n_cutbacks());
    run.record_checkpoints(loop);
  }

  restart::Identity
  MultibodyAnalysis::identity() const
  {
    restart::Identity identity = {{"analysis", "Multibody"}, {"scheme", bdf ? "BDF" : "HHT"}};
    for (const auto &part : model.identity())
      identity.push_back(part);
    return identity;
  }

  void
  MultibodyAnalysis::run(const RunOptions &options)
  {
    const auto                start = std::chrono::steady_clock::now();
    const std::string         file  = input.file();
    const FiniteElementModel &fe    = model.finite_element_model();
    const std::string        &dir   = fe.open_output_directory();
    model.build(dir);
    const MultibodySystem &system = model.system();

    auto           source = model.history_source();
    ModelHistory   history(model.history_layout(), *source);
    TimeHistoryRun scaffold(file, dir, options, identity());
    scaffold.open_outputs(
        history,
        history_input::provenance(input,
                                  fe.mesh_file(),
                                  {std::string("multibody model, ") + (bdf ? "BDF (IDA)" : "HHT")}),
        fe.solid(),
        output.vtu_interval);
    const MultibodyFields fields = model.fields();
    MultibodyState        state  = model.initial_state();
    source->set_state(state);
    const auto write_output = [&]() {
      history.write_row();
      if (scaffold.frame_due(state.time))
        {
          Vector<double> u, v;
          fields.evaluate(state, u, v);
          scaffold.vtu().write(state.time, serial_field(u), serial_field(v));
        }
    };

    RunInfo &info = scaffold.info();
    info.set("model", file);
    info.set("mesh", fe.mesh_file());
    info.set("analysis", "multibody");
    info.set("bodies", static_cast<unsigned int>(system.bodies().size()));
    info.set("velocities", system.n_velocities());
    info.set("constraints", system.n_constraints());
    info.set("redundant_equations", static_cast<unsigned int>(system.redundant_equations().size()));
    double     setup_seconds = 0.0;
    const auto t0            = std::chrono::steady_clock::now();
    try
      {
        scaffold.integrate(
            [&]() {
              setup_seconds = seconds_since(start);
              integrate(state, scaffold, write_output);
            },
            state.time);
      }
    catch (const SolverError &e)
      {
        throw with_hint(
            file,
            e,
            {{SolverFailure::dependent_constraints, " (Multibody/Redundancy tolerance)"},
             {SolverFailure::error_tolerance, " (Multibody/Relative tolerance)"}});
      }
    const double integration_seconds = seconds_since(t0);
    info.set("end_time", state.time);
    info.set("reduction_seconds", model.reduction_seconds());
    info.set("setup_seconds", setup_seconds);
    info.set("integration_seconds", integration_seconds);
    info.set("wall_seconds", seconds_since(start));
    scaffold.complete();
    out << "  done: integration " << std::setprecision(4) << integration_seconds << " s, "
        << seconds_since(start) << " s wall\n";
  }
} // namespace flexmbd
