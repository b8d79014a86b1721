// Simulation::run_multibody: the .prm model as a multibody system of rigid and reduced
// (floating-frame Craig–Bampton) bodies, integrated by HHT or BDF (doc/theory.md Sec. 10).
#include <flexmbd/app/multibody_fields.h>
#include <flexmbd/app/multibody_output.h>
#include <flexmbd/app/simulation.h>
#include <flexmbd/base/input_error.h>
#include <flexmbd/base/text.h>
#include <flexmbd/multibody/multibody_bdf.h>
#include <flexmbd/multibody/multibody_hht.h>
#include <flexmbd/multibody/rigid_body_properties.h>
#include <flexmbd/postprocessing/field_sampler.h>
#include <flexmbd/postprocessing/vtu_writer.h>
#include <flexmbd/rom/interface_coordinates.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <iomanip>

namespace flexmbd
{
  using namespace dealii;

  namespace
  {
    /** A face the multibody model attaches to, with the entry that first named it. */
    struct FaceUse
    {
      std::string                 face;
      std::shared_ptr<Attachment> attachment;
      std::string                 context;
    };

    bool
    same(const double a, const double b)
    {
      return std::abs(a - b) <= 1e-12 * std::max(std::abs(a), std::abs(b));
    }
  } // namespace

  void
  Simulation::run_multibody(const std::string &dir)
  {
    const std::string file  = input.file();
    const auto        start = std::chrono::steady_clock::now();
    const bool        bdf   = input.get("Time integration/Scheme") == "Multibody BDF";
    check_input(input.get_list("Boundary conditions").empty(),
                file + ": Boundary conditions are not available in the multibody schemes "
                       "(attach the bodies to the ground by joints)");
    check_input(input.get_double("Damping/Mass coefficient") == 0.0 &&
                    input.get_double("Damping/Stiffness coefficient") == 0.0,
                file + ": Damping/Mass coefficient and Stiffness coefficient (Rayleigh) are not "
                       "available in the multibody schemes: reduced bodies take modal damping "
                       "(Reduction/Modal damping)");
    check_input(bdf || !input.get_bool("Time integration/Automatic increments"),
                file + ": Time integration/Automatic increments: Multibody HHT takes fixed "
                       "steps; Multibody BDF controls its steps by the error");
    check_input(input.get("Initial conditions/Velocity field").empty(),
                file + ": Initial conditions/Velocity field is not available in the "
                       "multibody schemes (use Velocity and Angular velocity)");

    // The faces each body is attached by: joints, moment loads, face probes.
    std::map<material_id, std::string> body_name;
    for (const auto &[name, id] : body_ids)
      body_name[id] = name;
    std::map<std::string, std::vector<FaceUse>> uses;
    const auto                                  use_face = [&](const std::string  &face,
                              const Tensor<1, 3> &axis,
                              const std::string  &ctx) -> std::string {
      auto              attachment = solid->make_attachment(face, names->tag(face, 2, ctx), axis);
      const std::string body = body_name.at(attachment->body());
      auto             &list = uses[body];
      bool              seen = false;
      for (const auto &u : list)
        seen = seen || u.face == face;
      if (!seen)
        list.push_back({face, attachment, ctx});
      return body;
    };
    struct JointInput
    {
      std::string  name, face_a, face_b, body_a, body_b;
      Tensor<1, 3> axis;
    };
    std::vector<JointInput> joint_inputs;
    for (const auto &name : input.get_list("Joints"))
      {
        const std::string s   = "Joint " + name + "/";
        const std::string ctx = file + ": Joint " + name;
        check_input(input.get(s + "Type") == "Revolute",
                    ctx + "/Type: only Revolute joints are available in the multibody schemes");
        check_input(input.get(s + "Driver amplitude").empty(),
                    ctx + "/Driver amplitude: rotation drivers are not available in the "
                          "multibody schemes (drive by a Moment load)");
        if (input.get(s + "Enforcement") != "Penalty")
          out << "  note: " << ctx
              << "/Enforcement is not used: multibody joints are exact constraints\n";
        JointInput j;
        j.name   = name;
        j.axis   = text::parse_point(input.get(s + "Axis"), ctx + "/Axis");
        j.face_a = input.get(s + "Face");
        j.face_b = input.get(s + "Other face");
        check_input(j.axis.norm() > 0.0, ctx + "/Axis: the axis has zero length");
        check_input(!j.face_a.empty(), ctx + "/Face: name the face of body a");
        j.body_a = use_face(j.face_a, j.axis, ctx + "/Face");
        if (!j.face_b.empty())
          j.body_b = use_face(j.face_b, j.axis, ctx + "/Other face");
        check_input(j.body_a != j.body_b,
                    ctx + ": Face and Other face are on the same body " + j.body_a);
        joint_inputs.push_back(j);
      }
    struct MomentInput
    {
      std::string  name, face, body;
      Tensor<1, 3> moment;
      std::string  amplitude;
    };
    std::vector<MomentInput> moment_inputs;
    for (const auto &name : input.get_list("Loads"))
      {
        const std::string s   = "Load " + name + "/";
        const std::string ctx = file + ": Load " + name;
        check_input(input.get(s + "Type") == "Moment",
                    ctx +
                        "/Type: only Moment loads (on an interface face) are available in the "
                        "multibody schemes (got " +
                        input.get(s + "Type") + ")");
        MomentInput m;
        m.name      = name;
        m.face      = input.get(s + "Face");
        m.moment    = text::parse_point(input.get(s + "Vector"), ctx + "/Vector");
        m.amplitude = input.get(s + "Amplitude");
        check_input(!m.face.empty(), ctx + "/Face: name the face the moment acts on");
        check_input(m.moment.norm() > 0.0, ctx + "/Vector: the moment must be nonzero");
        m.body = use_face(m.face, m.moment, ctx + "/Face");
        moment_inputs.push_back(m);
      }

    // DoF data for the invariants and the recovery: component, node, reference position.
    const auto layout      = solid->nodal_layout();
    const auto stations_fe = ModelOutput::build_stations(input, *solid);

    // The bodies.
    MultibodySystem                            system;
    std::map<std::string, unsigned int>        index_of;
    std::vector<std::vector<Vector<double>>>   mode_fields; // per body, flexible modes
    std::vector<const ReducedModel *>          reduced_of;
    std::vector<std::unique_ptr<ReducedModel>> reduced_models;
    std::ostringstream                         body_summary;
    double                                     reduction_seconds = 0.0;
    for (const auto &name : input.get_list("Bodies"))
      {
        const std::string           s   = "Body " + name + "/";
        const std::string           ctx = file + ": Body " + name;
        const material_id           id  = body_ids.at(name);
        const RigidBodyProperties   props(triangulation, id, solid->material(id));
        const Tensor<1, 3>          X0    = props.center_of_mass();
        const auto                 &faces = uses[name];
        std::vector<Vector<double>> modes;
        if (input.get(s + "Multibody model") == "Rigid")
          {
            if (!input.get(s + "Reduced model file").empty())
              out << "  note: " << ctx << "/Reduced model file is not used: the body is Rigid\n";
            FloatingFrameBody body(name, props.mass(), X0, Tensor<2, 3>(props.inertia()));
            for (const auto &f : faces)
              {
                FloatingFrameBody::Interface face;
                face.name   = f.face;
                face.offset = f.attachment->reference_point() - X0;
                body.add_interface(std::move(face));
              }
            index_of[name] = system.add_body(std::move(body));
            reduced_of.push_back(nullptr);
            body_summary << "    " << name << ": rigid, m = " << props.mass() << '\n';
          }
        else
          {
            check_input(!faces.empty(),
                        ctx + ": a reduced body needs an interface (a joint or a moment on one "
                              "of its faces)");
            const std::string rom_file = input.get_path(s + "Reduced model file");
            auto              rom      = std::make_unique<ReducedModel>();
            if (rom_file.empty())
              {
                const auto                               t0 = std::chrono::steady_clock::now();
                std::vector<std::shared_ptr<Attachment>> attachments;
                for (const auto &f : faces)
                  attachments.push_back(f.attachment);
                *rom = reduce_body(name,
                                   attachments,
                                   input.get_integer(s + "Number of normal modes"),
                                   "Body " + name)
                           .model;
                rom->save(dir + "/" + name + ".rom.h5");
                reduction_seconds += seconds_since(t0);
              }
            else
              {
                try
                  {
                    *rom = ReducedModel::load(rom_file);
                  }
                catch (const InputError &e)
                  {
                    throw InputError(ctx + "/Reduced model file: " + e.what());
                  }
                const std::string where = ctx + "/Reduced model file: " + rom_file;
                check_input(rom->body == name, where + " holds body '" + rom->body + "'");
                check_input(rom->n_dofs == solid->n_dofs() && rom->degree == solid->degree(),
                            where + " was reduced from another mesh (" +
                                std::to_string(rom->n_dofs) + " DoFs, this mesh has " +
                                std::to_string(solid->n_dofs()) + ")");
                const auto &mat = solid->material(id);
                check_input(same(rom->youngs_modulus, mat.youngs_modulus()) &&
                                same(rom->poissons_ratio, mat.poissons_ratio()) &&
                                same(rom->density, mat.density()),
                            where + " was reduced with another material");
                for (const auto &f : faces)
                  {
                    bool found = false;
                    for (const auto &i : rom->interface_names)
                      found = found || i == f.face;
                    std::string list;
                    for (const auto &i : rom->interface_names)
                      list += (list.empty() ? "" : ", ") + i;
                    check_input(found,
                                f.context + ": face " + f.face +
                                    " is not an interface of the reduced body " + name + " (" +
                                    rom_file + " has " + list + ")");
                  }
                // Sizes that a foreign or damaged file could get wrong.
                const unsigned int b = rom->size(), n_if = rom->interface_names.size();
                bool               ok =
                    rom->modal_transformation.m() == b && rom->modal_transformation.n() == b &&
                    rom->modal_eigenvalues.size() == b && rom->modal_damping.size() == b &&
                    rom->basis.size() == b && rom->reference_points.size() == n_if &&
                    rom->axes.size() == n_if && rom->inplane_axes.size() == n_if && b >= 6 * n_if;
                for (const auto &t : rom->basis)
                  ok = ok && t.size() == solid->n_dofs();
                check_input(ok,
                            where + " is inconsistent (matrix, mode and interface sizes differ)");
                for (unsigned int i = 0; i < n_if; ++i)
                  for (const auto &f : faces)
                    if (f.face == rom->interface_names[i])
                      check_input(
                          (Tensor<1, 3>(rom->reference_points[i]) - f.attachment->reference_point())
                                  .norm() <= 1e-6 * (1.0 + X0.norm()),
                          where + ": interface " + f.face +
                              " lies elsewhere on this mesh (another geometry)");
              }
            const auto        &Q    = rom->modal_transformation;
            const unsigned int size = rom->size();
            check_input(size > 6, ctx + ": the reduced model has no flexible modes");
            std::vector<double> eigenvalues, damping;
            for (unsigned int k = 6; k < size; ++k)
              {
                Vector<double> phi(solid->n_dofs());
                for (unsigned int j = 0; j < size; ++j)
                  phi.add(Q(j, k), rom->basis[j]);
                modes.push_back(std::move(phi));
                eigenvalues.push_back(rom->modal_eigenvalues[k]);
                damping.push_back(rom->modal_damping[k]);
              }
            std::vector<bool> on_body = solid->dofs_outside(id);
            on_body.flip();
            FloatingFrameBody body(name,
                                   X0,
                                   solid->mass(),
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
                                                       Q,
                                                       f,
                                                       Tensor<1, 3>(rom->axes[f]),
                                                       Tensor<1, 3>(rom->inplane_axes[f])));
            body_summary << "    " << name << ": reduced, " << size - 6 << " flexible modes ("
                         << std::setprecision(5) << std::sqrt(eigenvalues.front()) / (2 * M_PI)
                         << " to " << std::sqrt(eigenvalues.back()) / (2 * M_PI) << " Hz)"
                         << (rom_file.empty() ? ", reduced in this run" : ", from " + rom_file)
                         << '\n';
            index_of[name] = system.add_body(std::move(body));
            reduced_models.push_back(std::move(rom));
            reduced_of.push_back(reduced_models.back().get());
          }
        mode_fields.push_back(std::move(modes));
      }

    // Joints and loads on the interfaces.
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
        system.add_joint(RevoluteConstraint(j.name, a, b, j.axis, ground));
      }
    for (const auto &m : moment_inputs)
      {
        const auto e = end_of(m.body, m.face);
        system.add_moment({m.name,
                           static_cast<unsigned int>(e.body),
                           e.face,
                           m.moment,
                           m.amplitude.empty()
                               ? std::make_shared<ConstantAmplitude>(1.0)
                               : amplitude(m.amplitude, file + ": Load " + m.name + "/Amplitude")});
      }
    system.setup(input.get_double("Multibody/Redundancy tolerance"));

    // Outputs: probes and stations recovered from the frames and the modes.
    std::vector<MultibodyOutput::Probe> probes;
    const auto                          probe_names = input.get_list("Probes");
    for (const auto &name : probe_names)
      {
        const std::string      s   = "Probe " + name + "/";
        const std::string      ctx = file + ": Probe " + name;
        MultibodyOutput::Probe p;
        p.name                 = name;
        const std::string face = input.get(s + "Face");
        if (!face.empty())
          {
            // The face's mean translation, from the modes' face functionals (the face need
            // not be an interface of the reduced body).
            const auto attachment = solid->make_attachment(
                face, names->tag(face, 2, ctx + "/Face"), Tensor<1, 3>({0, 0, 1}));
            const InterfaceCoordinates functionals(*attachment);
            p.body            = index_of.at(body_name.at(attachment->body()));
            p.X               = attachment->reference_point();
            const auto &modes = mode_fields[p.body];
            p.modes.reinit(3, modes.size());
            for (unsigned int k = 0; k < modes.size(); ++k)
              for (unsigned int d = 0; d < 3; ++d)
                p.modes(d, k) = functionals.value(d, modes[k]);
          }
        else
          {
            p.X = text::parse_point(input.get(s + "Point"), ctx + "/Point");
            const FieldSampler sampler(*solid, Point<3>(p.X), ctx);
            p.body            = index_of.at(body_name.at(sampler.body()));
            const auto &modes = mode_fields[p.body];
            p.modes.reinit(3, modes.size());
            for (unsigned int k = 0; k < modes.size(); ++k)
              {
                const Tensor<1, 3> value = sampler.value(modes[k]);
                for (unsigned int d = 0; d < 3; ++d)
                  p.modes(d, k) = value[d];
              }
          }
        p.chord = ModelOutput::chord_of(input, name);
        probes.push_back(std::move(p));
      }
    std::vector<MultibodyOutput::Station> stations;
    for (const auto &st : stations_fe)
      {
        MultibodyOutput::Station out_station;
        out_station.name     = st.name();
        const unsigned int b = index_of.at(body_name.at(st.sample_points()[0].body()));
        if (reduced_of[b])
          {
            // Modal stress shapes C_0 : sym(grad Phi_k) at the section's samples, computed
            // here from the modes (so a station moved after the reduction is still right).
            const auto                 &modes = mode_fields[b];
            const SymmetricTensor<4, 3> C0 =
                solid->material(body_ids.at(system.bodies()[b].name())).linear_elasticity_tensor();
            out_station.body  = b;
            out_station.modal = st.stress_shapes(modes, C0);
          }
        stations.push_back(std::move(out_station));
      }
    // VTU frames of the recovered fields, when asked for.
    std::vector<unsigned int> body_of_dof(solid->n_dofs(), 0);
    for (const auto &[name, id] : body_ids)
      {
        const auto outside = solid->dofs_outside(id);
        for (unsigned int d = 0; d < outside.size(); ++d)
          if (!outside[d])
            body_of_dof[d] = index_of.at(name);
      }
    const MultibodyFields fields(
        system, body_of_dof, layout.component, layout.x_dof, layout.position, mode_fields);
    const double               vtu_interval = input.get_double("Output/VTU interval");
    std::unique_ptr<VtuWriter> vtu;
    if (vtu_interval > 0.0)
      vtu = std::make_unique<VtuWriter>(*solid, dir);
    double     next_vtu    = 0.0;
    const auto write_frame = [&](const MultibodyState &s) {
      if (!vtu || s.time < next_vtu - 1e-9 * vtu_interval)
        return;
      Vector<double> u, v;
      fields.evaluate(s, u, v);
      vtu->write(s.time, u, v);
      while (next_vtu <= s.time + 1e-9 * vtu_interval)
        next_vtu += vtu_interval;
    };

    MultibodyOutput output(system,
                           std::move(probes),
                           std::move(stations),
                           dir + "/history.csv",
                           {"flexmbd " + std::string(FLEXMBD_VERSION),
                            "input: " + file,
                            "mesh: " + mesh_file,
                            std::string("multibody model, ") + (bdf ? "BDF (IDA)" : "HHT"),
                            "units: the model's (mm, t, s -> N, MPa, mJ in the examples)"});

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

    // The initial state: rigid velocity field v + w x (X - center), at rest modally.
    MultibodyState state;
    state.q = system.reference_configuration();
    state.v.reinit(system.n_velocities());
    const Tensor<1, 3> v0 = text::parse_point(input.get("Initial conditions/Velocity"),
                                              file + ": Initial conditions/Velocity");
    const Tensor<1, 3> w0 = text::parse_point(input.get("Initial conditions/Angular velocity"),
                                              file + ": Initial conditions/Angular velocity");
    const Tensor<1, 3> c0 = text::parse_point(input.get("Initial conditions/Center"),
                                              file + ": Initial conditions/Center");
    for (unsigned int b = 0; b < system.bodies().size(); ++b)
      {
        const Tensor<1, 3> Rdot = v0 + cross_product_3d(w0, system.bodies()[b].origin() - c0);
        for (unsigned int d = 0; d < 3; ++d)
          {
            state.v[system.offset(b) + d]     = Rdot[d];
            state.v[system.offset(b) + 3 + d] = w0[d];
          }
      }
    MultibodyHHT::Parameters hp;
    const double             rho_inf = input.get_double("Time integration/Spectral radius");
    hp.alpha     = rho_inf >= 0.5 && rho_inf <= 1.0 ? (rho_inf - 1.0) / (rho_inf + 1.0)
                                                    : input.get_double("Time integration/HHT alpha");
    hp.tolerance = input.get_double("Multibody/Newton tolerance");
    MultibodyHHT hht(system, hp);
    double       setup_seconds = 0.0;

    const double end_time = input.get_double("Time integration/End time");
    const double interval = input.get_double("Output/Output interval");
    const auto   t0       = std::chrono::steady_clock::now();
    unsigned int steps    = 0;
    std::string  integrator;
    std::vector<std::pair<std::string, double>> numbers;
    const auto                                  write_failure = [&](const std::exception &) {
      std::ofstream info(dir + "/run_info.json");
      info << "{\n  \"status\": \"failed\",\n  \"time_reached\": " << state.time << "\n}\n";
    };
    try
      {
        const double misfit = hht.initialize(state);
        if (misfit > 1e-12 * (1.0 + state.v.linfty_norm()))
          out << "  note: the initial velocities violate the joints (|B v0| = " << misfit
              << "); they are replaced by their projection onto the joints' constraints\n";
        setup_seconds = seconds_since(start);
        if (bdf)
          {
            MultibodyBDF::Parameters bp;
            bp.relative_tolerance = input.get_double("Multibody/Relative tolerance");
            bp.absolute_tolerance = input.get_double("Multibody/Absolute tolerance");
            bp.maximum_order      = input.get_integer("Multibody/Maximum order");
            bp.initial_step = std::min(input.get_double("Time integration/Time step size"), 1e-5);
            check_input(interval > 0.0,
                        file + ": Output/Output interval must be > 0 for Multibody BDF");
            bp.output_interval = interval;
            MultibodyBDF ida(system, bp);
            steps      = ida.run(state, end_time, [&](const MultibodyState &s) {
              if (s.time <= end_time * (1.0 + 1e-9))
                {
                  output.write_row(s);
                  write_frame(s);
                }
            });
            integrator = "Multibody BDF (SUNDIALS IDA, GGL index 2)";
            numbers.emplace_back("jacobians", ida.n_jacobians());
          }
        else
          {
            const double       h       = input.get_double("Time integration/Time step size");
            const unsigned int n_steps = std::lround(end_time / h);
            check_input(std::abs(n_steps * h - end_time) < 1e-9 * end_time,
                        file + ": Multibody HHT: the End time must be a whole number of Time "
                               "step sizes");
            output.write_row(state);
            write_frame(state);
            double next_output = interval;
            for (unsigned int n = 0; n < n_steps; ++n)
              {
                hht.step(state, h);
                ++steps;
                if (interval <= 0.0 || state.time >= next_output - 1e-9 * h || n + 1 == n_steps)
                  {
                    output.write_row(state);
                    write_frame(state);
                    while (next_output <= state.time + 1e-9 * h)
                      next_output += interval;
                  }
              }
            integrator = "Multibody HHT (alpha = " + std::to_string(hp.alpha) + ")";
            numbers.emplace_back("factorizations", hht.n_factorizations());
            numbers.emplace_back("newton_iterations", hht.n_iterations());
          }
      }
    catch (const SolverError &e)
      {
        write_failure(e);
        throw;
      }
    const double  integration_seconds = seconds_since(t0);
    std::ofstream info(dir + "/run_info.json");
    info << std::setprecision(10) << "{\n"
         << "  \"status\": \"completed\",\n"
         << "  \"model\": \"" << file << "\",\n"
         << "  \"mesh\": \"" << mesh_file << "\",\n"
         << "  \"analysis\": \"multibody\",\n"
         << "  \"integrator\": \"" << integrator << "\",\n"
         << "  \"bodies\": " << system.bodies().size() << ",\n"
         << "  \"velocities\": " << system.n_velocities() << ",\n"
         << "  \"constraints\": " << system.n_constraints() << ",\n"
         << "  \"redundant_equations\": " << system.redundant_equations().size() << ",\n"
         << "  \"end_time\": " << state.time << ",\n"
         << "  \"increments\": " << steps << ",\n";
    for (const auto &[key, value] : numbers)
      info << "  \"" << key << "\": " << value << ",\n";
    info << "  \"reduction_seconds\": " << reduction_seconds << ",\n"
         << "  \"setup_seconds\": " << setup_seconds << ",\n"
         << "  \"integration_seconds\": " << integration_seconds << ",\n"
         << "  \"wall_seconds\": " << seconds_since(wall_start) << "\n"
         << "}\n";
    out << "  done: " << steps << " steps, integration " << std::setprecision(4)
        << integration_seconds << " s, " << seconds_since(wall_start) << " s wall\n";
  }
} // namespace flexmbd
