#include <deal.II/base/utilities.h>

#include <flexmbd/app/history_input.h>
#include <flexmbd/app/solver_hints.h>
#include <flexmbd/app/transient_analysis.h>
#include <flexmbd/base/communication_clock.h>
#include <flexmbd/base/input_error.h>
#include <flexmbd/base/interruption.h>
#include <flexmbd/base/root_process.h>
#include <flexmbd/base/text.h>
#include <flexmbd/base/wall_clock.h>
#include <flexmbd/time_integration/explicit_stepper.h>
#include <flexmbd/time_integration/implicit_stepper.h>
#include <flexmbd/time_integration/state_checkpoint.h>

#include <algorithm>
#include <chrono>
#include <ctime>
#include <filesystem>
#include <iomanip>

namespace flexmbd
{
  using namespace dealii;

  namespace
  {
    /** A stepper that keeps the energies of the last accepted state for the history. */
    template <typename Integrator>
    class EnergyRecorder : public TimeStepper
    {
    public:
      EnergyRecorder(TimeStepper &stepper, const Integrator &integrator, EnergyAccount &energies)
          : stepper(stepper)
          , integrator(integrator)
          , energies(energies)
      {
      }
      StepReport
      step(const double dt, const double wanted) override
      {
        const StepReport report = stepper.step(dt, wanted);
        if (report.success)
          energies = integrator.energies();
        return report;
      }
      void
      save(Checkpoint &checkpoint) const override
      {
        stepper.save(checkpoint);
      }
      void
      load(const Checkpoint &checkpoint) override
      {
        stepper.load(checkpoint);
        energies = integrator.energies();
      }

    private:
      TimeStepper      &stepper;
      const Integrator &integrator;
      EnergyAccount    &energies;
    };
  } // namespace

  void
  TransientAnalysis::declare_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("Explicit");
    prm.declare_entry("Increment",
                      "Automatic",
                      Patterns::Selection("Automatic|Fixed"),
                      "Central difference: Automatic takes Safety factor x the stable increment "
                      "dt_crit, re-estimated every Refresh interval increments; Fixed takes Time "
                      "integration/Time step size, refused when above dt_crit.");
    prm.declare_entry("Safety factor",
                      "0.9",
                      Patterns::Double(0),
                      "dt = safety factor x dt_crit. Above 1 the scheme is unstable: the run "
                      "goes on with a warning until the energy guard stops it.");
    prm.declare_entry("Stable increment estimate",
                      "Global",
                      Patterns::Selection("Global|Element"),
                      "How omega_max of M_L^-1 K is estimated: Global, a Lanczos upper bound on "
                      "the assembled operator at the current configuration (joint penalties "
                      "included); Element, the largest of the elements' own and the "
                      "couplings' own (more conservative).");
    prm.declare_entry("Refresh interval",
                      "5000",
                      Patterns::Integer(0),
                      "Increments between estimates of dt_crit as the configuration changes; "
                      "0: estimate once at the start.");
    prm.declare_entry("Linear bulk viscosity",
                      "0.06",
                      Patterns::Double(0),
                      "b1 of the bulk-viscosity pressure q = rho L_e eps_vol_dot (b1 c_d - "
                      "b2^2 L_e min(0, eps_vol_dot)) (Abaqus/Explicit's default 0.06); its "
                      "dissipation is E_visc.");
    prm.declare_entry("Quadratic bulk viscosity",
                      "1.2",
                      Patterns::Double(0),
                      "b2 of the bulk-viscosity pressure (Abaqus/Explicit's default 1.2); acts "
                      "in compression only.");
    prm.declare_entry("Force kernel",
                      "Automatic",
                      Patterns::Selection("Automatic|Scalar|SSE2|AVX2|AVX-512"),
                      "The code of the internal-force sweep. Automatic: the widest SIMD path the "
                      "processor running the program has (AVX-512, AVX2 or SSE2: 8, 4 or 2 cells "
                      "at once), chosen at run time; Scalar: deal.II's MatrixFree one cell at a "
                      "time (the reference). All give the same forces to round-off. "
                      "Geometrically linear models always run Scalar. run_info.json names the "
                      "path that ran (explicit_force_kernel).");
    prm.declare_entry("Mass scaling target increment",
                      "0",
                      Patterns::Double(0),
                      "If > 0: fixed mass scaling; every element whose own stable increment is "
                      "below this (s) gets its lumped mass scaled so that it reaches it. The "
                      "added mass is printed and written to run_info.json. 0: off.");
    prm.declare_entry(
        "Energy guard",
        "0.1",
        Patterns::Double(0),
        "Stop the run (exit 3, outputs kept) when |E_total - E_total(0)| exceeds this fraction "
        "of the largest energy put in (initial energy, max |W_ext|): the signature "
        "of an unstable increment.");
    prm.leave_subsection();
  }

  TransientAnalysis::TransientAnalysis(const ModelInput &input, std::ostream &out)
      : input(input)
      , out(out)
      , model(input)
      , output(model.output_parameters())
  {
    const std::string file = input.file();
    time.parse(input);
    newton.parse(input);
    check_input(time.scheme != TimeIntegrationParameters::Scheme::bdf,
                file + ": Time integration/Scheme = BDF is for Analysis = Multibody; a "
                       "transient FE analysis takes HHT, Newmark, Static or Central difference");
    explicit_scheme = time.scheme == TimeIntegrationParameters::Scheme::central_difference;
    check_input(explicit_scheme || !time.automatic_increments ||
                    (time.minimum_increment > 0.0 &&
                     time.minimum_increment <= time.time_step_size &&
                     time.time_step_size <= time.maximum_increment),
                file + ": Time integration: automatic increments need 0 < Minimum increment <= "
                       "Time step size <= Maximum increment");
    parse_explicit();
    for (const auto &body : model.components().bodies)
      if (body.rigid_in_transient)
        {
          check_input(!explicit_scheme,
                      file + ": Body " + body.name +
                          "/Model: Rigid is for the implicit schemes (its nodes follow four "
                          "masters, whose mass is not diagonal); with Central difference use "
                          "Model = Finite elements");
        }
    for (const auto &body : model.components().bodies)
      check_input(!body.substructure_in_transient || !explicit_scheme,
                  file + ": Body " + body.name +
                      "/Model: Substructure is for the implicit schemes so far (its mass over "
                      "its coordinates is not diagonal); with Central difference use Model = "
                      "Finite elements");
    substructures = std::make_unique<TransientSubstructures>(input, model, out);
    if (explicit_scheme)
      for (const auto &joint : model.components().joints)
        check_input(!joint.nitsche,
                    file + ": Joint " + joint.name +
                        "/Enforcement: Nitsche is for the implicit schemes (its multiplier "
                        "comes from the face stress, not from a stable penalty); with Central "
                        "difference use Enforcement = Penalty");
    model.add_couplings();
    state = model.initial_state();
    build_outputs();
  }

  void
  TransientAnalysis::parse_explicit()
  {
    const std::string s                   = "Explicit/";
    explicit_settings.bulk.linear         = input.get_double(s + "Linear bulk viscosity");
    explicit_settings.bulk.quadratic      = input.get_double(s + "Quadratic bulk viscosity");
    explicit_settings.mass_scaling_target = input.get_double(s + "Mass scaling target increment");
    explicit_settings.integrator.safety_factor = input.get_double(s + "Safety factor");
    explicit_settings.integrator.global_estimate =
        input.get(s + "Stable increment estimate") == "Global";
    explicit_settings.integrator.energy_guard  = input.get_double(s + "Energy guard");
    explicit_settings.stepper.fixed            = input.get(s + "Increment") == "Fixed";
    explicit_settings.stepper.fixed_increment  = time.time_step_size;
    explicit_settings.stepper.refresh_interval = input.get_integer(s + "Refresh interval");
    try
      {
        explicit_settings.force_kernel = resolve_force_kernel(
            parse_choice(force_kernel_path_names, input.get(s + "Force kernel")));
      }
    catch (const InputError &e)
      {
        throw InputError(input.file() + ": " + s + "Force kernel: " + e.what());
      }
    check_input(explicit_settings.integrator.safety_factor > 0.0,
                input.file() + ": Explicit/Safety factor must be > 0 (got " +
                    input.get(s + "Safety factor") + ")");
    check_input(explicit_settings.integrator.energy_guard > 0.0,
                input.file() + ": Explicit/Energy guard must be > 0 (got " +
                    input.get(s + "Energy guard") + ")");
  }

  void
  TransientAnalysis::build_outputs()
  {
    const SolidModel        &solid = model.solid();
    std::vector<std::string> joint_names, driver_names;
    for (const auto &j : model.joints())
      joint_names.push_back(j->name());
    for (const auto &d : model.drivers())
      driver_names.push_back(d->name());
    const HistoryLayout layout =
        history_input::layout(input.file(), model, joint_names, driver_names);

    std::vector<FeHistorySource::Probe> probes;
    for (const auto &probe : model.components().probes)
      {
        const std::string      ctx = input.file() + ": Probe " + probe.name;
        FeHistorySource::Probe p;
        if (probe.face.empty())
          {
            p.X     = probe.point;
            p.point = std::make_shared<FieldSampler>(solid, Point<3>(p.X), ctx + "/Point");
          }
        else
          {
            p.face = solid.make_attachment(
                probe.face, model.face_tag(probe.face, ctx + "/Face"), Tensor<1, 3>({0, 0, 1}));
            p.X = p.face->reference_point();
          }
        probes.push_back(std::move(p));
      }
    history_source = std::make_unique<FeHistorySource>(
        solid,
        std::move(probes),
        history_input::build_stations(input.file(), model.components(), solid),
        model.joints(),
        model.drivers());
    history_source->set_state(state, energies);
    history = std::make_unique<ModelHistory>(layout, *history_source);
  }

  void
  TransientAnalysis::write_outputs()
  {
    history->write_row();
    if (scaffold->frame_due(state.time))
      scaffold->vtu().write(state.time, state.u, state.v);
  }

  restart::Identity
  TransientAnalysis::identity() const
  {
    const SolidModel        &solid = model.solid();
    std::vector<std::string> bodies;
    for (const auto &[name, id] : model.body_ids())
      bodies.push_back(name);
    return {{"analysis", "Transient"},
            {"scheme", TimeIntegrationParameters::name(time.scheme)},
            {"mesh", std::filesystem::path(model.mesh_file()).filename().string()},
            {"cells", std::to_string(model.triangulation().n_global_active_cells())},
            {"element", "FE_Q(" + std::to_string(solid.degree()) + ")^3"},
            {"DoFs", std::to_string(solid.n_dofs())},
            {"bodies", text::join(bodies)}};
  }

  void
  TransientAnalysis::run(const RunOptions &options)
  {
    const auto         wall_start = std::chrono::steady_clock::now();
    const std::clock_t cpu_start  = std::clock();
    const std::string  file       = input.file();
    const std::string &dir        = model.open_output_directory();
    scaffold = std::make_unique<TimeHistoryRun>(file, dir, options, identity());
    if (scaffold->restart_from())
      {
        // Refused before the history and the VTU record are cut back to the checkpoint.
        try
          {
            state_checkpoint::check_ranks(
                *scaffold->restart_from(), "state/", model.solid().communicator());
          }
        catch (const InputError &e)
          {
            throw InputError(file + ": --restart: " + e.what());
          }
      }
    const SolidModel &solid = model.solid();
    substructures->save_reduced(dir);
    scaffold->open_outputs(*history,
                           history_input::provenance(input, model.mesh_file(), {}),
                           solid,
                           output.vtu_interval);

    RunInfo &info = scaffold->info();
    info.set("model", file);
    info.set("mesh", model.mesh_file());
    info.set("cells", model.triangulation().n_global_active_cells());
    info.set("element", "FE_Q(" + std::to_string(solid.degree()) + ")^3");
    info.set("formulation", to_string(solid.kinematic_formulation()));
    info.set("dofs", solid.n_dofs());
    if (!substructures->empty())
      info.set("substructures", text::join(substructures->bodies()));
    scaffold->integrate(
        [&]() {
          if (explicit_scheme)
            run_explicit(info, scaffold->restart_from());
          else
            run_implicit(info, scaffold->restart_from());
        },
        state.time);
    const double wall = seconds_since(wall_start);
    info.set("wall_seconds", wall);
    info.set("cpu_seconds", double(std::clock() - cpu_start) / CLOCKS_PER_SEC);
    info.set("assembly_seconds", solid.assembly_seconds);
    info.set("solver_seconds", solid.solver_seconds);
    record_ranks(info);
    scaffold->complete();
    out << "  done: " << state.time << " s" << std::setprecision(4) << ", " << wall << " s wall\n";
  }

  void
  TransientAnalysis::record_ranks(RunInfo &info) const
  {
    // Per rank, gathered (collective): what each owns, how long it waited in exchanges, and
    // its peak memory (the process's high-water mark, libraries included).
    const MPI_Comm comm  = model.solid().communicator();
    const auto     owned = model.solid().dof_handler().n_locally_owned_dofs();
    unsigned int   cells = 0;
    for (const auto &cell : model.triangulation().active_cell_iterators())
      cells += cell->is_locally_owned() ? 1 : 0;
    Utilities::System::MemoryStats memory;
    Utilities::System::get_memory_stats(memory);
    const std::vector<double> mine  = {double(owned),
                                       double(cells),
                                       CommunicationClock::seconds(),
                                       memory.VmHWM / 1024.0,
                                       double(model.solid().n_ghost_dofs())};
    const auto                ranks = is_distributed(comm) ? Utilities::MPI::gather(comm, mine, 0)
                                                           : std::vector<std::vector<double>>{mine};
    info.set("mpi_ranks", double(is_distributed(comm) ? Utilities::MPI::n_mpi_processes(comm) : 1));
    if (ranks.empty())
      return; // a rank other than 0: it writes no run_info.json
    const auto column = [&](const unsigned int k) {
      std::vector<double> values;
      for (const auto &r : ranks)
        values.push_back(r[k]);
      return values;
    };
    info.set("rank_owned_dofs", column(0));
    info.set("rank_owned_cells", column(1));
    info.set("rank_communication_seconds", column(2));
    info.set("rank_peak_memory_MiB", column(3));
    info.set("rank_ghost_dofs", column(4));
    info.set("communication_seconds", ranks[0][2]);
  }

  void
  TransientAnalysis::run_loop(TimeLoop          &loop,
                              TimeStepper       &stepper,
                              const Checkpoint  *restart_from,
                              const SolverHints &hints)
  {
    try
      {
        loop.run(
            stepper, [this]() { write_outputs(); }, &scaffold->checkpointing(), restart_from);
      }
    catch (const SolverError &e)
      {
        throw with_hint(input.file(), e, hints);
      }
  }

  void
  TransientAnalysis::run_implicit(RunInfo &info, const Checkpoint *restart_from)
  {
    ImplicitIntegrator::Parameters ip;
    ip.scheme          = time.scheme == TimeIntegrationParameters::Scheme::newmark
                             ? ImplicitIntegrator::Scheme::newmark
                         : time.scheme == TimeIntegrationParameters::Scheme::static_loading
                             ? ImplicitIntegrator::Scheme::static_loading
                             : ImplicitIntegrator::Scheme::hht;
    ip.alpha           = time.hht_alpha;
    ip.spectral_radius = time.spectral_radius;
    ip.beta            = time.newmark_beta;
    ip.gamma           = time.newmark_gamma;
    if (newton.matrix_free_residual && !newton.solver.full_newton)
      model.solid().setup_residual_sweep();
    ImplicitIntegrator integrator(ip, newton.solver, model.solid(), out);
    info.set("integrator", integrator.describe());
    const LinearSolver &solver = model.solid().linear_solver();
    info.set("linear_solver", LinearSolver::name(solver.type()));
    info.set("linear_solver_choice", solver.is_automatic() ? "automatic" : "set");
    out << "  integrator  " << integrator.describe() << '\n';
    out << "  linear solver  " << solver.describe() << '\n';
    if (integrator.is_static())
      state.v = 0.0;
    integrator.initialize(state);
    energies = integrator.energies();

    ImplicitStepper::Parameters sp;
    sp.automatic         = time.automatic_increments;
    sp.minimum_increment = time.minimum_increment;
    sp.maximum_increment = time.maximum_increment;
    sp.error_tolerance   = time.error_tolerance;
    sp.fixed_increment   = time.time_step_size;
    ImplicitStepper                    stepper(integrator, state, sp);
    EnergyRecorder<ImplicitIntegrator> recording(stepper, integrator, energies);

    TimeLoop loop(
        TimeHistoryRun::loop_parameters(time, output, time.time_step_size, time.minimum_increment),
        out);
    run_loop(loop,
             recording,
             restart_from,
             {{SolverFailure::minimum_increment,
               " (Time integration/Minimum increment; with fixed increments a failed increment "
               "is halved down to it)"}});
    info.set("end_time", state.time);
    info.set("increments", loop.n_increments());
    info.set("newton_iterations", loop.n_iterations());
    info.set("max_newton_iterations_per_increment", loop.max_iterations_per_increment());
    info.set("cutbacks", loop.n_cutbacks());
    const LinearSolver &linear_solver = model.solid().linear_solver();
    info.set("factorizations", linear_solver.n_factorizations());
    info.set("factorization_seconds", linear_solver.factorization_seconds());
    info.set("linear_solve_seconds", linear_solver.solve_seconds());
    if (linear_solver.is_iterative())
      {
        info.set("linear_solves", double(linear_solver.n_iterative_solves()));
        info.set("linear_iterations", double(linear_solver.total_iterations()));
        info.set("amg_node_block", double(linear_solver.amg_node_block()));
      }
    if (linear_solver.factor_nonzeros() > 0.0)
      info.set("factor_nonzeros", linear_solver.factor_nonzeros());
    info.set("output_seconds", loop.output_seconds());
    scaffold->record_checkpoints(loop);
    out << "  done: " << loop.n_increments() << " increments, " << loop.n_iterations()
        << " Newton iterations, " << loop.n_cutbacks() << " cutbacks\n";
    if (const TangentRenewal *krylov = integrator.tangent_renewal())
      record_krylov(*krylov, info);
  }

  void
  TransientAnalysis::record_krylov(const TangentRenewal &krylov, RunInfo &info)
  {
    const double solves = double(krylov.n_krylov_solves());
    info.set("krylov_solves", solves);
    info.set("krylov_iterations", double(krylov.n_krylov_iterations()));
    info.set("krylov_iterations_per_solve",
             solves > 0 ? double(krylov.n_krylov_iterations()) / solves : 0.0);
    info.set("direct_corrections", double(krylov.n_direct_solves() + krylov.n_renewals()));
    info.set("tangent_renewals", double(krylov.n_renewals()));
    info.set("forced_renewals", double(krylov.n_forced_renewals()));
    info.set("renewal_cost_iterations", krylov.cost_ratio());
    info.set("renewal_cost", krylov.ratio_measured() ? "measured" : "set");
    info.set("krylov_preconditioner",
             newton.solver.krylov_corotated ? "Corotated" : "Kept tangent");
    info.set("renewal_seconds", krylov.seconds_per_renewal());
    info.set("krylov_iteration_seconds", krylov.seconds_per_krylov_iteration());
    out << "  Krylov: " << krylov.n_krylov_solves() << " GMRES corrections, "
        << krylov.n_krylov_iterations() << " iterations; " << krylov.n_renewals() << " renewals ("
        << krylov.n_forced_renewals() << " forced), a renewal costing " << krylov.cost_ratio()
        << " iterations (" << (krylov.ratio_measured() ? "measured" : "set") << ")\n";
  }

  void
  TransientAnalysis::run_explicit(RunInfo &info, const Checkpoint *restart_from)
  {
    const std::string file  = input.file();
    SolidModel       &solid = model.solid();
    try
      {
        solid.setup_explicit(explicit_settings.bulk, explicit_settings.force_kernel);
      }
    catch (const InputError &e)
      {
        throw InputError(file + ": " + e.what());
      }
    const double target     = explicit_settings.mass_scaling_target;
    double       added_mass = 0.0;
    if (target > 0.0)
      {
        added_mass   = solid.scale_mass_to_increment(target);
        double total = 0.0;
        for (const auto &b : solid.bodies())
          total += solid.mass_of(b.id);
        out << "  mass scaling to dt = " << target << " s adds " << added_mass << " ("
            << 100.0 * added_mass / total << " % of the model's mass)\n";
      }
    ExplicitIntegrator integrator(explicit_settings.integrator, solid, out);
    integrator.initialize(state);
    info.set("integrator", integrator.describe());
    info.set("linear_solver", "none");
    info.set("explicit_force_kernel", force_kernel_description(solid.explicit_force_kernel()));
    out << "  integrator  " << integrator.describe() << '\n';
    out << "  force kernel " << force_kernel_description(solid.explicit_force_kernel()) << '\n';
    if (integrator.frequencies().couplings >= 0.99 * integrator.frequencies().element)
      out << "  note: the joint penalties set the stable increment (their own omega is the "
             "largest); their penalty factor scales dt_crit as 1/sqrt(gamma) — about 3 keeps "
             "it at the elements' own on the three-bar (doc/benchmarks.md)\n";

    const ExplicitStepper::Parameters &sp = explicit_settings.stepper;
    if (sp.fixed && sp.fixed_increment > integrator.critical_increment())
      {
        std::ostringstream why;
        why << file << ": Time integration/Time step size = " << sp.fixed_increment
            << " s exceeds the stable increment dt_crit = " << integrator.critical_increment()
            << " s of central differences; choose a smaller one or set Explicit/Increment = "
               "Automatic";
        throw InputError(why.str());
      }
    energies = integrator.energies();
    ExplicitStepper                    stepper(integrator, state, sp);
    EnergyRecorder<ExplicitIntegrator> recording(stepper, integrator, energies);

    TimeLoop loop(
        TimeHistoryRun::loop_parameters(
            time, output, sp.fixed ? sp.fixed_increment : integrator.stable_increment(), 0.0),
        out);
    // The hint only where the increment is the likely cause.
    run_loop(
        loop,
        recording,
        restart_from,
        {{SolverFailure::unstable_increment,
          sp.fixed ? " (Time integration/Time step size)"
                   : "; lower Explicit/Safety factor (Explicit/Energy guard stopped the run)"}});
    const double stepping = loop.loop_seconds() - loop.output_seconds() - stepper.refresh_seconds();
    const double per_dof_step =
        1e9 * stepping / (double(std::max(loop.n_increments(), 1u)) * solid.n_dofs());
    info.set("end_time", state.time);
    info.set("increments", loop.n_increments());
    info.set("critical_increment_initial", integrator.critical_increment());
    info.set("critical_increment_min", stepper.smallest_critical_increment());
    info.set("stable_increment_refreshes", stepper.n_refreshes());
    info.set("refresh_seconds", stepper.refresh_seconds());
    info.set("added_mass", added_mass);
    info.set("ns_per_dof_per_step", per_dof_step);
    info.set("output_seconds", loop.output_seconds());
    scaffold->record_checkpoints(loop);
    out << "  explicit: " << per_dof_step << " ns per DoF per increment, smallest dt_crit "
        << stepper.smallest_critical_increment() << " s, " << stepper.n_refreshes()
        << " refreshes (" << stepper.refresh_seconds() << " s)\n"
        << "  done: " << loop.n_increments() << " increments\n";
  }
} // namespace flexmbd
