#include <deal.II/base/mpi.h>

#include <flexmbd/app/parameters/reduction_parameters.h>
#include <flexmbd/app/reduced_body_modes.h>
#include <flexmbd/app/transient_substructures.h>
#include <flexmbd/base/input_error.h>
#include <flexmbd/multibody/rigid_body_properties.h>

namespace flexmbd
{
  using namespace dealii;

  TransientSubstructures::TransientSubstructures(const ModelInput   &input,
                                                 FiniteElementModel &model,
                                                 std::ostream       &out)
      : input(input)
      , model(model)
  {
    const std::string file = input.file();
    for (const auto &body : model.components().bodies)
      if (body.substructure_in_transient)
        names.push_back(body.name);
    if (names.empty())
      return;
    check_input(Utilities::MPI::n_mpi_processes(model.mpi_communicator()) == 1,
                file + ": Body " + names.front() +
                    "/Model: Substructure runs on one MPI rank so far (its modes are fields "
                    "of the serial mesh); run on one rank or use Model = Finite elements");
    for (const auto &joint : model.components().joints)
      for (const std::string &face : {joint.face, joint.other_face})
        if (!face.empty() && joint.nitsche)
          {
            const std::string ctx        = file + ": Joint " + joint.name;
            const auto        attachment = model.solid().make_attachment(
                face, model.face_tag(face, ctx + "/Face"), joint.axis);
            check_input(!model.solid().is_substructure(attachment->body()),
                        ctx + "/Enforcement: Nitsche needs the face stress of the cells, and a "
                              "substructure's cells are not integrated: use Enforcement = "
                              "Penalty on its faces");
          }

    ReductionParameters reduction;
    reduction.parse(input);
    std::vector<SubstructureKinematics::Body> bodies;
    for (const auto &body : model.components().bodies)
      {
        if (!body.substructure_in_transient)
          continue;
        const std::string ctx  = file + ": Body " + body.name;
        const auto        uses = interfaces_of(body.name);
        check_input(!uses.empty(),
                    ctx + "/Model: a substructure needs an interface (a joint or a load on one "
                          "of its faces)");
        if (body.attached_frame)
          {
            bool        used = false;
            std::string list;
            for (const auto &f : uses)
              {
                used = used || f.face == body.frame_interface;
                list += (list.empty() ? "" : ", ") + f.face;
              }
            check_input(used,
                        ctx + "/Frame interface: " + body.frame_interface +
                            " is not an interface of the body (its joints and loads use " + list +
                            ")");
          }
        std::unique_ptr<ReducedModel> rom;
        if (body.reduced_model_file.empty())
          {
            out << "  reducing substructure " << body.name << " (" << uses.size() << " interfaces, "
                << body.n_normal_modes << " normal modes)\n";
            rom = reduced_body_source::reduce(file, body, model, uses, reduction);
          }
        else
          rom = reduced_body_source::read(file, body, model, uses);

        const material_id            id = model.body_id(body.name);
        const RigidBodyProperties    props(model.triangulation(), id, model.solid().material(id));
        const ReducedBodyModes       modes(*rom,
                                     props.center_of_mass(),
                                     body.attached_frame ? body.frame_interface : "",
                                     reduction.modal_damping,
                                     ctx);
        SubstructureKinematics::Body s;
        s.id          = id;
        s.name        = body.name;
        s.origin      = modes.frame_origin();
        s.modes       = modes.fields();
        s.eigenvalues = modes.eigenvalues();
        s.damping     = modes.damping_ratios();
        bodies.push_back(std::move(s));
        if (body.reduced_model_file.empty())
          reduced_here[body.name] = std::move(rom);
      }
    try
      {
        model.solid().set_up_substructures(std::move(bodies));
      }
    catch (const InputError &e)
      {
        throw InputError(file + ": " + e.what());
      }
  }

  std::vector<InterfaceUse>
  TransientSubstructures::interfaces_of(const std::string &name) const
  {
    const std::string         file = input.file();
    std::vector<InterfaceUse> uses;
    const auto                use =
        [&](const std::string &face, const Tensor<1, 3> &axis, const std::string &ctx) {
          auto attachment = model.solid().make_attachment(face, model.face_tag(face, ctx), axis);
          if (model.body_name(attachment->body()) != name)
            return;
          for (const auto &u : uses)
            if (u.face == face)
              return;
          uses.push_back({face, attachment, ctx});
        };
    for (const auto &joint : model.components().joints)
      {
        const std::string ctx = file + ": Joint " + joint.name;
        use(joint.face, joint.axis, ctx + "/Face");
        if (!joint.other_face.empty())
          use(joint.other_face, joint.axis, ctx + "/Other face");
      }
    for (const auto &load : model.components().loads)
      if (!load.face.empty())
        use(load.face,
            load.vector.norm() > 0.0 ? load.vector : Tensor<1, 3>({0, 0, 1}),
            file + ": Load " + load.name + "/Face");
    return uses;
  }

  void
  TransientSubstructures::save_reduced(const std::string &directory) const
  {
    for (const auto &[name, rom] : reduced_here)
      rom->save(directory + "/" + name + ".rom.h5");
  }
} // namespace flexmbd
