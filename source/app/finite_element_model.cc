#include <deal.II/base/function_parser.h>
#include <deal.II/grid/grid_in.h>
#include <deal.II/numerics/vector_tools.h>

#include <flexmbd/app/finite_element_model.h>
#include <flexmbd/base/input_error.h>
#include <flexmbd/base/text.h>
#include <flexmbd/materials/neo_hooke.h>
#include <flexmbd/materials/st_venant_kirchhoff.h>
#include <flexmbd/mesh/gmsh_mesher.h>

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
  } // namespace

  FiniteElementModel::FiniteElementModel(const ModelInput &input)
      : prm(input)
  {
    mesh_parameters.parse(input);
    discretization.parse(input);
    linear_solver.parse(input);
    initial_conditions.parse(input);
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
    if (msh_file.empty())
      {
        const std::string &geo = mesh_parameters.geometry_file;
        check_input(std::filesystem::exists(geo),
                    where + "/Geometry file: '" + geo + "' does not exist");
        msh_file = GmshMesher::mesh(geo, mesh_parameters.geometry_parameters);
      }
    check_input(std::filesystem::exists(msh_file),
                where + "/Mesh file: '" + msh_file + "' does not exist");
    names = std::make_unique<PhysicalNames>(msh_file);
    GridIn<3> grid_in;
    grid_in.attach_triangulation(mesh);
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
    const auto list = prm.get_list("Amplitudes");
    // Sums refer to other amplitudes: build the plain ones first, then the sums, in order.
    for (const bool sums : {false, true})
      for (const auto &name : list)
        {
          const std::string s    = "Amplitude " + name + "/";
          const std::string ctx  = prm.file() + ": Amplitude " + name;
          const std::string type = prm.get(s + "Type");
          if ((type == "Sum") != sums)
            continue;
          if (type == "Constant")
            amplitudes[name] = std::make_shared<ConstantAmplitude>(prm.get_double(s + "Value"));
          else if (type == "Step" || type == "Smooth step")
            {
              const double t0 = prm.get_double(s + "Start time");
              const double t1 = prm.get_double(s + "End time");
              check_input(t1 > t0, ctx + ": End time must be greater than Start time");
              amplitudes[name] = std::make_shared<RampAmplitude>(
                  type == "Step" ? RampAmplitude::Shape::cubic_step
                                 : RampAmplitude::Shape::smooth_step,
                  t0,
                  t1,
                  prm.get_double(s + "Start value"),
                  prm.get_double(s + "End value"));
            }
          else if (type == "Table")
            {
              const std::string table = prm.get_path(s + "Table file");
              check_input(!table.empty(), ctx + "/Table file: empty");
              amplitudes[name] = TableAmplitude::from_csv(table, ctx + "/Table file");
            }
          else
            {
              auto sum = std::make_shared<SumAmplitude>();
              for (const auto &term : prm.get_list(s + "Terms"))
                {
                  const auto star = term.find('*');
                  check_input(star != std::string::npos,
                              ctx + "/Terms: expected 'coefficient*NAME', got '" + term + "'");
                  const std::string other = text::trim(term.substr(star + 1));
                  check_input(other != name, ctx + "/Terms: an amplitude cannot contain itself");
                  sum->add_term(text::parse_double(term.substr(0, star), ctx + "/Terms"),
                                amplitude(other, ctx + "/Terms"));
                }
              amplitudes[name] = sum;
            }
        }
  }

  void
  FiniteElementModel::build_bodies()
  {
    const std::string             file = prm.file();
    std::vector<SolidModel::Body> solid_bodies;
    const auto                    body_names = prm.get_list("Bodies");
    check_input(!body_names.empty(), file + ": Bodies: list at least one body");
    std::set<unsigned int> claimed;
    for (const auto &name : body_names)
      {
        const std::string s     = "Body " + name + "/";
        const std::string ctx   = file + ": Body " + name;
        std::string       group = prm.get(s + "Physical group");
        if (group.empty())
          group = name;
        const unsigned int tag = names->tag(group, 3, ctx + "/Physical group");
        check_input(claimed.insert(tag).second,
                    ctx + ": physical group '" + group + "' already belongs to another body");
        const double                    E   = prm.get_double(s + "Young's modulus");
        const double                    nu  = prm.get_double(s + "Poisson's ratio");
        const double                    rho = prm.get_double(s + "Density");
        std::shared_ptr<const Material> material;
        try
          {
            if (prm.get(s + "Material model") == "Neo-Hookean")
              material = std::make_shared<NeoHooke>(E, nu, rho);
            else
              material = std::make_shared<StVenantKirchhoff>(E, nu, rho);
          }
        catch (const InputError &e)
          {
            throw InputError(ctx + ": " + e.what());
          }
        solid_bodies.push_back({name, static_cast<material_id>(tag), material});
        bodies.emplace_back(name, static_cast<material_id>(tag));
      }
    for (const auto &[group, tag] : names->names(3))
      check_input(claimed.count(tag) > 0,
                  file + ": Bodies: the mesh's volume group '" + group +
                      "' belongs to no body (list it in Bodies)");

    solid_model = std::make_unique<SolidModel>(mesh,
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
    for (const auto &name : prm.get_list("Boundary conditions"))
      {
        const std::string   s    = "Boundary condition " + name + "/";
        const std::string   ctx  = file + ": Boundary condition " + name;
        const unsigned int  face = names->tag(prm.get(s + "Face"), 2, ctx + "/Face");
        std::array<bool, 3> mask{{false, false, false}};
        const auto          components = prm.get_list(s + "Components");
        check_input(!components.empty(), ctx + "/Components: give at least one of x, y, z");
        for (const auto &c : components) // x, y or z (the entry's pattern)
          mask[c[0] - 'x'] = true;
        solid_model->add_prescribed_motion(
            face,
            mask,
            vector_expression(prm.get(s + "Values"), true, ctx + "/Values"),
            amplitude(prm.get(s + "Amplitude"), ctx + "/Amplitude"));
      }

    for (const auto &name : prm.get_list("Loads"))
      {
        const std::string  s    = "Load " + name + "/";
        const std::string  ctx  = file + ": Load " + name;
        const std::string  type = prm.get(s + "Type");
        const Tensor<1, 3> vec  = text::parse_point(prm.get(s + "Vector"), ctx + "/Vector");
        const auto         ampl = amplitude(prm.get(s + "Amplitude"), ctx + "/Amplitude");
        if (type == "Moment")
          continue; // attached to a face after setup(), with the couplings
        if (type == "Traction")
          solid_model->add_traction(names->tag(prm.get(s + "Face"), 2, ctx + "/Face"), vec, ampl);
        else
          {
            const std::string             body = prm.get(s + "Body");
            std::vector<SolidModel::Body> targets;
            for (const auto &b : solid_model->bodies())
              if (body.empty() || b.name == body)
                targets.push_back(b);
            check_input(!targets.empty(),
                        ctx + "/Body: unknown body '" + body + "' (not listed in Bodies)");
            for (const auto &b : targets)
              solid_model->add_body_force(
                  b.id, type == "Gravity" ? b.material->density() * vec : vec, ampl);
          }
      }
    solid_model->setup();
  }

  void
  FiniteElementModel::add_couplings()
  {
    for (const auto &name : prm.get_list("Joints"))
      add_joint(name);
    for (const auto &name : prm.get_list("Loads"))
      if (prm.get("Load " + name + "/Type") == "Moment")
        add_face_moment(name);
  }

  void
  FiniteElementModel::add_joint(const std::string &name)
  {
    const std::string file = prm.file();
    {
      const std::string  s    = "Joint " + name + "/";
      const std::string  ctx  = file + ": Joint " + name;
      const Tensor<1, 3> axis = text::parse_point(prm.get(s + "Axis"), ctx + "/Axis");
      check_input(axis.norm() > 0.0, ctx + "/Axis: the axis has zero length");
      const double gamma = prm.get_double(s + "Penalty factor");
      check_input(gamma > 0.0,
                  ctx + "/Penalty factor must be > 0 (got " + prm.get(s + "Penalty factor") + ")");
      const std::string face_a = prm.get(s + "Face");
      const std::string face_b = prm.get(s + "Other face");
      check_input(!face_a.empty(), ctx + "/Face: name the face of body a");
      check_input(face_a != face_b, ctx + ": Face and Other face are the same face");
      for (const auto &face : {face_a, face_b})
        if (!face.empty())
          {
            const unsigned int tag =
                names->tag(face, 2, ctx + (face == face_a ? "/Face" : "/Other face"));
            const auto it = joint_faces.find(tag);
            check_input(it == joint_faces.end() ||
                            std::abs(std::abs(it->second.second * axis) / axis.norm() /
                                         it->second.second.norm() -
                                     1.0) < 1e-12,
                        ctx + ": face " + face + " is also used by Joint " +
                            (it == joint_faces.end() ? std::string() : it->second.first) +
                            " with another axis");
            joint_faces[tag] = {name, axis};
          }
      std::shared_ptr<Attachment> a, b;
      try
        {
          a = solid_model->make_attachment(face_a, names->tag(face_a, 2, ctx + "/Face"), axis);
          if (!face_b.empty())
            b = solid_model->make_attachment(
                face_b, names->tag(face_b, 2, ctx + "/Other face"), axis, a->inplane_axis());
        }
      catch (const InputError &e)
        {
          throw InputError(ctx + ": " + e.what());
        }
      double E = solid_model->material(a->body()).youngs_modulus();
      if (b)
        E = std::max(E, solid_model->material(b->body()).youngs_modulus());
      const double kappa = gamma * E * a->area() / a->element_size();
      const auto   type  = prm.get(s + "Type") == "Fixed" ? RevoluteJoint::Type::fixed
                                                          : RevoluteJoint::Type::revolute;
      try
        {
          std::shared_ptr<const FaceStressResultant> resultant_a, resultant_b;
          if (prm.get(s + "Enforcement") == "Nitsche")
            {
              const auto material_of = [this](const material_id id) -> const Material & {
                return solid_model->material(id);
              };
              const bool linear =
                  solid_model->kinematic_formulation() == Formulation::geometrically_linear;
              resultant_a =
                  std::make_shared<FaceStressResultant>(solid_model->dof_handler(),
                                                        solid_model->reference_mapping(),
                                                        names->tag(face_a, 2, ctx + "/Face"),
                                                        a->reference_point(),
                                                        axis,
                                                        material_of,
                                                        linear);
              if (b)
                resultant_b = std::make_shared<FaceStressResultant>(
                    solid_model->dof_handler(),
                    solid_model->reference_mapping(),
                    names->tag(face_b, 2, ctx + "/Other face"),
                    b->reference_point(),
                    axis,
                    material_of,
                    linear);
            }
          auto joint =
              std::make_shared<RevoluteJoint>(name, type, a, b, kappa, resultant_a, resultant_b);
          solid_model->add_joint(joint);
          fe_joints.push_back(joint);
          const std::string driver_amplitude = prm.get(s + "Driver amplitude");
          if (!driver_amplitude.empty())
            {
              check_input(type == RevoluteJoint::Type::revolute,
                          ctx + ": only a Revolute joint can be driven");
              // The rotational penalty matches the director term of the joint (Eq. 22).
              auto driver = std::make_shared<RotationDriver>(
                  name,
                  a,
                  b,
                  prm.get_double(s + "Driven rotation"),
                  amplitude(driver_amplitude, ctx + "/Driver amplitude"),
                  kappa * a->axial_inertia());
              solid_model->add_rotation_driver(driver);
              fe_drivers.push_back(driver);
            }
        }
      catch (const InputError &e)
        {
          throw InputError(file + ": " + e.what());
        }
    }
  }

  void
  FiniteElementModel::add_face_moment(const std::string &name)
  {
    {
      const std::string  s   = "Load " + name + "/";
      const std::string  ctx = prm.file() + ": Load " + name;
      const Tensor<1, 3> vec = text::parse_point(prm.get(s + "Vector"), ctx + "/Vector");
      check_input(vec.norm() > 0.0,
                  ctx + "/Vector: a moment needs a nonzero vector (its "
                        "direction is the axis)");
      const std::string           face = prm.get(s + "Face");
      std::shared_ptr<Attachment> attachment;
      try
        {
          attachment = solid_model->make_attachment(face, names->tag(face, 2, ctx + "/Face"), vec);
        }
      catch (const InputError &e)
        {
          throw InputError(ctx + ": " + e.what());
        }
      solid_model->add_face_moment(std::make_shared<FaceMoment>(
          attachment, vec.norm(), amplitude(prm.get(s + "Amplitude"), ctx + "/Amplitude")));
    }
  }

  void
  FiniteElementModel::print_summary(std::ostream &out) const
  {
    out << "flexmbd " << FLEXMBD_VERSION << ": " << prm.file() << '\n'
        << "  mesh        " << msh_file << " (" << mesh.n_active_cells() << " hexahedra)\n"
        << "  elements    FE_Q(" << solid_model->degree() << ")^3, "
        << to_string(solid_model->kinematic_formulation()) << '\n'
        << "  DoFs        " << solid_model->n_dofs() << '\n';
    for (const auto &b : solid_model->bodies())
      out << "  body " << std::setw(6) << std::left << b.name << std::right << " mass "
          << std::setprecision(10) << solid_model->mass_of(b.id) << " (" << b.material->name()
          << ", E = " << b.material->youngs_modulus() << ")\n";
    if (joints_are_constraints)
      for (const auto &name : prm.get_list("Joints"))
        out << "  joint " << std::setw(5) << std::left << name << std::right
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
    state.u.reinit(solid_model->n_dofs());
    solid_model->interpolate_rigid_velocity(initial_conditions.velocity,
                                            initial_conditions.angular_velocity,
                                            initial_conditions.center,
                                            state.v);
    const std::string &field = initial_conditions.velocity_field;
    if (!field.empty())
      {
        Vector<double> extra(solid_model->n_dofs());
        VectorTools::interpolate(
            solid_model->reference_mapping(),
            solid_model->dof_handler(),
            *vector_expression(field, false, file + ": Initial conditions/Velocity field"),
            extra);
        state.v += extra;
      }
    return state;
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
    Vector<double> u(solid_model->n_dofs());
    solid_model->set_prescribed_values(0.0, u);
    SystemForces        forces;
    TangentCoefficients stiffness_only{0.0, 0.0, 1.0, with_couplings};
    solid_model->evaluate(0.0, u, Vector<double>(), forces, &stiffness_only);
    return solid_model->last_tangent();
  }

} // namespace flexmbd
