#include <deal.II/base/function_parser.h>
#include <deal.II/grid/grid_in.h>
#include <deal.II/numerics/vector_tools.h>

#include <flexmbd/app/model_output.h>
#include <flexmbd/app/simulation.h>
#include <flexmbd/base/input_error.h>
#include <flexmbd/base/text.h>
#include <flexmbd/base/time_control.h>
#include <flexmbd/joints/attachment.h>
#include <flexmbd/materials/neo_hooke.h>
#include <flexmbd/materials/st_venant_kirchhoff.h>
#include <flexmbd/mesh/gmsh_mesher.h>
#include <flexmbd/rom/craig_bampton.h>
#include <flexmbd/rom/modal_analysis.h>
#include <flexmbd/rom/reduced_model.h>
#include <flexmbd/time_integration/explicit_integrator.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <limits>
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

  double
  Simulation::seconds_since(const std::chrono::steady_clock::time_point start)
  {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }

  Simulation::Simulation(const ModelInput &input, std::ostream &out)
      : input(input)
      , out(out)
  {
    build_mesh();
    build_amplitudes();
    build_model();
  }

  void
  Simulation::build_mesh()
  {
    const std::string where = input.file() + ": Mesh";
    mesh_file               = input.get_path("Mesh/Mesh file");
    if (mesh_file.empty())
      {
        const std::string geo = input.get_path("Mesh/Geometry file");
        check_input(!geo.empty(), where + ": give a Geometry file or a Mesh file");
        check_input(std::filesystem::exists(geo),
                    where + "/Geometry file: '" + geo + "' does not exist");
        std::map<std::string, double> parameters;
        parameters["n_along"]  = input.get_integer("Mesh/Elements along");
        parameters["n_across"] = input.get_integer("Mesh/Elements across");
        for (const auto &pair : input.get_list("Mesh/Geometry parameters"))
          {
            const auto eq = pair.find('=');
            check_input(eq != std::string::npos,
                        where + "/Geometry parameters: expected name=value, got '" + pair + "'");
            parameters[text::trim(pair.substr(0, eq))] =
                text::parse_double(pair.substr(eq + 1), where + "/Geometry parameters");
          }
        mesh_file = GmshMesher::mesh(geo, parameters);
      }
    check_input(std::filesystem::exists(mesh_file),
                where + "/Mesh file: '" + mesh_file + "' does not exist");
    names = std::make_unique<PhysicalNames>(mesh_file);
    GridIn<3> grid_in;
    grid_in.attach_triangulation(triangulation);
    std::ifstream in(mesh_file);
    try
      {
        grid_in.read_msh(in);
      }
    catch (const std::exception &e)
      {
        throw InputError(where + ": cannot read mesh '" + mesh_file +
                         "' (an ASCII msh 4.1 or 2.2 of linear hexahedra is needed)");
      }
  }

  std::shared_ptr<const Amplitude>
  Simulation::amplitude(const std::string &name, const std::string &context) const
  {
    if (name.empty())
      return std::make_shared<ConstantAmplitude>(1.0);
    const auto it = amplitudes.find(name);
    check_input(it != amplitudes.end(),
                context + ": unknown amplitude '" + name + "' (not listed in Amplitudes)");
    return it->second;
  }

  void
  Simulation::build_amplitudes()
  {
    const auto list = input.get_list("Amplitudes");
    // Sums refer to other amplitudes: build the plain ones first, then the sums, in order.
    for (const bool sums : {false, true})
      for (const auto &name : list)
        {
          const std::string s    = "Amplitude " + name + "/";
          const std::string ctx  = input.file() + ": Amplitude " + name;
          const std::string type = input.get(s + "Type");
          if ((type == "Sum") != sums)
            continue;
          if (type == "Constant")
            amplitudes[name] = std::make_shared<ConstantAmplitude>(input.get_double(s + "Value"));
          else if (type == "Step" || type == "Smooth step")
            {
              const double t0 = input.get_double(s + "Start time");
              const double t1 = input.get_double(s + "End time");
              check_input(t1 > t0, ctx + ": End time must be greater than Start time");
              amplitudes[name] = std::make_shared<RampAmplitude>(
                  type == "Step" ? RampAmplitude::Shape::cubic_step
                                 : RampAmplitude::Shape::smooth_step,
                  t0,
                  t1,
                  input.get_double(s + "Start value"),
                  input.get_double(s + "End value"));
            }
          else if (type == "Table")
            {
              const std::string table = input.get_path(s + "Table file");
              check_input(!table.empty(), ctx + "/Table file: empty");
              amplitudes[name] = TableAmplitude::from_csv(table, ctx + "/Table file");
            }
          else
            {
              auto sum = std::make_shared<SumAmplitude>();
              for (const auto &term : input.get_list(s + "Terms"))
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
  Simulation::build_model()
  {
    const std::string             file = input.file();
    std::vector<SolidModel::Body> bodies;
    const auto                    body_names = input.get_list("Bodies");
    check_input(!body_names.empty(), file + ": Bodies: list at least one body");
    std::set<unsigned int> claimed;
    for (const auto &name : body_names)
      {
        const std::string s     = "Body " + name + "/";
        const std::string ctx   = file + ": Body " + name;
        std::string       group = input.get(s + "Physical group");
        if (group.empty())
          group = name;
        const unsigned int tag = names->tag(group, 3, ctx + "/Physical group");
        check_input(claimed.insert(tag).second,
                    ctx + ": physical group '" + group + "' already belongs to another body");
        const double                    E   = input.get_double(s + "Young's modulus");
        const double                    nu  = input.get_double(s + "Poisson's ratio");
        const double                    rho = input.get_double(s + "Density");
        std::shared_ptr<const Material> material;
        try
          {
            if (input.get(s + "Material model") == "Neo-Hookean")
              material = std::make_shared<NeoHooke>(E, nu, rho);
            else
              material = std::make_shared<StVenantKirchhoff>(E, nu, rho);
          }
        catch (const InputError &e)
          {
            throw InputError(ctx + ": " + e.what());
          }
        bodies.push_back({name, static_cast<material_id>(tag), material});
        body_ids[name] = tag;
      }
    for (const auto &[group, tag] : names->names(3))
      check_input(claimed.count(tag) > 0,
                  file + ": Bodies: the mesh's volume group '" + group +
                      "' belongs to no body (list it in Bodies)");

    SolidModel::Damping damping;
    damping.mass_coefficient      = input.get_double("Damping/Mass coefficient");
    damping.stiffness_coefficient = input.get_double("Damping/Stiffness coefficient");
    LinearSolver::Parameters linear;
    linear.type               = input.get("Linear solver/Type");
    linear.relative_tolerance = input.get_double("Linear solver/Relative tolerance");
    linear.max_iterations     = input.get_integer("Linear solver/Maximum iterations");
    solid                     = std::make_unique<SolidModel>(triangulation,
                                         bodies,
                                         input.get_integer("Discretization/Polynomial degree"),
                                         parse_formulation(input.get("Discretization/Formulation")),
                                         damping,
                                         linear);

    for (const auto &name : input.get_list("Boundary conditions"))
      {
        const std::string   s    = "Boundary condition " + name + "/";
        const std::string   ctx  = file + ": Boundary condition " + name;
        const unsigned int  face = names->tag(input.get(s + "Face"), 2, ctx + "/Face");
        std::array<bool, 3> mask{{false, false, false}};
        const auto          components = input.get_list(s + "Components");
        check_input(!components.empty(), ctx + "/Components: give at least one of x, y, z");
        for (const auto &c : components)
          {
            check_input(c == "x" || c == "y" || c == "z",
                        ctx + "/Components: '" + c + "' is not one of x, y, z");
            mask[c[0] - 'x'] = true;
          }
        solid->add_prescribed_motion(
            face,
            mask,
            vector_expression(input.get(s + "Values"), true, ctx + "/Values"),
            amplitude(input.get(s + "Amplitude"), ctx + "/Amplitude"));
      }

    for (const auto &name : input.get_list("Loads"))
      {
        const std::string  s    = "Load " + name + "/";
        const std::string  ctx  = file + ": Load " + name;
        const std::string  type = input.get(s + "Type");
        const Tensor<1, 3> vec  = text::parse_point(input.get(s + "Vector"), ctx + "/Vector");
        const auto         ampl = amplitude(input.get(s + "Amplitude"), ctx + "/Amplitude");
        if (type == "Moment")
          continue; // attached to a face after setup(), with the joints
        if (type == "Traction")
          solid->add_traction(names->tag(input.get(s + "Face"), 2, ctx + "/Face"), vec, ampl);
        else
          {
            const std::string             body = input.get(s + "Body");
            std::vector<SolidModel::Body> targets;
            for (const auto &b : bodies)
              if (body.empty() || b.name == body)
                targets.push_back(b);
            check_input(!targets.empty(),
                        ctx + "/Body: unknown body '" + body + "' (not listed in Bodies)");
            for (const auto &b : targets)
              solid->add_body_force(
                  b.id, type == "Gravity" ? b.material->density() * vec : vec, ampl);
          }
      }
    solid->setup();
    build_joints_and_face_loads();
  }

  void
  Simulation::build_joints_and_face_loads()
  {
    const std::string file = input.file();
    // A face may serve several joints only if they agree on the axis.
    std::map<unsigned int, std::pair<std::string, Tensor<1, 3>>> claims;
    for (const auto &name : input.get_list("Joints"))
      {
        const std::string  s    = "Joint " + name + "/";
        const std::string  ctx  = file + ": Joint " + name;
        const Tensor<1, 3> axis = text::parse_point(input.get(s + "Axis"), ctx + "/Axis");
        check_input(axis.norm() > 0.0, ctx + "/Axis: the axis has zero length");
        const double gamma = input.get_double(s + "Penalty factor");
        check_input(gamma > 0.0,
                    ctx + "/Penalty factor must be > 0 (got " + input.get(s + "Penalty factor") +
                        ")");
        const std::string face_a = input.get(s + "Face");
        const std::string face_b = input.get(s + "Other face");
        check_input(!face_a.empty(), ctx + "/Face: name the face of body a");
        check_input(face_a != face_b, ctx + ": Face and Other face are the same face");
        for (const auto &face : {face_a, face_b})
          if (!face.empty())
            {
              const unsigned int tag =
                  names->tag(face, 2, ctx + (face == face_a ? "/Face" : "/Other face"));
              const auto it = claims.find(tag);
              check_input(it == claims.end() ||
                              std::abs(std::abs(it->second.second * axis) / axis.norm() /
                                           it->second.second.norm() -
                                       1.0) < 1e-12,
                          ctx + ": face " + face + " is also used by Joint " +
                              (it == claims.end() ? std::string() : it->second.first) +
                              " with another axis");
              claims[tag] = {name, axis};
            }
        std::shared_ptr<Attachment> a, b;
        try
          {
            a = solid->make_attachment(face_a, names->tag(face_a, 2, ctx + "/Face"), axis);
            if (!face_b.empty())
              b = solid->make_attachment(
                  face_b, names->tag(face_b, 2, ctx + "/Other face"), axis, a->inplane_axis());
          }
        catch (const InputError &e)
          {
            throw InputError(ctx + ": " + e.what());
          }
        double E = solid->material(a->body()).youngs_modulus();
        if (b)
          E = std::max(E, solid->material(b->body()).youngs_modulus());
        const double kappa = gamma * E * a->area() / a->element_size();
        const auto   type  = input.get(s + "Type") == "Fixed" ? RevoluteJoint::Type::fixed
                                                              : RevoluteJoint::Type::revolute;
        try
          {
            std::shared_ptr<const FaceStressResultant> resultant_a, resultant_b;
            if (input.get(s + "Enforcement") == "Nitsche")
              {
                const auto material_of = [this](const material_id id) -> const Material & {
                  return solid->material(id);
                };
                const bool linear =
                    solid->kinematic_formulation() == Formulation::geometrically_linear;
                resultant_a =
                    std::make_shared<FaceStressResultant>(solid->dof_handler(),
                                                          solid->reference_mapping(),
                                                          names->tag(face_a, 2, ctx + "/Face"),
                                                          a->reference_point(),
                                                          axis,
                                                          material_of,
                                                          linear);
                if (b)
                  resultant_b = std::make_shared<FaceStressResultant>(
                      solid->dof_handler(),
                      solid->reference_mapping(),
                      names->tag(face_b, 2, ctx + "/Other face"),
                      b->reference_point(),
                      axis,
                      material_of,
                      linear);
              }
            auto joint =
                std::make_shared<RevoluteJoint>(name, type, a, b, kappa, resultant_a, resultant_b);
            solid->add_joint(joint);
            joints.push_back(joint);
            const std::string driver_amplitude = input.get(s + "Driver amplitude");
            if (!driver_amplitude.empty())
              {
                check_input(type == RevoluteJoint::Type::revolute,
                            ctx + ": only a Revolute joint can be driven");
                // The rotational penalty matches the director term of the joint (Eq. 22).
                auto driver = std::make_shared<RotationDriver>(
                    name,
                    a,
                    b,
                    input.get_double(s + "Driven rotation"),
                    amplitude(driver_amplitude, ctx + "/Driver amplitude"),
                    kappa * a->axial_inertia());
                solid->add_rotation_driver(driver);
                drivers.push_back(driver);
              }
          }
        catch (const InputError &e)
          {
            throw InputError(file + ": " + e.what());
          }
      }

    for (const auto &name : input.get_list("Loads"))
      {
        const std::string s   = "Load " + name + "/";
        const std::string ctx = file + ": Load " + name;
        if (input.get(s + "Type") != "Moment")
          continue;
        const Tensor<1, 3> vec = text::parse_point(input.get(s + "Vector"), ctx + "/Vector");
        check_input(vec.norm() > 0.0,
                    ctx + "/Vector: a moment needs a nonzero vector (its "
                          "direction is the axis)");
        const std::string           face = input.get(s + "Face");
        std::shared_ptr<Attachment> attachment;
        try
          {
            attachment = solid->make_attachment(face, names->tag(face, 2, ctx + "/Face"), vec);
          }
        catch (const InputError &e)
          {
            throw InputError(ctx + ": " + e.what());
          }
        solid->add_face_moment(std::make_shared<FaceMoment>(
            attachment, vec.norm(), amplitude(input.get(s + "Amplitude"), ctx + "/Amplitude")));
      }
  }

  void
  Simulation::print_summary() const
  {
    out << "flexmbd " << FLEXMBD_VERSION << ": " << input.file() << '\n'
        << "  mesh        " << mesh_file << " (" << triangulation.n_active_cells()
        << " hexahedra)\n"
        << "  elements    FE_Q(" << solid->degree() << ")^3, "
        << to_string(solid->kinematic_formulation()) << '\n'
        << "  DoFs        " << solid->n_dofs() << '\n';
    for (const auto &b : solid->bodies())
      out << "  body " << std::setw(6) << std::left << b.name << std::right << " mass "
          << std::setprecision(10) << solid->mass_of(b.id) << " (" << b.material->name()
          << ", E = " << b.material->youngs_modulus() << ")\n";
    const bool multibody = input.get("Time integration/Scheme").rfind("Multibody", 0) == 0;
    for (const auto &j : joints)
      out << "  joint " << std::setw(5) << std::left << j->name() << std::right
          << (multibody         ? " constraint (Lagrange multipliers)"
              : j->is_nitsche() ? " Nitsche"
                                : " penalty")
          << '\n';
  }

  IntegrationState
  Simulation::initial_state() const
  {
    const std::string file = input.file();
    IntegrationState  state;
    state.u.reinit(solid->n_dofs());
    solid->interpolate_rigid_velocity(
        text::parse_point(input.get("Initial conditions/Velocity"),
                          file + ": Initial conditions/Velocity"),
        text::parse_point(input.get("Initial conditions/Angular velocity"),
                          file + ": Initial conditions/Angular velocity"),
        text::parse_point(input.get("Initial conditions/Center"),
                          file + ": Initial conditions/Center"),
        state.v);
    const std::string field = input.get("Initial conditions/Velocity field");
    if (!field.empty())
      {
        Vector<double> extra(solid->n_dofs());
        VectorTools::interpolate(
            solid->reference_mapping(),
            solid->dof_handler(),
            *vector_expression(field, false, file + ": Initial conditions/Velocity field"),
            extra);
        state.v += extra;
      }
    return state;
  }

  void
  Simulation::report_progress(const IntegrationState &state,
                              const double            dt,
                              const unsigned int      increments,
                              const std::string      &extra,
                              const bool              force)
  {
    const double wall     = seconds_since(wall_start);
    const double interval = input.get_double("Output/Progress interval");
    if (!force && interval > 0.0 && wall - last_progress < interval)
      return;
    last_progress    = wall;
    const double end = input.get_double("Time integration/End time");
    const double eta = wall * (end - state.time) / std::max(state.time, 1e-300);
    out << "  t = " << std::setw(10) << std::setprecision(5) << state.time
        << " s  dt = " << std::setw(10) << dt << "  incr " << std::setw(7) << increments << extra
        << "  ETA " << std::setprecision(3) << eta << " s\n";
  }

  void
  Simulation::run()
  {
    wall_start                   = std::chrono::steady_clock::now();
    last_progress                = 0.0;
    const std::clock_t cpu_start = std::clock();
    const std::string  file      = input.file();
    const std::string  dir       = input.get("Output directory");
    const double       end_time  = input.get_double("Time integration/End time");
    check_input(end_time > 0.0, file + ": Time integration/End time must be > 0");
    check_input(input.get_double("Time integration/Time step size") > 0.0,
                file + ": Time integration/Time step size must be > 0");
    std::filesystem::create_directories(dir);
    input.write_effective(dir + "/parameters.prm");

    // Analyses without time stepping write their own files.
    if (input.get("Time integration/Scheme") == "Frequency")
      {
        run_frequency(dir);
        return;
      }
    if (input.get("Time integration/Scheme") == "Reduction")
      {
        run_reduction(dir);
        return;
      }
    if (input.get("Time integration/Scheme").rfind("Multibody", 0) == 0)
      {
        run_multibody(dir);
        return;
      }
    IntegrationState state = initial_state();
    ModelOutput      output(input, *solid, *names, joints, drivers, dir, mesh_file);
    RunRecord        record;
    const bool       explicit_scheme = input.get("Time integration/Scheme") == "Central difference";
    try
      {
        if (explicit_scheme)
          run_explicit(state, output, record);
        else
          run_implicit(state, output, record);
      }
    catch (const SolverError &)
      {
        if (state.time > output.last_row_time())
          output.write_row(state, record.energies); // the last accepted state
        std::ofstream info(dir + "/run_info.json");
        info << "{\n  \"status\": \"failed\",\n  \"time_reached\": " << state.time << "\n}\n";
        throw;
      }

    const double  wall = seconds_since(wall_start);
    const double  cpu  = double(std::clock() - cpu_start) / CLOCKS_PER_SEC;
    std::ofstream info(dir + "/run_info.json");
    info << std::setprecision(10) << "{\n"
         << "  \"status\": \"completed\",\n"
         << "  \"model\": \"" << file << "\",\n"
         << "  \"mesh\": \"" << mesh_file << "\",\n"
         << "  \"cells\": " << triangulation.n_active_cells() << ",\n"
         << "  \"element\": \"FE_Q(" << solid->degree() << ")^3\",\n"
         << "  \"formulation\": \"" << to_string(solid->kinematic_formulation()) << "\",\n"
         << "  \"dofs\": " << solid->n_dofs() << ",\n"
         << "  \"integrator\": \"" << record.integrator << "\",\n"
         << "  \"linear_solver\": \""
         << (explicit_scheme ? "none" : input.get("Linear solver/Type")) << "\",\n"
         << "  \"end_time\": " << state.time << ",\n"
         << "  \"increments\": " << record.increments << ",\n";
    for (const auto &[key, value] : record.numbers)
      info << "  \"" << key << "\": " << value << ",\n";
    info << "  \"wall_seconds\": " << wall << ",\n"
         << "  \"cpu_seconds\": " << cpu << ",\n"
         << "  \"assembly_seconds\": " << solid->assembly_seconds << ",\n"
         << "  \"solver_seconds\": " << solid->solver_seconds << ",\n"
         << "  \"output_seconds\": " << record.output_seconds << "\n"
         << "}\n";
    out << "  done: " << record.increments << " increments, " << record.summary
        << std::setprecision(4) << wall << " s wall\n";
  }

  const SparseMatrix<double> &
  Simulation::reference_stiffness(const bool with_couplings)
  {
    // The tangent at the initial prescribed values (zero stress): the elements, with or
    // without the joints' and drivers' penalty Hessians.
    Vector<double> u(solid->n_dofs());
    solid->set_prescribed_values(0.0, u);
    SystemForces        forces;
    TangentCoefficients stiffness_only{0.0, 0.0, 1.0, with_couplings};
    solid->evaluate(0.0, u, Vector<double>(), forces, &stiffness_only);
    return solid->last_tangent();
  }

  void
  Simulation::run_frequency(const std::string &dir)
  {
    const std::string file  = input.file();
    const auto        start = std::chrono::steady_clock::now();
    check_input(!solid->has_nitsche_joints(),
                file + ": Scheme = Frequency needs penalty joints (Nitsche's tangent is not "
                       "symmetric); set Enforcement = Penalty");
    const SparseMatrix<double> &K = reference_stiffness(true);
    ModalAnalysis::Parameters   mp;
    mp.n_modes         = input.get_integer("Frequency/Number of modes");
    mp.shift_frequency = input.get_double("Frequency/Shift frequency");
    std::unique_ptr<ModalAnalysis> modes;
    try
      {
        modes = std::make_unique<ModalAnalysis>(K, solid->mass(), solid->prescribed_dofs(), mp);
      }
    catch (const InputError &e)
      {
        throw InputError(file + ": " + e.what());
      }

    // The table: frequencies and effective masses (phi^T M r_d)^2 for rigid translations r_d.
    std::array<Vector<double>, 3> translation;
    for (unsigned int d = 0; d < 3; ++d)
      {
        Tensor<1, 3> unit;
        unit[d] = 1.0;
        Vector<double> r;
        solid->interpolate_rigid_velocity(unit, Tensor<1, 3>(), Tensor<1, 3>(), r);
        translation[d].reinit(r.size());
        solid->mass().vmult(translation[d], r);
      }
    std::ofstream table(dir + "/frequencies.csv");
    table << "# flexmbd " << FLEXMBD_VERSION << "\n# input: " << file << "\n# mesh: " << mesh_file
          << "\n# modes of K phi = omega^2 M phi at t = 0, mass-normalized; effective masses in "
             "the model's mass unit; largest relative residual "
          << modes->residual() << "\n";
    table << "mode,frequency_Hz,omega_squared,effective_mass_x,effective_mass_y,effective_mass_z\n";
    table << std::setprecision(10);
    std::unique_ptr<VtuWriter> vtu;
    if (input.get_bool("Frequency/Mode shape VTU"))
      vtu = std::make_unique<VtuWriter>(*solid, dir, "modes");
    out << "  largest relative eigen-residual " << modes->residual()
        << "\n  mode   frequency (Hz)\n";
    for (unsigned int k = 0; k < modes->n_modes(); ++k)
      {
        const Vector<double> &phi = modes->mode(k);
        table << k + 1 << ',' << modes->frequency(k) << ',' << modes->eigenvalue(k);
        for (unsigned int d = 0; d < 3; ++d)
          table << ',' << std::pow(phi * translation[d], 2);
        table << '\n';
        out << "  " << std::setw(4) << k + 1 << "   " << std::setprecision(8) << modes->frequency(k)
            << '\n';
        if (vtu)
          {
            Vector<double> shape(phi);
            shape /= shape.linfty_norm();
            vtu->write(k + 1, shape, Vector<double>());
          }
      }
    std::ofstream info(dir + "/run_info.json");
    info << std::setprecision(10) << "{\n  \"status\": \"completed\",\n  \"model\": \"" << file
         << "\",\n  \"analysis\": \"frequency\",\n  \"dofs\": " << solid->n_dofs()
         << ",\n  \"modes\": " << modes->n_modes()
         << ",\n  \"wall_seconds\": " << seconds_since(start) << "\n}\n";
    out << "  done: " << modes->n_modes() << " modes, " << std::setprecision(4)
        << seconds_since(start) << " s wall\n";
  }

  Simulation::Reduction
  Simulation::reduce_body(const std::string                              &body,
                          const std::vector<std::shared_ptr<Attachment>> &faces,
                          const unsigned int                              n_normal_modes,
                          const std::string                              &context)
  {
    const std::string                 file = input.file();
    const material_id                 id   = body_ids.at(body);
    std::vector<InterfaceCoordinates> interfaces;
    for (const auto &face : faces)
      interfaces.emplace_back(*face);

    // The body alone at its reference state, free: other bodies' DoFs, prescribed DoFs and
    // the joints excluded (joints act on the interface coordinates in the multibody model).
    const SparseMatrix<double> &K        = reference_stiffness(false);
    std::vector<bool>           excluded = solid->dofs_outside(id);
    for (unsigned int i = 0; i < excluded.size(); ++i)
      excluded[i] = excluded[i] || solid->is_prescribed(i);
    CraigBampton::Parameters cp;
    cp.n_normal_modes  = n_normal_modes;
    cp.shift_frequency = input.get_double("Reduction/Shift frequency");
    cp.modes_entry     = context + "/Number of normal modes";
    Reduction result;
    try
      {
        result.rom = std::make_unique<CraigBampton>(K, solid->mass(), excluded, interfaces, cp);
      }
    catch (const InputError &e)
      {
        throw InputError(file + ": " + e.what());
      }
    const auto   &rom = result.rom;
    ReducedModel &r   = result.model;
    const auto   &mat = solid->material(id);
    r.body            = body;
    r.mesh            = mesh_file;
    r.youngs_modulus  = mat.youngs_modulus();
    r.poissons_ratio  = mat.poissons_ratio();
    r.density         = mat.density();
    r.degree          = solid->degree();
    r.n_dofs          = solid->n_dofs();
    r.n_normal        = rom->n_normal();
    for (const auto &f : faces)
      {
        r.interface_names.push_back(f->name());
        r.reference_points.push_back(f->reference_point());
        r.axes.emplace_back(f->axis());
        r.inplane_axes.emplace_back(f->inplane_axis());
      }
    r.reduced_mass                = rom->reduced_mass();
    r.reduced_stiffness           = rom->reduced_stiffness();
    r.modal_transformation        = rom->modal_transformation();
    r.modal_eigenvalues           = rom->modal_eigenvalues();
    r.fixed_interface_frequencies = rom->fixed_interface_frequencies();
    for (unsigned int k = 0; k < rom->size(); ++k)
      r.basis.push_back(rom->basis_vector(k));

    // Modal damping of the orthonormal modes: Adams/Flex's default or one ratio for all.
    const std::string damping = input.get("Reduction/Modal damping");
    double            ratio   = -1.0;
    if (damping != "Adams")
      {
        ratio = text::parse_double(damping, file + ": Reduction/Modal damping");
        check_input(ratio >= 0.0 && ratio <= 1.0,
                    file + ": Reduction/Modal damping must be Adams or a ratio in [0, 1] (got " +
                        damping + ")");
      }
    for (unsigned int k = 0; k < rom->size(); ++k)
      {
        const double f = rom->modal_frequency(k);
        r.modal_damping.push_back(k < 6          ? 0.0
                                  : ratio >= 0.0 ? ratio
                                  : f < 100.0    ? 0.01
                                  : f < 1000.0   ? 0.1
                                                 : 1.0);
      }

    // Small-strain stress shapes of the basis at the stations on this body (modal stress
    // recovery: the body-frame stress is sum_k q_k sigma_k).
    const SymmetricTensor<4, 3> C0 = mat.linear_elasticity_tensor();
    for (const auto &station : ModelOutput::build_stations(input, *solid))
      {
        const auto &samples = station.sample_points();
        if (samples.empty() || samples[0].body() != id)
          continue;
        FullMatrix<double> shapes = station.stress_shapes(r.basis, C0);
        r.station_names.push_back(station.name());
        r.station_stresses.push_back(std::move(shapes));
      }
    return result;
  }

  void
  Simulation::run_reduction(const std::string &dir)
  {
    const std::string file  = input.file();
    const auto        start = std::chrono::steady_clock::now();
    const std::string body  = input.get("Reduction/Body");
    check_input(body_ids.count(body) > 0,
                file + ": Reduction/Body: '" + body + "' is not one of the Bodies");
    const material_id  id   = body_ids.at(body);
    const Tensor<1, 3> axis = text::parse_point(input.get("Reduction/Interface axis"),
                                                file + ": Reduction/Interface axis");
    check_input(axis.norm() > 0.0, file + ": Reduction/Interface axis has zero length");
    std::vector<std::shared_ptr<Attachment>> faces;
    const auto                               names_list = input.get_list("Reduction/Interfaces");
    check_input(!names_list.empty(), file + ": Reduction/Interfaces: name at least one face");
    for (const auto &face : names_list)
      {
        const std::string ctx = file + ": Reduction/Interfaces";
        faces.push_back(solid->make_attachment(face, names->tag(face, 2, ctx), axis));
        check_input(faces.back()->body() == id,
                    ctx + ": face '" + face + "' is not on body " + body);
      }
    Reduction reduction = reduce_body(
        body, faces, input.get_integer("Reduction/Number of normal modes"), "Reduction");
    const auto   &rom      = reduction.rom;
    ReducedModel &r        = reduction.model;
    std::string   rom_file = input.get_path("Reduction/Output file");
    if (rom_file.empty())
      rom_file = dir + "/" + body + ".rom.h5";
    r.save(rom_file);

    std::ofstream table(dir + "/reduced_frequencies.csv");
    table << "# flexmbd " << FLEXMBD_VERSION << "\n# input: " << file << "\n# body " << body << ": "
          << rom->n_boundary() << " constraint modes + " << rom->n_normal()
          << " fixed-interface modes, orthonormalized (free interfaces)\n";
    table << "mode,frequency_Hz,omega_squared,fixed_interface_frequency_Hz\n"
          << std::setprecision(10);
    for (unsigned int k = 0; k < rom->size(); ++k)
      {
        table << k + 1 << ',' << rom->modal_frequency(k) << ',' << rom->modal_eigenvalues()[k]
              << ',';
        if (k < rom->n_normal())
          table << rom->fixed_interface_frequencies()[k];
        table << '\n';
      }
    if (input.get_bool("Reduction/Mode shape VTU"))
      {
        VtuWriter vtu(*solid, dir, "reduced_modes");
        for (unsigned int k = 0; k < rom->size(); ++k)
          {
            Vector<double> shape = rom->modal_shape(k);
            shape /= shape.linfty_norm();
            vtu.write(k + 1, shape, Vector<double>());
          }
      }
    out << "  reduced " << body << ": " << rom->n_boundary() << " constraint + " << rom->n_normal()
        << " fixed-interface modes (up to "
        << (rom->n_normal() ? rom->fixed_interface_frequencies().back() : 0.0) << " Hz), "
        << r.station_names.size() << " stress stations (" << r.station_stresses.size()
        << " stress-shape tables) -> " << rom_file << '\n';
    for (unsigned int k = 6; k < std::min(rom->size(), 12u); ++k)
      out << "  mode " << std::setw(3) << k + 1 << "  " << std::setprecision(8)
          << rom->modal_frequency(k) << " Hz\n";
    std::ofstream info(dir + "/run_info.json");
    info << std::setprecision(10) << "{\n  \"status\": \"completed\",\n  \"model\": \"" << file
         << "\",\n  \"analysis\": \"reduction\",\n  \"body\": \"" << body
         << "\",\n  \"reduced_size\": " << rom->size()
         << ",\n  \"wall_seconds\": " << seconds_since(start) << "\n}\n";
    out << "  done: " << std::setprecision(4) << seconds_since(start) << " s wall\n";
  }

  void
  Simulation::run_implicit(IntegrationState &state, ModelOutput &output, RunRecord &record)
  {
    const std::string              file = input.file();
    ImplicitIntegrator::Parameters ip;
    ip.scheme          = input.get("Time integration/Scheme");
    ip.alpha           = input.get_double("Time integration/HHT alpha");
    ip.spectral_radius = input.get_double("Time integration/Spectral radius");
    ip.beta            = input.get_double("Time integration/Newmark beta");
    ip.gamma           = input.get_double("Time integration/Newmark gamma");
    NewtonSolver::Parameters np;
    np.residual_tolerance    = input.get_double("Newton/Residual tolerance");
    np.correction_tolerance  = input.get_double("Newton/Correction tolerance");
    np.max_iterations        = input.get_integer("Newton/Maximum iterations");
    np.verbose               = input.get_bool("Newton/Verbose");
    np.full_newton           = input.get("Newton/Tangent update") == "Every iteration";
    np.contraction_for_reuse = input.get_double("Newton/Contraction factor");
    const double end_time    = input.get_double("Time integration/End time");
    const double dt0         = input.get_double("Time integration/Time step size");
    const bool   automatic   = input.get_bool("Time integration/Automatic increments");
    const double dt_min      = input.get_double("Time integration/Minimum increment");
    const double dt_max      = input.get_double("Time integration/Maximum increment");
    const double error_tol   = input.get_double("Time integration/Displacement error tolerance");
    check_input(!automatic || (dt_min > 0.0 && dt_min <= dt0 && dt0 <= dt_max),
                file + ": Time integration: automatic increments need 0 < Minimum increment <= "
                       "Time step size <= Maximum increment");
    ImplicitIntegrator integrator(ip, np, *solid, out);
    record.integrator = integrator.describe();
    out << "  integrator  " << record.integrator << '\n';
    if (integrator.is_static())
      state.v = 0.0;

    integrator.initialize(state);
    record.energies = integrator.energies();
    output.write_row(state, record.energies);
    output.write_frame_if_due(state);

    TimeControl  time_control(end_time, dt0, input.get_double("Output/Output interval"));
    unsigned int newton_total = 0, cutbacks = 0, max_iterations = 0;
    while (!time_control.is_finished())
      {
        const double dt     = time_control.next_increment();
        const auto   result = integrator.step(
            state, dt, automatic ? error_tol : std::numeric_limits<double>::infinity());
        if (!result.accepted)
          {
            std::ostringstream why;
            if (!result.converged)
              why << "Newton did not converge in " << result.iterations << " iterations";
            else
              why << "local error " << result.error << " > tolerance " << error_tol;
            if (!automatic)
              throw SolverError(file + ": at t = " + std::to_string(state.time) + " s, " +
                                why.str() + " with an increment of " + std::to_string(dt) +
                                " s; reduce Time integration/Time step size or set "
                                "Automatic increments = true");
            const double factor =
                result.converged ? std::max(0.25, 0.8 * std::cbrt(error_tol / result.error)) : 0.25;
            const double new_dt = dt * factor;
            ++cutbacks;
            out << "  cutback at t = " << state.time << " s: " << why.str() << "; dt " << dt
                << " -> " << new_dt << " s\n";
            if (new_dt < dt_min)
              throw SolverError(file + ": at t = " + std::to_string(state.time) +
                                " s the increment fell below Time integration/Minimum "
                                "increment (" +
                                std::to_string(dt_min) + " s): " + why.str());
            time_control.set_wanted_increment(new_dt);
            continue;
          }
        record.energies = integrator.energies();
        newton_total += result.iterations;
        max_iterations    = std::max(max_iterations, result.iterations);
        const bool due    = time_control.advance(dt);
        record.increments = time_control.n_increments();
        if (automatic && dt >= time_control.wanted() * (1.0 - 1e-9))
          {
            // Aim at 0.7 of the tolerance (the error grows as dt^3): grow by at most 1.25
            // while Newton is easy, so the increment settles instead of see-sawing.
            double       wanted = time_control.wanted();
            const double aim =
                0.9 * std::cbrt(error_tol / std::max(result.error, 1e-300 * error_tol));
            if (result.iterations <= 4)
              wanted = std::min(dt_max, std::min(1.25, aim) * wanted);
            else if (result.iterations >= 8)
              wanted = std::max(dt_min, 0.75 * wanted);
            time_control.set_wanted_increment(wanted);
          }
        if (due)
          {
            const auto t_out = std::chrono::steady_clock::now();
            output.write_row(state, record.energies);
            output.write_frame_if_due(state);
            record.output_seconds += seconds_since(t_out);
            report_progress(state,
                            dt,
                            time_control.n_increments(),
                            "  Newton " + std::to_string(result.iterations),
                            time_control.is_finished());
          }
      }
    record.numbers = {{"newton_iterations", double(newton_total)},
                      {"max_newton_iterations_per_increment", double(max_iterations)},
                      {"cutbacks", double(cutbacks)},
                      {"factorizations", double(solid->linear_solver().n_factorizations())}};
    record.summary = std::to_string(newton_total) + " Newton iterations, " +
                     std::to_string(cutbacks) + " cutbacks, ";
  }

  void
  Simulation::run_explicit(IntegrationState &state, ModelOutput &output, RunRecord &record)
  {
    const std::string                    file = input.file();
    const std::string                    ctx  = file + ": Explicit/";
    InternalForceOperator::BulkViscosity bulk;
    bulk.linear    = input.get_double("Explicit/Linear bulk viscosity");
    bulk.quadratic = input.get_double("Explicit/Quadratic bulk viscosity");
    try
      {
        solid->setup_explicit(bulk);
      }
    catch (const InputError &e)
      {
        throw InputError(file + ": " + e.what());
      }
    const double target     = input.get_double("Explicit/Mass scaling target increment");
    double       added_mass = 0.0;
    if (target > 0.0)
      {
        added_mass   = solid->scale_mass_to_increment(target);
        double total = 0.0;
        for (const auto &b : solid->bodies())
          total += solid->mass_of(b.id);
        out << "  mass scaling to dt = " << target << " s adds " << added_mass << " ("
            << 100.0 * added_mass / total << " % of the model's mass)\n";
      }

    ExplicitIntegrator::Parameters ep;
    ep.safety_factor   = input.get_double("Explicit/Safety factor");
    ep.global_estimate = input.get("Explicit/Stable increment estimate") == "Global";
    ep.energy_guard    = input.get_double("Explicit/Energy guard");
    ExplicitIntegrator integrator(ep, *solid, out);
    integrator.initialize(state);
    record.integrator = integrator.describe();
    out << "  integrator  " << record.integrator << '\n';
    if (integrator.frequencies().couplings >= 0.99 * integrator.frequencies().element)
      out << "  note: the joint penalties set the stable increment (their own omega is the "
             "largest); their penalty factor scales dt_crit as 1/sqrt(gamma) — about 3 keeps "
             "it at the elements' own on the three-bar (doc/benchmarks.md)\n";

    const bool   fixed = input.get("Explicit/Increment") == "Fixed";
    const double dt0   = input.get_double("Time integration/Time step size");
    if (fixed && dt0 > integrator.critical_increment())
      {
        std::ostringstream why;
        why << file << ": Time integration/Time step size = " << dt0
            << " s exceeds the stable increment dt_crit = " << integrator.critical_increment()
            << " s of central differences; choose a smaller one or set Explicit/Increment = "
               "Automatic";
        throw InputError(why.str());
      }
    const unsigned int refresh = input.get_integer("Explicit/Refresh interval");

    record.energies = integrator.energies();
    output.write_row(state, record.energies);
    output.write_frame_if_due(state);
    TimeControl  time_control(input.get_double("Time integration/End time"),
                             fixed ? dt0 : integrator.stable_increment(),
                             input.get_double("Output/Output interval"));
    double       refresh_seconds = 0.0, min_critical = integrator.critical_increment();
    unsigned int refreshes  = 0;
    const auto   loop_start = std::chrono::steady_clock::now();
    while (!time_control.is_finished())
      {
        const double dt = time_control.next_increment();
        try
          {
            integrator.step(state, dt);
          }
        catch (const SolverError &e)
          {
            throw SolverError(file + ": " + e.what());
          }
        record.energies   = integrator.energies();
        const bool due    = time_control.advance(dt);
        record.increments = time_control.n_increments();
        if (refresh > 0 && record.increments % refresh == 0)
          {
            const auto t_refresh = std::chrono::steady_clock::now();
            integrator.refresh_stable_increment(state);
            ++refreshes;
            refresh_seconds += seconds_since(t_refresh);
            min_critical = std::min(min_critical, integrator.critical_increment());
            if (fixed && dt0 > integrator.critical_increment())
              {
                std::ostringstream why;
                why << file << ": at t = " << state.time << " s the stable increment fell to "
                    << integrator.critical_increment()
                    << " s, below the fixed Time integration/Time step size " << dt0 << " s";
                throw SolverError(why.str());
              }
            if (!fixed)
              time_control.set_wanted_increment(integrator.stable_increment());
          }
        if (due)
          {
            const auto t_out = std::chrono::steady_clock::now();
            output.write_row(state, record.energies);
            output.write_frame_if_due(state);
            record.output_seconds += seconds_since(t_out);
            report_progress(state, dt, record.increments, "", time_control.is_finished());
          }
      }
    const double stepping = seconds_since(loop_start) - record.output_seconds - refresh_seconds;
    const double per_dof_step =
        1e9 * stepping / (double(std::max(record.increments, 1u)) * solid->n_dofs());
    record.numbers = {{"critical_increment_initial", integrator.critical_increment()},
                      {"critical_increment_min", min_critical},
                      {"stable_increment_refreshes", double(refreshes)},
                      {"refresh_seconds", refresh_seconds},
                      {"added_mass", added_mass},
                      {"ns_per_dof_per_step", per_dof_step}};
    out << "  explicit: " << per_dof_step << " ns per DoF per increment, smallest dt_crit "
        << min_critical << " s, " << refreshes << " refreshes (" << refresh_seconds << " s)\n";
    record.summary = "";
  }
} // namespace flexmbd
