#include <flexmbd/app/body_reduction.h>
#include <flexmbd/app/history_input.h>
#include <flexmbd/app/multibody_analysis.h>
#include <flexmbd/app/multibody_fields.h>
#include <flexmbd/base/input_error.h>
#include <flexmbd/base/interruption.h>
#include <flexmbd/base/text.h>
#include <flexmbd/base/wall_clock.h>
#include <flexmbd/multibody/multibody_bdf.h>
#include <flexmbd/multibody/multibody_hht.h>
#include <flexmbd/multibody/multibody_hht_stepper.h>
#include <flexmbd/multibody/rigid_body_properties.h>
#include <flexmbd/postprocessing/field_sampler.h>
#include <flexmbd/postprocessing/frame_schedule.h>
#include <flexmbd/postprocessing/model_history.h>
#include <flexmbd/postprocessing/vtu_writer.h>
#include <flexmbd/rom/attached_frame_modes.h>
#include <flexmbd/rom/interface_coordinates.h>
#include <flexmbd/rom/modal_damping.h>
#include <flexmbd/time_integration/time_loop.h>

#include <chrono>
#include <cmath>
#include <filesystem>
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
      , model(input)
      , output(model.output_parameters())
  {
    model.joints_are_constraints = true;
    time.parse(input);
    using Scheme = TimeIntegrationParameters::Scheme;
    check_input(time.scheme == Scheme::hht || time.scheme == Scheme::bdf,
                input.file() +
                    ": Time integration/Scheme = " + TimeIntegrationParameters::name(time.scheme) +
                    " is not a multibody integrator: Analysis = Multibody takes HHT or BDF");
    bdf = time.scheme == Scheme::bdf;
    reduction.parse(input);
    check_supported();
    redundancy_tolerance = input.get_double("Multibody/Redundancy tolerance");
    hht_tolerance        = input.get_double("Multibody/Newton tolerance");
    hht_max_iterations =
        static_cast<unsigned int>(input.get_integer("Multibody/Maximum iterations"));
    bdf_parameters.relative_tolerance = input.get_double("Multibody/Relative tolerance");
    bdf_parameters.absolute_tolerance = input.get_double("Multibody/Absolute tolerance");
    bdf_parameters.maximum_order      = input.get_integer("Multibody/Maximum order");
    read_joints_and_moments();
    read_reduced_models();
    check_outputs();
  }

  void
  MultibodyAnalysis::check_outputs() const
  {
    const auto &parts = model.components();
    history_input::layout(input.file(), model, {}, {}); // the chords
    history_input::build_stations(input.file(), parts, model.solid());
    for (const auto &probe : parts.probes)
      {
        const std::string ctx = input.file() + ": Probe " + probe.name;
        if (probe.face.empty())
          FieldSampler(model.solid(), Point<3>(probe.point), ctx + "/Point");
        else
          model.face_tag(probe.face, ctx + "/Face");
      }
  }

  void
  MultibodyAnalysis::check_supported() const
  {
    const std::string file = input.file();
    check_input(model.components().boundary_conditions.empty(),
                file + ": Boundary conditions are not available in the multibody analysis "
                       "(attach the bodies to the ground by joints)");
    const auto &damping = model.discretization_parameters().damping;
    check_input(damping.mass_coefficient == 0.0 && damping.stiffness_coefficient == 0.0,
                file + ": Damping/Mass coefficient and Stiffness coefficient (Rayleigh) are not "
                       "available in the multibody analysis: reduced bodies take modal damping "
                       "(Reduction/Modal damping)");
    check_input(bdf || !time.automatic_increments,
                file + ": Time integration/Automatic increments: multibody HHT takes fixed "
                       "steps; BDF controls its steps by the error");
    check_input(model.initial_condition_parameters().velocity_field.empty(),
                file + ": Initial conditions/Velocity field is not available in the "
                       "multibody analysis (use Velocity and Angular velocity)");
    const double end_time = time.end_time;
    const double h        = time.time_step_size;
    if (bdf)
      check_input(output.output_interval > 0.0,
                  file + ": Output/Output interval must be > 0 for Scheme = BDF");
    else
      check_input(std::abs(std::lround(end_time / h) * h - end_time) < 1e-9 * end_time,
                  file + ": Time integration: multibody HHT needs an End time that is a whole "
                         "number of Time step sizes");
  }

  std::string
  MultibodyAnalysis::use_face(const std::string  &face,
                              const Tensor<1, 3> &axis,
                              const std::string  &ctx)
  {
    auto attachment        = model.solid().make_attachment(face, model.face_tag(face, ctx), axis);
    const std::string body = model.body_name(attachment->body());
    auto             &list = uses[body];
    bool              seen = false;
    for (const auto &u : list)
      seen = seen || u.face == face;
    if (!seen)
      list.push_back({face, attachment, ctx});
    return body;
  }

  void
  MultibodyAnalysis::read_joints_and_moments()
  {
    const std::string file = input.file();
    for (const auto &joint : model.components().joints)
      {
        const std::string ctx = file + ": Joint " + joint.name;
        check_input(!joint.fixed,
                    ctx + "/Type: only Revolute joints are available in the multibody analysis");
        if (joint.nitsche)
          out << "  note: " << ctx
              << "/Enforcement is not used: multibody joints are exact constraints\n";
        JointInput j;
        j.name   = joint.name;
        j.axis   = joint.axis;
        j.face_a = joint.face;
        j.face_b = joint.other_face;
        if (!joint.driver_amplitude.empty())
          {
            j.driven_rotation = joint.driven_rotation;
            j.driver          = model.amplitude(joint.driver_amplitude, ctx + "/Driver amplitude");
          }
        j.body_a = use_face(j.face_a, j.axis, ctx + "/Face");
        if (!j.face_b.empty())
          j.body_b = use_face(j.face_b, j.axis, ctx + "/Other face");
        check_input(j.body_a != j.body_b,
                    ctx + ": Face and Other face are on the same body " + j.body_a);
        joint_inputs.push_back(j);
      }
    for (const auto &load : model.components().loads)
      {
        const std::string ctx = file + ": Load " + load.name;
        check_input(load.type == LoadParameters::Type::moment,
                    ctx +
                        "/Type: only Moment loads (on an interface face) are available in the "
                        "multibody analysis (got " +
                        LoadParameters::type_name(load.type) + ")");
        MomentInput m;
        m.name      = load.name;
        m.face      = load.face;
        m.moment    = load.vector;
        m.amplitude = model.amplitude(load.amplitude, ctx + "/Amplitude");
        m.body      = use_face(m.face, m.moment, ctx + "/Face");
        moment_inputs.push_back(m);
      }
  }

  void
  MultibodyAnalysis::read_reduced_models()
  {
    const std::string file  = input.file();
    const SolidModel &solid = model.solid();
    for (const auto &body : model.components().bodies)
      {
        const std::string &name = body.name;
        const material_id  id   = model.body_id(name);
        const std::string  ctx  = file + ": Body " + name;
        if (body.rigid)
          {
            if (!body.reduced_model_file.empty())
              out << "  note: " << ctx << "/Reduced model file is not used: the body is Rigid\n";
            if (body.attached_frame)
              out << "  note: " << ctx
                  << "/Floating frame is not used: a rigid body's frame is at its centre\n";
            continue;
          }
        const auto &faces = uses[name];
        check_input(!faces.empty(),
                    ctx + ": a reduced body needs an interface (a joint or a moment on one "
                          "of its faces)");
        if (body.attached_frame)
          {
            bool used = false;
            for (const auto &f : faces)
              used = used || f.face == body.frame_interface;
            std::string list;
            for (const auto &f : faces)
              list += (list.empty() ? "" : ", ") + f.face;
            check_input(used,
                        ctx + "/Frame interface: " + body.frame_interface +
                            " is not an interface of the body (its joints and moments use " + list +
                            ")");
          }
        const std::string &rom_file = body.reduced_model_file;
        if (rom_file.empty())
          continue; // reduced in the run
        auto rom = std::make_unique<ReducedModel>();
        try
          {
            *rom = ReducedModel::load(rom_file);
          }
        catch (const InputError &e)
          {
            throw InputError(ctx + "/Reduced model file: " + e.what());
          }
        const std::string where = ctx + "/Reduced model file: " + rom_file;
        const auto       &mat   = solid.material(id);
        try
          {
            rom->check_matches(name,
                               solid.n_dofs(),
                               solid.degree(),
                               mat.youngs_modulus(),
                               mat.poissons_ratio(),
                               mat.density());
          }
        catch (const InputError &e)
          {
            throw InputError(where + " " + e.what());
          }
        const RigidBodyProperties props(model.triangulation(), id, mat);
        const Tensor<1, 3>        X0 = props.center_of_mass();
        for (const auto &f : faces)
          {
            const int i = rom->find_interface(f.face);
            check_input(i >= 0,
                        f.context + ": face " + f.face +
                            " is not an interface of the reduced body " + name + " (" + rom_file +
                            " has " + rom->interface_list() + ")");
            check_input(
                (Tensor<1, 3>(rom->reference_points[i]) - f.attachment->reference_point()).norm() <=
                    1e-6 * (1.0 + X0.norm()),
                where + ": interface " + f.face +
                    " lies elsewhere on this mesh (another geometry)");
          }
        check_input(rom->size() > 6, ctx + ": the reduced model has no flexible modes");
        files[name] = std::move(rom);
      }
  }

  void
  MultibodyAnalysis::print_summary(std::ostream &o) const
  {
    model.print_summary(o);
  }

  void
  MultibodyAnalysis::add_rigid_body(const std::string &name)
  {
    const material_id         id = model.body_id(name);
    const RigidBodyProperties props(model.triangulation(), id, model.solid().material(id));
    const Tensor<1, 3>        X0 = props.center_of_mass();
    FloatingFrameBody         body(name, props.mass(), X0, Tensor<2, 3>(props.inertia()));
    for (const auto &f : uses[name])
      {
        FloatingFrameBody::Interface face;
        face.name   = f.face;
        face.offset = f.attachment->reference_point() - X0;
        body.add_interface(std::move(face));
      }
    index_of[name] = system.add_body(std::move(body));
    reduced_of.push_back(nullptr);
    mode_fields.emplace_back();
    body_summary << "    " << name << ": rigid, m = " << props.mass() << '\n';
  }

  namespace
  {
    /** The K_g,k of @p rom (over T) on the flexible modes @p Qf (their coordinates in T):
     *  Qf^T K_g,k Qf. */
    std::vector<FullMatrix<double>>
    flexible_geometric_stiffness(const ReducedModel &rom, const FullMatrix<double> &Qf)
    {
      const unsigned int              m = Qf.m(), n = Qf.n();
      FullMatrix<double>              KQ(m, n);
      std::vector<FullMatrix<double>> cases;
      for (const auto &Kg : rom.geometric_stiffness)
        {
          FullMatrix<double> Kf(n, n);
          Kg.mmult(KQ, Qf);
          Qf.Tmmult(Kf, KQ);
          cases.push_back(std::move(Kf));
        }
      return cases;
    }
  } // namespace

  void
  MultibodyAnalysis::add_reduced_body(const BodyParameters &body_parameters, const std::string &dir)
  {
    const std::string            &name  = body_parameters.name;
    const SolidModel             &solid = model.solid();
    const material_id             id    = model.body_id(name);
    const RigidBodyProperties     props(model.triangulation(), id, solid.material(id));
    const std::string            &rom_file = body_parameters.reduced_model_file;
    std::unique_ptr<ReducedModel> rom;
    if (files.count(name))
      rom = std::move(files[name]);
    else
      {
        const auto                               t0 = std::chrono::steady_clock::now();
        std::vector<std::shared_ptr<Attachment>> attachments;
        for (const auto &f : uses[name])
          attachments.push_back(f.attachment);
        rom =
            std::make_unique<ReducedModel>(BodyReduction(model,
                                                         name,
                                                         attachments,
                                                         body_parameters.n_normal_modes,
                                                         "Body " + name + "/Number of normal modes",
                                                         reduction)
                                               .model);
        check_input(rom->size() > 6,
                    input.file() + ": Body " + name + ": the reduced model has no flexible modes");
        rom->save(dir + "/" + name + ".rom.h5");
        reduction_seconds += seconds_since(t0);
      }
    // The frame and its flexible modes (their coordinates Qf in T). Mean axis: at the centre
    // of mass, the orthonormal modes after the six rigid ones. Attached: at the frame
    // interface's reference point, the modes of the body clamped there; their damping ratios
    // from Reduction/Modal damping at their own frequencies (the file's are for the free
    // modes).
    const unsigned int  size = rom->size();
    Tensor<1, 3>        X0   = props.center_of_mass();
    FullMatrix<double>  Qf;
    std::vector<double> eigenvalues, damping;
    if (body_parameters.attached_frame)
      {
        const int f = rom->find_interface(body_parameters.frame_interface);
        check_input(f >= 0,
                    input.file() + ": Body " + name + "/Frame interface: " +
                        body_parameters.frame_interface + " is not an interface of the " +
                        "reduced model (" + rom->interface_list() + ")");
        const AttachedFrameModes attached(rom->reduced_mass, rom->reduced_stiffness, f);
        Qf          = attached.transformation();
        eigenvalues = attached.eigenvalues();
        damping     = modal_damping_ratios(attached.frequencies(), 0, reduction.modal_damping);
        X0          = Tensor<1, 3>(rom->reference_points[f]);
      }
    else
      {
        const auto &Q = rom->modal_transformation;
        Qf.reinit(size, size - 6);
        for (unsigned int k = 6; k < size; ++k)
          {
            for (unsigned int j = 0; j < size; ++j)
              Qf(j, k - 6) = Q(j, k);
            eigenvalues.push_back(rom->modal_eigenvalues[k]);
            damping.push_back(rom->modal_damping[k]);
          }
      }
    std::vector<Vector<double>> modes;
    for (unsigned int k = 0; k < Qf.n(); ++k)
      {
        Vector<double> phi(solid.n_dofs());
        for (unsigned int j = 0; j < size; ++j)
          phi.add(Qf(j, k), rom->basis[j]);
        modes.push_back(std::move(phi));
      }
    std::vector<bool> on_body = solid.dofs_outside(id);
    on_body.flip();
    const auto        layout = solid.nodal_layout();
    FloatingFrameBody body(name,
                           X0,
                           solid.serial_mass(),
                           layout.component,
                           layout.x_dof,
                           on_body,
                           layout.position,
                           modes,
                           eigenvalues,
                           damping);
    for (unsigned int f = 0; f < rom->interface_names.size(); ++f)
      body.add_interface(
          FloatingFrameBody::reduced_interface(rom->interface_names[f],
                                               Tensor<1, 3>(rom->reference_points[f]) - X0,
                                               Qf,
                                               f,
                                               Tensor<1, 3>(rom->axes[f]),
                                               Tensor<1, 3>(rom->inplane_axes[f])));
    const bool stiffening = reduction.geometric_stiffening && !rom->geometric_stiffness.empty();
    if (stiffening)
      body.set_geometric_stiffness(flexible_geometric_stiffness(*rom, Qf),
                                   !body_parameters.attached_frame);
    else if (reduction.geometric_stiffening)
      out << "  note: " << input.file() << ": Body " << name << "/Reduced model file: " << rom_file
          << " is of format " << rom->file_format_version
          << " (no geometric stiffness): the body does not stiffen; reduce it again for "
             "Reduction/Geometric stiffening\n";
    body_summary << "    " << name << ": reduced, " << eigenvalues.size() << " flexible modes ("
                 << std::setprecision(5) << std::sqrt(eigenvalues.front()) / (2 * M_PI) << " to "
                 << std::sqrt(eigenvalues.back()) / (2 * M_PI) << " Hz)"
                 << (body_parameters.attached_frame
                         ? ", frame attached to " + body_parameters.frame_interface
                         : "")
                 << (stiffening ? ", geometric stiffening" : "")
                 << (rom_file.empty() ? ", reduced in this run" : ", from " + rom_file) << '\n';
    index_of[name] = system.add_body(std::move(body));
    reduced_models.push_back(std::move(rom));
    reduced_of.push_back(reduced_models.back().get());
    mode_fields.push_back(std::move(modes));
  }

  void
  MultibodyAnalysis::build_system(const std::string &dir)
  {
    for (const auto &body : model.components().bodies)
      if (body.rigid)
        add_rigid_body(body.name);
      else
        add_reduced_body(body, dir);

    const auto end_of = [&](const std::string &body, const std::string &face) {
      RevoluteConstraint::End end;
      end.body = index_of.at(body);
      end.face = system.bodies()[end.body].find_interface(face);
      return end;
    };
    for (const auto &j : joint_inputs)
      {
        const auto              a = end_of(j.body_a, j.face_a);
        RevoluteConstraint::End b;
        if (!j.face_b.empty())
          b = end_of(j.body_b, j.face_b);
        const Tensor<1, 3> ground =
            system.bodies()[a.body].origin() + system.bodies()[a.body].interfaces()[a.face].offset;
        RevoluteConstraint joint(j.name, a, b, j.axis, ground);
        if (j.driver)
          joint.drive(j.driven_rotation, j.driver);
        system.add_joint(std::move(joint));
      }
    for (const auto &m : moment_inputs)
      {
        const auto e = end_of(m.body, m.face);
        system.add_moment(
            {m.name, static_cast<unsigned int>(e.body), e.face, m.moment, m.amplitude});
      }
    system.setup(redundancy_tolerance);
    for (const auto &name : system.redundant_equations())
      check_input(name.substr(name.find('/')) != "/drive",
                  input.file() + ": Joint " + name.substr(0, name.find('/')) +
                      "/Driver amplitude: the driven rotation is already fixed by the other "
                      "joints (its equation is redundant); drive another joint");

    out << "  multibody model: " << system.bodies().size() << " bodies, " << system.n_velocities()
        << " velocities, " << system.n_constraints() << " constraint equations kept";
    if (!system.redundant_equations().empty())
      {
        out << ", " << system.redundant_equations().size() << " redundant dropped (";
        for (unsigned int i = 0; i < system.redundant_equations().size(); ++i)
          out << (i ? ", " : "") << system.redundant_equations()[i];
        out << ")";
      }
    out << '\n' << body_summary.str();
    if (reduction_seconds > 0.0)
      out << "  reductions: " << std::setprecision(3) << reduction_seconds << " s\n";
  }

  std::unique_ptr<MultibodyHistorySource>
  MultibodyAnalysis::build_history_source() const
  {
    const std::string                          file  = input.file();
    const SolidModel                          &solid = model.solid();
    std::vector<MultibodyHistorySource::Probe> probes;
    for (const auto &probe : model.components().probes)
      {
        const std::string             ctx = file + ": Probe " + probe.name;
        MultibodyHistorySource::Probe p;
        const std::string            &face = probe.face;
        if (!face.empty())
          {
            // The face's mean translation, from the modes' face functionals (the face need
            // not be an interface of the reduced body).
            const auto attachment = solid.make_attachment(
                face, model.face_tag(face, ctx + "/Face"), Tensor<1, 3>({0, 0, 1}));
            const InterfaceCoordinates functionals(*attachment);
            p.body            = index_of.at(model.body_name(attachment->body()));
            p.X               = attachment->reference_point();
            const auto &modes = mode_fields[p.body];
            p.modes.reinit(3, modes.size());
            for (unsigned int k = 0; k < modes.size(); ++k)
              for (unsigned int d = 0; d < 3; ++d)
                p.modes(d, k) = functionals.value(d, modes[k]);
            // An interface moves as its joints hold it, second-order shortening included.
            p.face = system.bodies()[p.body].find_interface(face);
          }
        else
          {
            p.X = probe.point;
            const FieldSampler sampler(solid, Point<3>(p.X), ctx);
            p.body            = index_of.at(model.body_name(sampler.body()));
            const auto &modes = mode_fields[p.body];
            p.modes.reinit(3, modes.size());
            for (unsigned int k = 0; k < modes.size(); ++k)
              {
                const Tensor<1, 3> value = sampler.value(serial_field(modes[k]));
                for (unsigned int d = 0; d < 3; ++d)
                  p.modes(d, k) = value[d];
              }
          }
        probes.push_back(std::move(p));
      }
    std::vector<MultibodyHistorySource::Station> stations;
    for (const auto &st : history_input::build_stations(file, model.components(), solid))
      {
        MultibodyHistorySource::Station station;
        const unsigned int b = index_of.at(model.body_name(st.sample_points()[0].body()));
        if (reduced_of[b])
          {
            // Modal stress shapes C_0 : sym(grad Phi_k) at the section's samples, computed
            // here from the modes (so a station moved after the reduction is still right).
            const SymmetricTensor<4, 3> C0 =
                solid.material(model.body_id(system.bodies()[b].name())).linear_elasticity_tensor();
            station.body  = b;
            station.modal = st.stress_shapes(mode_fields[b], C0);
          }
        stations.push_back(std::move(station));
      }
    return std::make_unique<MultibodyHistorySource>(system, std::move(probes), std::move(stations));
  }

  MultibodyState
  MultibodyAnalysis::initial_state() const
  {
    const std::string file = input.file();
    MultibodyState    state;
    state.q = system.reference_configuration();
    state.v.reinit(system.n_velocities());
    const auto        &ic = model.initial_condition_parameters();
    const Tensor<1, 3> v0 = ic.velocity, w0 = ic.angular_velocity, c0 = ic.center;
    for (unsigned int b = 0; b < system.bodies().size(); ++b)
      {
        const Tensor<1, 3> Rdot = v0 + cross_product_3d(w0, system.bodies()[b].origin() - c0);
        for (unsigned int d = 0; d < 3; ++d)
          {
            state.v[system.offset(b) + d]     = Rdot[d];
            state.v[system.offset(b) + 3 + d] = w0[d];
          }
      }
    return state;
  }

  void
  MultibodyAnalysis::integrate(MultibodyState                &state,
                               RunInfo                       &info,
                               const std::function<void()>   &write_output,
                               const TimeLoop::Checkpointing &checkpointing,
                               const Checkpoint              *restart_from)
  {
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
    TimeLoop::Parameters lp;
    lp.end_time            = end_time;
    lp.initial_increment   = time.time_step_size;
    lp.output_interval     = interval;
    lp.progress_interval   = output.progress_interval;
    lp.minimum_increment   = time.minimum_increment;
    lp.checkpoint_interval = output.checkpoint_interval;
    if (bdf) // IDA takes its own steps; one increment of the loop is one output interval
      lp.initial_increment = interval;
    TimeLoop loop(lp, out);
    if (bdf)
      {
        MultibodyBDF::Parameters bp = bdf_parameters;
        bp.initial_step             = std::min(time.time_step_size, 1e-5);
        bp.output_interval          = interval;
        MultibodyBDF ida(system, bp, state, end_time);
        loop.run(ida, write_output, &checkpointing, restart_from);
        info.set("integrator", "Multibody BDF (SUNDIALS IDA, GGL index 2)");
        info.set("increments", static_cast<double>(ida.n_steps()));
        info.set("jacobians", ida.n_jacobians());
        info.set("checkpoints", loop.n_checkpoints());
        info.set("checkpoint_seconds", loop.checkpoint_seconds());
        return;
      }
    MultibodyHHTStepper stepper(hht, state, lp.initial_increment);
    loop.run(stepper, write_output, &checkpointing, restart_from);
    info.set("integrator", "Multibody HHT (alpha = " + std::to_string(hp.alpha) + ")");
    info.set("increments", loop.n_increments());
    info.set("factorizations", hht.n_factorizations());
    info.set("newton_iterations", hht.n_iterations());
    info.set("cutbacks", loop.n_cutbacks());
    info.set("checkpoints", loop.n_checkpoints());
    info.set("checkpoint_seconds", loop.checkpoint_seconds());
  }

  restart::Identity
  MultibodyAnalysis::identity() const
  {
    std::vector<std::string> bodies;
    // A body in an attached frame adds its frame interface (the same count of modes in
    // another frame is another state).
    for (const auto &body : model.components().bodies)
      {
        const unsigned int b = index_of.at(body.name);
        bodies.push_back(std::to_string(system.bodies()[b].n_modes()) +
                         (!body.rigid && body.attached_frame ? "@" + body.frame_interface : ""));
      }
    return {{"analysis", "Multibody"},
            {"scheme", bdf ? "BDF" : "HHT"},
            {"modes per body", text::join(bodies)},
            {"velocities", std::to_string(system.n_velocities())},
            {"constraints", std::to_string(system.n_constraints())}};
  }

  void
  MultibodyAnalysis::run(const RunOptions &options)
  {
    const auto         start = std::chrono::steady_clock::now();
    const std::string  file  = input.file();
    const std::string &dir   = model.open_output_directory();
    build_system(dir);

    auto                     source = build_history_source();
    std::vector<std::string> joint_names, driver_names;
    for (const auto &j : system.joints())
      {
        joint_names.push_back(j.name());
        if (j.is_driven())
          driver_names.push_back(j.name());
      }
    ModelHistory history(history_input::layout(file, model, joint_names, driver_names), *source);
    std::unique_ptr<Checkpoint> restart_from;
    if (options.restart)
      {
        restart_from = std::make_unique<Checkpoint>(restart::read(file, dir, identity()));
        history.resume(dir + "/history.csv", *restart_from, restart::history_note(*restart_from));
      }
    else
      history.open(dir + "/history.csv",
                   history_input::provenance(
                       input,
                       model.mesh_file(),
                       {std::string("multibody model, ") + (bdf ? "BDF (IDA)" : "HHT")}));

    // VTU frames of the recovered fields, when asked for.
    const SolidModel         &solid = model.solid();
    std::vector<unsigned int> body_of_dof(solid.n_dofs(), 0);
    for (const auto &[name, id] : model.body_ids())
      {
        const auto outside = solid.dofs_outside(id);
        for (unsigned int d = 0; d < outside.size(); ++d)
          if (!outside[d])
            body_of_dof[d] = index_of.at(name);
      }
    const auto            layout = solid.nodal_layout();
    const MultibodyFields fields(
        system, body_of_dof, layout.component, layout.x_dof, layout.position, mode_fields);
    const double               vtu_interval = output.vtu_interval;
    std::unique_ptr<VtuWriter> vtu;
    if (vtu_interval > 0.0)
      vtu = std::make_unique<VtuWriter>(solid, dir);
    FrameSchedule frames(vtu_interval);
    if (vtu && restart_from)
      restart::load_frames(*restart_from, *vtu, frames);
    TimeLoop::Checkpointing checkpointing;
    checkpointing.directory = dir;
    checkpointing.save      = [&](Checkpoint &c) {
      restart::save_outputs(c, identity(), history, vtu.get(), frames);
    };

    MultibodyState state = initial_state();
    source->set_state(state);
    const auto write_output = [&]() {
      history.write_row();
      if (vtu && frames.take(state.time))
        {
          Vector<double> u, v;
          fields.evaluate(state, u, v);
          vtu->write(state.time, serial_field(u), serial_field(v));
        }
    };

    RunInfo info(dir + "/run_info.json");
    info.set("model", file);
    info.set("mesh", model.mesh_file());
    info.set("analysis", "multibody");
    info.set("bodies", static_cast<unsigned int>(system.bodies().size()));
    info.set("velocities", system.n_velocities());
    info.set("constraints", system.n_constraints());
    info.set("redundant_equations", static_cast<unsigned int>(system.redundant_equations().size()));
    if (restart_from)
      info.set("restarted_from", restart_from->file());
    info.write("running");
    double     setup_seconds = 0.0;
    const auto t0            = std::chrono::steady_clock::now();
    try
      {
        setup_seconds = seconds_since(start);
        integrate(state, info, write_output, checkpointing, restart_from.get());
      }
    catch (const Interrupted &e)
      {
        restart::report_interruption(info, state.time, file, e);
      }
    catch (const SolverError &e)
      {
        history.write_last_good_row();
        info.set("time_reached", state.time);
        info.write("failed", e.what());
        throw SolverError(file + ": " + e.what());
      }
    const double integration_seconds = seconds_since(t0);
    info.set("end_time", state.time);
    info.set("reduction_seconds", reduction_seconds);
    info.set("setup_seconds", setup_seconds);
    info.set("integration_seconds", integration_seconds);
    info.set("wall_seconds", seconds_since(start));
    info.write("completed");
    out << "  done: integration " << std::setprecision(4) << integration_seconds << " s, "
        << seconds_since(start) << " s wall\n";
  }
} // namespace flexmbd
