#include <flexmbd/app/history_input.h>
#include <flexmbd/app/multibody_model.h>
#include <flexmbd/app/reduced_body_modes.h>
#include <flexmbd/app/reduced_body_source.h>
#include <flexmbd/base/input_error.h>
#include <flexmbd/base/text.h>
#include <flexmbd/base/wall_clock.h>
#include <flexmbd/multibody/rigid_body_properties.h>
#include <flexmbd/postprocessing/field_sampler.h>
#include <flexmbd/rom/interface_coordinates.h>

#include <chrono>
#include <cmath>
#include <iomanip>

namespace flexmbd
{
  using namespace dealii;

  MultibodyModel::MultibodyModel(const ModelInput &input, std::ostream &out)
      : input(input)
      , out(out)
      , model(input)
  {
    model.joints_are_constraints = true;
    reduction.parse(input);
    check_supported();
    redundancy_tolerance = input.get_double("Multibody/Redundancy tolerance");
    read_joints_and_moments();
    read_reduced_models();
    check_outputs();
  }

  void
  MultibodyModel::check_outputs() const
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
  MultibodyModel::check_supported() const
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
    check_input(model.initial_condition_parameters().velocity_field.empty(),
                file + ": Initial conditions/Velocity field is not available in the "
                       "multibody analysis (use Velocity and Angular velocity)");
  }

  std::string
  MultibodyModel::use_face(const std::string  &face,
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
  MultibodyModel::read_joints_and_moments()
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
  MultibodyModel::read_reduced_models()
  {
    const std::string file = input.file();
    for (const auto &body : model.components().bodies)
      {
        const std::string &name = body.name;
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
        if (!body.reduced_model_file.empty()) // else reduced in the run
          files[name] = reduced_body_source::read(input.file(), body, model, uses.at(name));
      }
  }

  void
  MultibodyModel::add_rigid_body(const std::string &name)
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
    index_of[name] = multibody.add_body(std::move(body));
    reduced_of.push_back(nullptr);
    mode_fields.emplace_back();
    body_summary << "    " << name << ": rigid, m = " << props.mass() << '\n';
  }

  std::unique_ptr<ReducedModel>
  MultibodyModel::reduced_model(const BodyParameters &body, const std::string &dir)
  {
    const std::string &name = body.name;
    if (files.count(name))
      return std::move(files[name]);
    const auto t0  = std::chrono::steady_clock::now();
    auto       rom = reduced_body_source::reduce(input.file(), body, model, uses[name], reduction);
    rom->save(dir + "/" + name + ".rom.h5");
    seconds_reducing += seconds_since(t0);
    return rom;
  }

  void
  MultibodyModel::add_reduced_body(const BodyParameters &body_parameters, const std::string &dir)
  {
    const std::string          &name  = body_parameters.name;
    const SolidModel           &solid = model.solid();
    const material_id           id    = model.body_id(name);
    const RigidBodyProperties   props(model.triangulation(), id, solid.material(id));
    const std::string          &rom_file = body_parameters.reduced_model_file;
    auto                        rom      = reduced_model(body_parameters, dir);
    const ReducedBodyModes      frame(*rom,
                                 props.center_of_mass(),
                                 body_parameters.attached_frame ? body_parameters.frame_interface
                                                                     : "",
                                 reduction.modal_damping,
                                 input.file() + ": Body " + name);
    const Tensor<1, 3>         &X0          = frame.frame_origin();
    const FullMatrix<double>   &Qf          = frame.coordinates();
    const auto                 &eigenvalues = frame.eigenvalues();
    std::vector<Vector<double>> modes       = frame.fields();
    std::vector<bool>           on_body     = solid.dofs_outside(id);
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
                           frame.damping_ratios());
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
      body.set_geometric_stiffness(frame.geometric_stiffness(), !body_parameters.attached_frame);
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
    index_of[name] = multibody.add_body(std::move(body));
    reduced_models.push_back(std::move(rom));
    reduced_of.push_back(reduced_models.back().get());
    mode_fields.push_back(std::move(modes));
  }

  void
  MultibodyModel::build(const std::string &dir)
  {
    for (const auto &body : model.components().bodies)
      if (body.rigid)
        add_rigid_body(body.name);
      else
        add_reduced_body(body, dir);
    add_joints_and_moments();
    multibody.setup(redundancy_tolerance);
    for (const auto &name : multibody.redundant_equations())
      check_input(name.substr(name.find('/')) != "/drive",
                  input.file() + ": Joint " + name.substr(0, name.find('/')) +
                      "/Driver amplitude: the driven rotation is already fixed by the other "
                      "joints (its equation is redundant); drive another joint");
    print_system();
  }

  void
  MultibodyModel::add_joints_and_moments()
  {
    const auto end_of = [&](const std::string &body, const std::string &face) {
      RevoluteConstraint::End end;
      end.body = index_of.at(body);
      end.face = multibody.bodies()[end.body].find_interface(face);
      return end;
    };
    for (const auto &j : joint_inputs)
      {
        const auto              a = end_of(j.body_a, j.face_a);
        RevoluteConstraint::End b;
        if (!j.face_b.empty())
          b = end_of(j.body_b, j.face_b);
        const Tensor<1, 3> ground = multibody.bodies()[a.body].origin() +
                                    multibody.bodies()[a.body].interfaces()[a.face].offset;
        RevoluteConstraint joint(j.name, a, b, j.axis, ground);
        if (j.driver)
          joint.drive(j.driven_rotation, j.driver);
        multibody.add_joint(std::move(joint));
      }
    for (const auto &m : moment_inputs)
      {
        const auto e = end_of(m.body, m.face);
        multibody.add_moment(
            {m.name, static_cast<unsigned int>(e.body), e.face, m.moment, m.amplitude});
      }
  }

  void
  MultibodyModel::print_system() const
  {
    const auto &redundant = multibody.redundant_equations();
    out << "  multibody model: " << multibody.bodies().size() << " bodies, "
        << multibody.n_velocities() << " velocities, " << multibody.n_constraints()
        << " constraint equations kept";
    if (!redundant.empty())
      {
        out << ", " << redundant.size() << " redundant dropped (";
        for (unsigned int i = 0; i < redundant.size(); ++i)
          out << (i ? ", " : "") << redundant[i];
        out << ")";
      }
    out << '\n' << body_summary.str();
    if (seconds_reducing > 0.0)
      out << "  reductions: " << std::setprecision(3) << seconds_reducing << " s\n";
  }

  HistoryLayout
  MultibodyModel::history_layout() const
  {
    std::vector<std::string> joint_names, driver_names;
    for (const auto &j : multibody.joints())
      {
        joint_names.push_back(j.name());
        if (j.is_driven())
          driver_names.push_back(j.name());
      }
    return history_input::layout(input.file(), model, joint_names, driver_names);
  }

  std::unique_ptr<MultibodyHistorySource>
  MultibodyModel::history_source() const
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
            p.face = multibody.bodies()[p.body].find_interface(face);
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
                solid.material(model.body_id(multibody.bodies()[b].name()))
                    .linear_elasticity_tensor();
            station.body  = b;
            station.modal = st.stress_shapes(mode_fields[b], C0);
          }
        stations.push_back(std::move(station));
      }
    return std::make_unique<MultibodyHistorySource>(
        multibody, std::move(probes), std::move(stations));
  }

  MultibodyFields
  MultibodyModel::fields() const
  {
    const SolidModel         &solid = model.solid();
    std::vector<unsigned int> body_of_dof(solid.n_dofs(), 0);
    for (const auto &[name, id] : model.body_ids())
      {
        const auto outside = solid.dofs_outside(id);
        for (unsigned int d = 0; d < outside.size(); ++d)
          if (!outside[d])
            body_of_dof[d] = index_of.at(name);
      }
    const auto layout = solid.nodal_layout();
    return MultibodyFields(
        multibody, body_of_dof, layout.component, layout.x_dof, layout.position, mode_fields);
  }

  MultibodyState
  MultibodyModel::initial_state() const
  {
    MultibodyState state;
    state.q = multibody.reference_configuration();
    state.v.reinit(multibody.n_velocities());
    const auto        &ic = model.initial_condition_parameters();
    const Tensor<1, 3> v0 = ic.velocity, w0 = ic.angular_velocity, c0 = ic.center;
    for (unsigned int b = 0; b < multibody.bodies().size(); ++b)
      {
        const Tensor<1, 3> Rdot = v0 + cross_product_3d(w0, multibody.bodies()[b].origin() - c0);
        for (unsigned int d = 0; d < 3; ++d)
          {
            state.v[multibody.offset(b) + d]     = Rdot[d];
            state.v[multibody.offset(b) + 3 + d] = w0[d];
          }
      }
    return state;
  }

  std::vector<std::pair<std::string, std::string>>
  MultibodyModel::identity() const
  {
    std::vector<std::string> bodies;
    // A body in an attached frame adds its frame interface (the same count of modes in
    // another frame is another state).
    for (const auto &body : model.components().bodies)
      {
        const unsigned int b = index_of.at(body.name);
        bodies.push_back(std::to_string(multibody.bodies()[b].n_modes()) +
                         (!body.rigid && body.attached_frame ? "@" + body.frame_interface : ""));
      }
    return {{"modes per body", text::join(bodies)},
            {"velocities", std::to_string(multibody.n_velocities())},
            {"constraints", std::to_string(multibody.n_constraints())}};
  }
} // namespace flexmbd
