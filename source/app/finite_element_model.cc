#include <deal.II/base/function_parser.h>
#include <deal.II/grid/grid_in.h>
#include <deal.II/numerics/vector_tools.h>

#include <flexmbd/app/finite_element_model.h>
#include <flexmbd/base/input_error.h>
#include <flexmbd/base/root_process.h>
#include <flexmbd/base/text.h>
#include <flexmbd/loads/face_moment.h>
#include <flexmbd/loads/function_amplitude.h>
#include <flexmbd/materials/neo_hooke.h>
#include <flexmbd/materials/st_venant_kirchhoff.h>
#include <flexmbd/mesh/gmsh_mesher.h>
#include <flexmbd/mesh/mesh_partition.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <set>

namespace flexmbd
{
  using namespace dealii;

  namespace
  {
    /** Three ';'-separated expressions; a missing expression list names the entry. */
    std::shared_ptr<FunctionParser<3>>
    vector_expression(const std::string &expressions,
                      const bool         time_dependent,
                      const std::string &context)
    {
      const auto pieces = text::split(expressions, ';');
      check_input(pieces.size() == 3,
                  context + ": expected three expressions separated by ';', got '" + expressions +
                      "'");
      auto f = std::make_shared<FunctionParser<3>>(3);
      try
        {
          f->initialize(time_dependent ? "x,y,z,t" : "x,y,z",
                        pieces,
                        std::map<std::string, double>{{"pi", M_PI}},
                        time_dependent);
          // Evaluate once so a bad expression fails here, not in the middle of the run.
          Vector<double> probe(3);
          f->vector_value(Point<3>(), probe);
        }
      catch (const std::exception &e)
        {
          throw InputError(context + ": cannot parse '" + expressions + "'");
        }
      return f;
    }
    /**
     * Create the output folder @p folder (and its parents); an InputError names Output
     * directory, and says so when a file stands where the folder should be.
     */
    void
    create_output_folder(const std::string &file,
                         const std::string &directory,
                         const std::string &folder)
    {
      const std::string where = file + ": Output directory: ";
      for (auto p = std::filesystem::path(folder); !p.empty(); p = p.parent_path())
        {
          std::error_code error;
          if (std::filesystem::exists(p, error))
            {
              check_input(std::filesystem::is_directory(p, error),
                          where + "cannot create '" + folder + "': '" + p.string() +
                              "' is a file, not a folder");
              break;
            }
          if (p == p.parent_path())
            break;
        }
      try
        {
          std::filesystem::create_directories(folder);
        }
      catch (const std::exception &)
        {
          throw InputError(where + "cannot create '" + folder + "'" +
                           (folder == directory ? "" : " (in '" + directory + "')"));
        }
    }
  } // namespace

  FiniteElementModel::FiniteElementModel(const ModelInput &input)
      : prm(input)
  {
    mesh_parameters.parse(input);
    discretization.parse(input);
    linear_solver.parse(input);
    initial_conditions.parse(input);
    parts.parse(input);
    output.parse(input);
    build_mesh();
    build_amplitudes();
    build_bodies();
    build_prescribed_motions_and_loads();
  }

  void
  FiniteElementModel::build_mesh()
  {
    const std::string where = prm.file() + ": Mesh";
    msh_file                = mesh_parameters.mesh_file;
    // gmsh, the output folder and the checks of the .msh happen once, on rank 0; the others
    // wait for the file's name (and get rank 0's input error, if any, as their own).
    run_on_rank_zero(communicator, [&]() {
      if (msh_file.empty())
        {
          const std::string &geo = mesh_parameters.geometry_file;
          check_input(std::filesystem::exists(geo),
                      where + "/Geometry file: '" + geo + "' does not exist");
          // Generated meshes are outputs: they go to the output folder, not the source tree.
          create_output_folder(prm.file(), output.directory, output.directory + "/meshes");
          try
            {
              msh_file = GmshMesher::mesh(
                  geo, mesh_parameters.geometry_parameters, output.directory + "/meshes");
            }
          catch (const InputError &e)
            {
              throw InputError(where + "/Geometry file: " + e.what());
            }
        }
      check_input(std::filesystem::exists(msh_file),
                  where + "/Mesh file: '" + msh_file + "' does not exist");
      names = std::make_unique<PhysicalNames>(msh_file);
      // gmsh writes only the elements of physical groups: without a volume group there are
      // no hexahedra, and deal.II's reader would fail with no hint of why.
      check_input(!names->names(3).empty(),
                  where + (mesh_parameters.mesh_file.empty() ? "/Geometry file" : "/Mesh file") +
                      ": mesh '" + msh_file +
                      "' has no volume physical group (it has: " + names->listing() +
                      "); every body needs one, e.g. 'Physical Volume(\"NAME\") = {...};' in "
                      "the .geo");
    });
    if (is_distributed(communicator))
      {
        msh_file = Utilities::MPI::broadcast(communicator, msh_file, 0);
        if (!names)
          names = std::make_unique<PhysicalNames>(msh_file);
      }

    // The serial mesh is read on rank 0 only; several ranks get their parts of it.
    mesh = MeshPartition::create(
        [&](Triangulation<3> &serial) {
          GridIn<3> grid_in;
          grid_in.attach_triangulation(serial);
          std::ifstream in(msh_file);
          try
            {
              grid_in.read_msh(in);
            }
          catch (const std::exception &e)
            {
              throw InputError(where + ": cannot read mesh '" + msh_file +
                               "' (an ASCII msh 4.1 or 2.2 of linear hexahedra is needed)");
            }
        },
        communicator);
  }

  std::shared_ptr<const Amplitude>
  FiniteElementModel::amplitude(const std::string &name, const std::string &context) const
  {
    if (name.empty())
      return std::make_shared<ConstantAmplitude>(1.0);
    const auto it = amplitudes.find(name);
    check_input(it != amplitudes.end(),
                context + ": unknown amplitude '" + name + "' (not listed in Amplitudes)");
    return it->second;
  }

  void
  FiniteElementModel::build_amplitudes()
  {
    // Sums refer to other amplitudes: build the plain ones first, then the sums, in order.
    for (const bool sums : {false, true})
      for (const auto &a : parts.amplitudes)
        {
          const std::string ctx = prm.file() + ": Amplitude " + a.name;
          if ((a.type == AmplitudeParameters::Type::sum) != sums)
            continue;
          if (a.type == AmplitudeParameters::Type::constant)
            amplitudes[a.name] = std::make_shared<ConstantAmplitude>(a.value);
          else if (a.type == AmplitudeParameters::Type::step ||
                   a.type == AmplitudeParameters::Type::smooth_step)
            amplitudes[a.name] = std::make_shared<RampAmplitude>(
                a.type == AmplitudeParameters::Type::step ? RampAmplitude::Shape::cubic_step
                                                          : RampAmplitude::Shape::smooth_step,
                a.start_time,
                a.end_time,
                a.start_value,
                a.end_value);
          else if (a.type == AmplitudeParameters::Type::table)
            amplitudes[a.name] = TableAmplitude::from_csv(a.table_file, ctx + "/Table file");
          else if (a.type == AmplitudeParameters::Type::function)
            try
              {
                amplitudes[a.name] = std::make_shared<FunctionAmplitude>(a.expression, a.constants);
              }
            catch (const InputError &e)
              {
                throw InputError(ctx + "/Expression: " + e.what());
              }
          else
            {
              auto sum = std::make_shared<SumAmplitude>();
              for (const auto &[coefficient, other] : a.terms)
                sum->add_term(coefficient, amplitude(other, ctx + "/Terms"));
              amplitudes[a.name] = sum;
            }
        }
  }

  void
  FiniteElementModel::build_bodies()
  {
    const std::string             file = prm.file();
    std::vector<SolidModel::Body> solid_bodies;
    check_input(!parts.bodies.empty(), file + ": Bodies: list at least one body");
    std::set<unsigned int> claimed;
    for (const auto &b : parts.bodies)
      {
        const std::string  ctx = file + ": Body " + b.name;
        const unsigned int tag = names->tag(b.physical_group, 3, ctx + "/Physical group");
        check_input(claimed.insert(tag).second,
                    ctx + ": physical group '" + b.physical_group +
                        "' already belongs to another body");
        std::shared_ptr<const Material> material;
        try
          {
            if (b.material_model == BodyParameters::MaterialModel::neo_hookean)
              material = std::make_shared<NeoHooke>(b.youngs_modulus, b.poissons_ratio, b.density);
            else
              material = std::make_shared<StVenantKirchhoff>(
                  b.youngs_modulus, b.poissons_ratio, b.density);
          }
        catch (const InputError &e)
          {
            throw InputError(ctx + ": " + e.what());
          }
        check_input(!b.rigid_in_transient || prm.get("Analysis") == "Transient",
                    ctx + "/Model: Rigid is for Analysis = Transient (the Multibody analysis "
                          "takes Multibody model = Rigid)");
        check_input(!b.substructure_in_transient || prm.get("Analysis") == "Transient",
                    ctx + "/Model: Substructure is for Analysis = Transient (the Multibody "
                          "analysis takes Multibody model = Reduced)");
        solid_bodies.push_back({b.name,
                                static_cast<material_id>(tag),
                                material,
                                b.rigid_in_transient,
                                b.rigid_stiffness_factor,
                                b.substructure_in_transient});
        bodies.emplace_back(b.name, static_cast<material_id>(tag));
      }
    for (const auto &[group, tag] : names->names(3))
      check_input(claimed.count(tag) > 0,
                  file + ": Bodies: the mesh's volume group '" + group +
                      "' belongs to no body (list it in Bodies)");

    // The model's own checks, each with the entry that sets the value.
    try
      {
        SolidModel::check_degree(discretization.degree);
      }
    catch (const InputError &e)
      {
        throw InputError(file + ": Discretization/Polynomial degree: " + e.what());
      }
    try
      {
        SolidModel::check_linear_solver(linear_solver.solver, mesh->get_communicator());
      }
    catch (const InputError &e)
      {
        throw InputError(file + ": Linear solver/Type: " + e.what());
      }
    solid_model = std::make_unique<SolidModel>(*mesh,
                                               solid_bodies,
                                               discretization.degree,
                                               discretization.formulation,
                                               discretization.damping,
                                               linear_solver.solver);
  }

  void
  FiniteElementModel::build_prescribed_motions_and_loads()
  {
    const std::string file = prm.file();
    for (const auto &bc : parts.boundary_conditions)
      {
        const std::string  ctx  = file + ": Boundary condition " + bc.name;
        const unsigned int face = names->tag(bc.face, 2, ctx + "/Face");
        check_input(rigid_body_with_face(face).empty(),
                    ctx + "/Face: " + bc.face + " is a face of the rigid body " +
                        rigid_body_with_face(face) +
                        " (Model = Rigid), whose nodes follow its rigid motion: hold it by a "
                        "joint (to the ground) instead");
        const std::string substructure = rigid_body_with_face(face, true);
        check_input(substructure.empty(),
                    ctx + "/Face: " + bc.face + " is a face of the substructure " + substructure +
                        " (Model = Substructure), whose nodes follow its frame and modes: hold "
                        "it by a joint (to the ground) instead");
        solid_model->add_prescribed_motion(face,
                                           bc.components,
                                           vector_expression(bc.values, true, ctx + "/Values"),
                                           amplitude(bc.amplitude, ctx + "/Amplitude"));
      }

    for (const auto &load : parts.loads)
      {
        const std::string ctx  = file + ": Load " + load.name;
        const auto        ampl = amplitude(load.amplitude, ctx + "/Amplitude");
        if (load.type == LoadParameters::Type::moment)
          continue; // attached to a face after setup(), with the couplings
        if (load.type == LoadParameters::Type::traction)
          solid_model->add_traction(names->tag(load.face, 2, ctx + "/Face"), load.vector, ampl);
        else
          {
            std::vector<SolidModel::Body> targets;
            for (const auto &b : solid_model->bodies())
              if (load.body.empty() || b.name == load.body)
                targets.push_back(b);
            check_input(!targets.empty(),
                        ctx + "/Body: unknown body '" + load.body + "' (not listed in Bodies)");
            for (const auto &b : targets)
              solid_model->add_body_force(b.id,
                                          load.type == LoadParameters::Type::gravity
                                              ? b.material->density() * load.vector
                                              : load.vector,
                                          ampl);
          }
      }
    solid_model->setup();
  }

  std::string
  FiniteElementModel::rigid_body_with_face(const unsigned int face, const bool substructure) const
  {
    // Each rank looks at its own cells; the rigid bodies' ids are the same on all.
    int found = -1;
    for (const auto &cell : mesh->active_cell_iterators())
      if (cell->is_locally_owned() &&
          (substructure ? solid_model->is_substructure(cell->material_id())
                        : solid_model->is_rigid(cell->material_id())))
        for (const auto &f : cell->face_iterators())
          if (f->at_boundary() && f->boundary_id() == face)
            found = cell->material_id();
    found = Utilities::MPI::max(found, mesh->get_communicator());
    return found < 0 ? std::string() : body_name(static_cast<material_id>(found));
  }

  void
  FiniteElementModel::add_couplings()
  {
    // The model evaluates its couplings in the order they are added: the joints, the face
    // moments, then the drivers (which add_joint builds with their joints).
    stiffness_copy.reset(); // a kept reference stiffness lacks them
    for (const auto &joint : parts.joints)
      add_joint(joint);
    for (const auto &load : parts.loads)
      if (load.type == LoadParameters::Type::moment)
        add_face_moment(load);
    for (const auto &driver : fe_drivers)
      solid_model->add_coupling(driver);
  }

  bool
  FiniteElementModel::has_nitsche_joints() const
  {
    return std::any_of(
        fe_joints.begin(), fe_joints.end(), [](const auto &j) { return j->is_nitsche(); });
  }

  void
  FiniteElementModel::add_joint(const JointParameters &j)
  {
    const std::string   file = prm.file();
    const std::string   ctx  = file + ": Joint " + j.name;
    const Tensor<1, 3> &axis = j.axis;
    for (const auto &face : {j.face, j.other_face})
      if (!face.empty())
        {
          const unsigned int tag =
              names->tag(face, 2, ctx + (face == j.face ? "/Face" : "/Other face"));
          const auto it = joint_faces.find(tag);
          check_input(it == joint_faces.end() ||
                          std::abs(std::abs(it->second.second * axis) / axis.norm() /
                                       it->second.second.norm() -
                                   1.0) < 1e-12,
                      ctx + ": face " + face + " is also used by Joint " +
                          (it == joint_faces.end() ? std::string() : it->second.first) +
                          " with another axis");
          joint_faces[tag] = {j.name, axis};
        }
    std::shared_ptr<Attachment> a, b;
    try
      {
        a = solid_model->make_attachment(j.face, names->tag(j.face, 2, ctx + "/Face"), axis);
        if (!j.other_face.empty())
          b = solid_model->make_attachment(j.other_face,
                                           names->tag(j.other_face, 2, ctx + "/Other face"),
                                           axis,
                                           a->inplane_axis());
      }
    catch (const InputError &e)
      {
        throw InputError(ctx + ": " + e.what());
      }
    double E = solid_model->material(a->body()).youngs_modulus();
    if (b)
      E = std::max(E, solid_model->material(b->body()).youngs_modulus());
    const double kappa = j.penalty_factor * E * a->area() / a->element_size();
    const auto   type  = j.fixed ? RevoluteJoint::Type::fixed : RevoluteJoint::Type::revolute;
    try
      {
        std::shared_ptr<const FaceStressResultant> resultant_a, resultant_b;
        if (j.nitsche)
          for (const Attachment *face : {a.get(), b.get()})
            if (face != nullptr && solid_model->is_rigid(face->body()))
              throw InputError(ctx +
                               "/Enforcement: Nitsche's multiplier is the face stress of a "
                               "deformable body, and body " +
                               body_name(face->body()) +
                               " is rigid (Model = Rigid): use Enforcement = Penalty");
        if (j.nitsche)
          {
            const auto material_of = [this](const material_id id) -> const Material & {
              return solid_model->material(id);
            };
            const bool linear =
                solid_model->kinematic_formulation() == Formulation::geometrically_linear;
            const auto resultant = [&](const std::string                 &face,
                                       const std::string                 &entry,
                                       const std::shared_ptr<Attachment> &attachment) {
              return std::make_shared<FaceStressResultant>(solid_model->dof_handler(),
                                                           solid_model->reference_mapping(),
                                                           names->tag(face, 2, ctx + entry),
                                                           attachment->reference_point(),
                                                           axis,
                                                           material_of,
                                                           linear);
            };
            resultant_a = resultant(j.face, "/Face", a);
            if (b)
              resultant_b = resultant(j.other_face, "/Other face", b);
          }
        auto joint =
            std::make_shared<RevoluteJoint>(j.name, type, a, b, kappa, resultant_a, resultant_b);
        try
          {
            solid_model->add_coupling(joint);
          }
        catch (const InputError &e)
          {
            throw InputError("Joint " + j.name + ": " + e.what()); // the file added below
          }
        fe_joints.push_back(joint);
        if (!j.driver_amplitude.empty())
          {
            // The rotational penalty matches the director term of the joint (Eq. 22).
            auto driver = std::make_shared<RotationDriver>(
                j.name,
                a,
                b,
                j.driven_rotation,
                amplitude(j.driver_amplitude, ctx + "/Driver amplitude"),
                kappa * a->axial_inertia());
            fe_drivers.push_back(driver);
          }
      }
    catch (const InputError &e)
      {
        throw InputError(file + ": " + e.what());
      }
  }

  dealii::Point<3>
  FiniteElementModel::face_reference_point(const std::string &face,
                                           const std::string &context) const
  {
    const unsigned int tag = face_tag(face, context);
    try
      {
        // The centroid does not depend on the axis; any unit vector builds the attachment.
        return solid_model->make_attachment(face, tag, Tensor<1, 3>({0.0, 0.0, 1.0}))
            ->reference_point();
      }
    catch (const InputError &e)
      {
        throw InputError(context + ": " + e.what());
      }
  }

  void
  FiniteElementModel::add_face_moment(const LoadParameters &load)
  {
    const std::string           ctx = prm.file() + ": Load " + load.name;
    std::shared_ptr<Attachment> attachment;
    try
      {
        attachment = solid_model->make_attachment(
            load.face, names->tag(load.face, 2, ctx + "/Face"), load.vector);
      }
    catch (const InputError &e)
      {
        throw InputError(ctx + ": " + e.what());
      }
    solid_model->add_coupling(std::make_shared<FaceMoment>(
        attachment, load.vector.norm(), amplitude(load.amplitude, ctx + "/Amplitude")));
  }

  void
  FiniteElementModel::print_summary(std::ostream &out) const
  {
    out << "flexmbd " << FLEXMBD_VERSION << ": " << prm.file() << '\n'
        << "  mesh        " << msh_file << " (" << mesh->n_global_active_cells() << " hexahedra)\n"
        << "  elements    FE_Q(" << solid_model->degree() << ")^3, "
        << to_string(solid_model->kinematic_formulation()) << '\n'
        << "  DoFs        " << solid_model->n_dofs() << '\n';
    if (is_distributed(solid_model->communicator()))
      {
        // Collective: every rank prints its summary (only rank 0's reaches the terminal).
        const MeshPartition::Facts facts =
            MeshPartition::gather_facts(*mesh, solid_model->communicator());
        const auto owned = Utilities::MPI::gather(
            solid_model->communicator(), solid_model->dof_handler().n_locally_owned_dofs());
        out << "  MPI ranks   " << Utilities::MPI::n_mpi_processes(solid_model->communicator())
            << ": owned cells / ghost cells / owned DoFs per rank";
        for (std::size_t r = 0; r < owned.size() && r < facts.ranks.size(); ++r)
          out << (r ? ", " : " ") << facts.ranks[r].owned_cells << '/' << facts.ranks[r].ghost_cells
              << '/' << owned[r];
        out << '\n';
      }
    for (const auto &b : solid_model->bodies())
      out << "  body " << std::setw(6) << std::left << b.name << std::right << " mass "
          << std::setprecision(10) << solid_model->mass_of(b.id) << " ("
          << (b.rigid ? "rigid: its nodes follow four, " : "") << b.material->name()
          << ", E = " << b.material->youngs_modulus()
          << (b.rigid ? " x " + std::to_string(b.rigid_stiffness_factor) + " in its cells" : "")
          << ")\n";
    if (joints_are_constraints)
      for (const auto &j : parts.joints)
        out << "  joint " << std::setw(5) << std::left << j.name << std::right
            << " constraint (Lagrange multipliers)\n";
    for (const auto &j : fe_joints)
      out << "  joint " << std::setw(5) << std::left << j->name() << std::right
          << (j->is_nitsche() ? " Nitsche" : " penalty") << '\n';
  }

  IntegrationState
  FiniteElementModel::initial_state() const
  {
    const std::string file = prm.file();
    IntegrationState  state;
    solid_model->initialize_vector(state.u);
    solid_model->interpolate_rigid_velocity(initial_conditions.velocity,
                                            initial_conditions.angular_velocity,
                                            initial_conditions.center,
                                            state.v);
    const std::string &field = initial_conditions.velocity_field;
    if (!field.empty())
      {
        FieldVector extra;
        solid_model->initialize_vector(extra);
        VectorTools::interpolate(
            solid_model->reference_mapping(),
            solid_model->dof_handler(),
            *vector_expression(field, false, file + ": Initial conditions/Velocity field"),
            extra);
        state.v += extra;
      }
    return state;
  }

  const std::string &
  FiniteElementModel::open_output_directory() const
  {
    run_on_rank_zero(communicator, [this]() {
      create_output_folder(prm.file(), output.directory, output.directory);
      prm.write_effective(output.directory + "/parameters.prm");
    });
    return output.directory;
  }

  material_id
  FiniteElementModel::body_id(const std::string &name) const
  {
    for (const auto &[body, id] : bodies)
      if (body == name)
        return id;
    throw InputError(prm.file() + ": '" + name + "' is not one of the Bodies");
  }

  const std::string &
  FiniteElementModel::body_name(const material_id id) const
  {
    for (const auto &b : bodies)
      if (b.second == id)
        return b.first;
    throw std::logic_error("FiniteElementModel: no body has material id " + std::to_string(id));
  }

  const SparseMatrix<double> &
  FiniteElementModel::reference_stiffness(const bool with_couplings)
  {
    // The tangent at the initial prescribed values (zero stress): the elements, with or
    // without the joints' and drivers' penalty Hessians.
    // A serial copy for the reductions, which run on one rank.
    if (stiffness_copy && stiffness_copy_with_couplings == with_couplings)
      return stiffness_copy->matrix();
    FieldVector u;
    solid_model->initialize_vector(u);
    solid_model->set_prescribed_values(0.0, u);
    SystemForces        forces;
    TangentCoefficients stiffness_only{0.0, 0.0, 1.0, with_couplings};
    solid_model->evaluate(0.0, u, FieldVector(), forces, &stiffness_only);
    stiffness_copy                = std::make_unique<SerialMatrix>(solid_model->last_tangent());
    stiffness_copy_with_couplings = with_couplings;
    return stiffness_copy->matrix();
  }

} // namespace flexmbd
