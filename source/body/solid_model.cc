#include <deal.II/base/timer.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_q.h>

#include <flexmbd/base/communication_clock.h>
#include <flexmbd/base/input_error.h>
#include <flexmbd/base/root_process.h>
#include <flexmbd/body/owned_cells.h>
#include <flexmbd/body/solid_model.h>

#include <algorithm>
#include <chrono>
#include <functional>
#include <set>

namespace flexmbd
{
  using namespace dealii;

  void
  SolidModel::check_degree(const unsigned int degree)
  {
    check_input(degree == 1 || degree == 2,
                "the elements' polynomial degree must be 1 or 2 (got " + std::to_string(degree) +
                    ")");
  }

  void
  SolidModel::check_linear_solver(const LinearSolver::Parameters &linear_solver,
                                  const MPI_Comm                  communicator)
  {
    check_input(linear_solver.type != LinearSolver::Type::umfpack ||
                    Utilities::MPI::n_mpi_processes(communicator) == 1,
                "the sparse direct solver UMFPACK runs on one MPI rank; with several use MUMPS, "
                "KLU or CG+AMG");
  }

  SolidModel::SolidModel(const Triangulation<3>         &triangulation,
                         const std::vector<Body>        &bodies,
                         const unsigned int              degree,
                         const Formulation               formulation,
                         const Damping                  &damping,
                         const LinearSolver::Parameters &linear_solver)
      : triangulation(triangulation)
      , body_list(bodies)
      , formulation(formulation)
      , kinematics(KinematicsKernel::create(formulation))
      , small_strain(KinematicsKernel::create(Formulation::geometrically_linear))
      , damping(damping)
      , fe(FE_Q<3>(degree), 3)
      , quadrature(degree + 1)
      , face_quadrature(degree + 1)
      , mpi_communicator(triangulation.get_communicator())
      , layout(triangulation, fe, mapping)
      , mass_model(layout, fe, mapping, quadrature, materials)
      , cells(layout.dof_handler(),
              fe,
              mapping,
              quadrature,
              materials,
              *kinematics,
              damping.stiffness_coefficient)
      , system_tangent(linear_solver)
      , stable_increment(layout, mass_model)
  {
    check_degree(degree);
    for (const auto &b : body_list)
      if (b.rigid)
        {
          check_input(b.rigid_stiffness_factor >= 1.0,
                      "Body " + b.name + "/Rigid stiffness factor: at least 1 (got " +
                          std::to_string(b.rigid_stiffness_factor) + ")");
          stiffened_materials.push_back(b.material->stiffened(b.rigid_stiffness_factor));
          materials[b.id] = stiffened_materials.back().get();
        }
      else
        materials[b.id] = b.material.get();
    for (const auto &cell : triangulation.active_cell_iterators())
      check_input(!cell->is_locally_owned() || materials.count(cell->material_id()) > 0,
                  "the mesh has cells of volume tag " + std::to_string(cell->material_id()) +
                      " that no body claims");
    check_linear_solver(linear_solver, mpi_communicator);
  }

  const Material &
  SolidModel::material(const material_id id) const
  {
    const Body *b = body_of(id);
    return b ? *b->material : *materials.at(id);
  }

  const SolidModel::Body *
  SolidModel::body_of(const material_id id) const
  {
    for (const auto &b : body_list)
      if (b.id == id)
        return &b;
    return nullptr;
  }

  bool
  SolidModel::is_rigid(const material_id id) const
  {
    const Body *b = body_of(id);
    return b && b->rigid;
  }

  bool
  SolidModel::is_substructure(const material_id id) const
  {
    const Body *b = body_of(id);
    return b && b->substructure;
  }

  void
  SolidModel::add_prescribed_motion(const boundary_id                    face,
                                    const std::array<bool, 3>           &components,
                                    std::shared_ptr<dealii::Function<3>> value,
                                    std::shared_ptr<const Amplitude>     amplitude)
  {
    layout.add_prescribed_motion(face, components, std::move(value), std::move(amplitude));
  }

  void
  SolidModel::add_traction(const boundary_id                face,
                           const Tensor<1, 3>              &traction,
                           std::shared_ptr<const Amplitude> amplitude)
  {
    dead_loads.add_traction(face, traction, std::move(amplitude));
  }

  void
  SolidModel::add_body_force(const material_id                body,
                             const Tensor<1, 3>              &force_per_volume,
                             std::shared_ptr<const Amplitude> amplitude)
  {
    dead_loads.add_body_force(body, force_per_volume, std::move(amplitude));
  }

  void
  SolidModel::setup()
  {
    layout.distribute();
    set_up_rigid_bodies();
    LinearSolver &solver = system_tangent.linear_solver();
    if (solver.is_iterative())
      {
        std::vector<Point<3>>     location;
        std::vector<unsigned int> component;
        layout.owned_support_points(location, component);
        solver.set_rigid_body_modes(location, component);
      }
    build_matrices();
    dead_loads.assemble(layout, fe, mapping, quadrature, face_quadrature);
    if (rigid_bodies)
      set_up_rigid_mass_and_stiffness();
  }

  void
  SolidModel::set_up_rigid_bodies()
  {
    std::vector<RigidBodyKinematics::Body> rigid;
    for (const auto &b : body_list)
      if (b.rigid)
        rigid.push_back({b.id, b.name});
    if (rigid.empty())
      return;
    rigid_bodies = std::make_unique<RigidBodyKinematics>(
        layout.dof_handler(), mapping, layout.owned_dofs(), rigid, mpi_communicator);
    // A prescribed motion would fight the masters for the body's nodes.
    std::vector<types::global_dof_index> owned_prescribed;
    for (const unsigned int k : layout.prescribed_owned())
      owned_prescribed.push_back(layout.partitioner()->local_to_global(k));
    int clash = 0;
    for (const auto i : owned_prescribed)
      if (rigid_bodies->rigid_dofs().is_element(i))
        clash = 1;
    check_input(Utilities::MPI::max(clash, mpi_communicator) == 0,
                "a boundary condition prescribes the motion of a rigid body's nodes; hold a "
                "rigid body by a joint (to the ground) instead");
    system_tangent.set_rigid_bodies(rigid_bodies.get());
    // Each body's mass and stiffness are dense blocks over its masters.
    for (const auto &frame : rigid_bodies->frames())
      layout.add_coupled_block(
          std::vector<unsigned int>(frame.masters.begin(), frame.masters.end()));
  }

  void
  SolidModel::set_up_rigid_mass_and_stiffness()
  {
    // The condensed mass T^T M T on the masters, column by column (collective), and the
    // stiffness of the one strain left, from the body's volume and stiffened material.
    rigid_mass.clear();
    rigid_strain.clear();
    FieldVector unit, column;
    initialize_vector(unit);
    initialize_vector(column);
    for (unsigned int b = 0; b < rigid_bodies->frames().size(); ++b)
      {
        const auto        &frame = rigid_bodies->frames()[b];
        FullMatrix<double> mass(12, 12);
        for (unsigned int k = 0; k < 12; ++k)
          {
            unit = 0.0;
            if (unit.in_local_range(frame.masters[k]))
              unit(frame.masters[k]) = 1.0;
            mass_vmult(column, unit);
            const auto values = rigid_bodies->master_values(b, column);
            for (unsigned int l = 0; l < 12; ++l)
              mass(l, k) = values[l];
          }
        rigid_mass.push_back(mass);
        const Material &stiffened = *materials.at(frame.id);
        rigid_strain.emplace_back(
            stiffened, mass_model.mass_of(frame.id) / stiffened.density(), frame.gradients);
      }
  }

  std::vector<DenseBlock>
  SolidModel::rigid_body_blocks(const FieldVector                  &u,
                                const double                        c_mass,
                                const CellAssembly::TangentWeights &weights) const
  {
    std::vector<DenseBlock> blocks;
    for (unsigned int b = 0; b < rigid_strain.size(); ++b)
      {
        DenseBlock  block;
        const auto &masters = rigid_bodies->frames()[b].masters;
        block.dofs.assign(masters.begin(), masters.end());
        block.values = rigid_strain[b].tangent(
            rigid_bodies->master_values(b, u), weights.material, weights.geometric);
        block.values.add(c_mass, rigid_mass[b]);
        blocks.push_back(std::move(block));
      }
    return blocks;
  }

  void
  SolidModel::build_matrices()
  {
    const DynamicSparsityPattern sparsity = layout.sparsity_pattern();
    mass_model.assemble(sparsity, layout.component_sparsity_pattern());
    if (substructures)
      {
        // The factorized copy without the substructures' followers' couplings.
        DynamicSparsityPattern factorized(
            sparsity.n_rows(), sparsity.n_cols(), sparsity.row_index_set());
        const IndexSet &rows = sparsity.row_index_set();
        for (unsigned int r = 0; r < sparsity.n_rows(); ++r)
          if (rows.size() == 0 || rows.is_element(r))
            for (auto it = sparsity.begin(r); it != sparsity.end(r); ++it)
              {
                const auto j = it->column();
                if (j == r || (!substructures->is_follower(r) && !substructures->is_follower(j)))
                  factorized.add(r, j);
              }
        system_tangent.reinit(layout, sparsity, factorized);
      }
    else
      system_tangent.reinit(layout, sparsity);
    // The tangents of the couplings on condensed bodies, apart: they are condensed, T^T H T.
    reinit_coupling_matrix(on_rigid_body, rigid_coupling_tangent);
    reinit_coupling_matrix(on_substructure, substructure_coupling_tangent);
    ghost_u.reinit(layout.partitioner());
    ghost_v.reinit(layout.partitioner());
  }

  void
  SolidModel::reinit_coupling_matrix(const std::vector<bool>        &flags,
                                     TrilinosWrappers::SparseMatrix &matrix) const
  {
    if (std::find(flags.begin(), flags.end(), true) == flags.end())
      return;
    DynamicSparsityPattern pattern(layout.owned_dofs());
    for (unsigned int c = 0; c < couplings.size(); ++c)
      if (flags[c])
        for (const unsigned int i : couplings[c]->dofs())
          if (layout.owned_dofs().is_element(i))
            for (const unsigned int j : couplings[c]->dofs())
              pattern.add(i, j);
    matrix.reinit(layout.owned_dofs(), layout.owned_dofs(), pattern, mpi_communicator);
  }

  void
  SolidModel::set_up_substructures(std::vector<SubstructureKinematics::Body> bodies)
  {
    Assert(couplings.empty(), ExcMessage("set_up_substructures() before the couplings"));
    std::set<material_id> skipped;
    for (auto &b : bodies)
      {
        const auto found = std::find_if(
            body_list.begin(), body_list.end(), [&](const Body &x) { return x.id == b.id; });
        Assert(found != body_list.end() && found->substructure,
               ExcMessage("set_up_substructures() for a body that is not a substructure"));
        const Material &m  = *found->material;
        const double    E  = m.youngs_modulus() * found->rigid_stiffness_factor;
        const double    nu = m.poissons_ratio();
        b.volume           = mass_model.mass_of(b.id) / m.density();
        b.mu               = E / (2.0 * (1.0 + nu));
        b.lambda           = E * nu / ((1.0 + nu) * (1.0 - 2.0 * nu));
        skipped.insert(b.id);
      }
    substructures = std::make_unique<SubstructureKinematics>(layout.dof_handler(),
                                                             mapping,
                                                             layout.owned_dofs(),
                                                             bodies,
                                                             mass_model.consistent(),
                                                             mpi_communicator);
    // A prescribed motion would fight the frame and the modes for the body's nodes.
    int clash = 0;
    for (const unsigned int k : layout.prescribed_owned())
      if (substructures->substructure_dofs().is_element(layout.partitioner()->local_to_global(k)))
        clash = 1;
    check_input(Utilities::MPI::max(clash, mpi_communicator) == 0,
                "a boundary condition prescribes the motion of a substructure's nodes; hold a "
                "substructure by a joint (to the ground) instead");
    cells.skip_bodies(skipped);
    if (residual_forces)
      setup_residual_sweep(); // without their cells
    system_tangent.set_substructures(substructures.get());
    for (unsigned int b = 0; b < substructures->n_bodies(); ++b)
      layout.add_coupled_block(substructures->carriers(b));
    build_matrices();
  }

  void
  SolidModel::mesh_fields(const FieldVector &u_state,
                          const FieldVector &v_state,
                          FieldVector       &u,
                          FieldVector       &v,
                          FieldVector       *stress_field) const
  {
    // Every field the state, then the substructures' nodes at their motion.
    u.copy_locally_owned_data_from(u_state);
    if (v_state.size() == u_state.size() && v.size() == u.size())
      v.copy_locally_owned_data_from(v_state);
    if (stress_field)
      stress_field->copy_locally_owned_data_from(u_state);
    if (substructures)
      substructures->expand_state(u_state, v_state, u, v, stress_field);
  }

  const KinematicsKernel &
  SolidModel::stress_kernel(const material_id id) const
  {
    return is_substructure(id) && substructures ? *small_strain : *kinematics;
  }

  Tensor<2, 3>
  SolidModel::orientation(const material_id id) const
  {
    const int b = substructures ? substructures->find_body(id) : -1;
    return b < 0 ? Tensor<2, 3>(unit_symmetric_tensor<3>()) : substructures->frame_orientation(b);
  }

  std::shared_ptr<Attachment>
  SolidModel::make_attachment(const std::string  &name,
                              const boundary_id   face,
                              const Tensor<1, 3> &axis,
                              const Tensor<1, 3> &inplane_direction) const
  {
    return std::make_shared<Attachment>(
        name, layout.dof_handler(), mapping, face, axis, inplane_direction);
  }

  void
  SolidModel::add_coupling(std::shared_ptr<const Coupling> coupling)
  {
    // Setup only: each coupling widens the pattern, so matrices are rebuilt (a few ms). One on
    // a rigid body's face reaches its masters through T: their DoFs join its block.
    std::vector<unsigned int>       block = coupling->dofs();
    const std::vector<unsigned int> touched =
        rigid_bodies ? rigid_bodies->bodies_touched(block) : std::vector<unsigned int>();
    const std::vector<unsigned int> touched_substructures =
        substructures ? substructures->bodies_touched(block) : std::vector<unsigned int>();
    const bool rigid = !touched.empty();
    check_input(!rigid || touched_substructures.empty(),
                "a joint or load between a rigid body and a substructure is not available yet "
                "(make one of them Finite elements)");
    for (const unsigned int b : touched)
      for (const unsigned int m : rigid_bodies->frames()[b].masters)
        block.push_back(m);
    for (const unsigned int b : touched_substructures)
      for (const unsigned int m : substructures->carriers(b))
        block.push_back(m);
    layout.add_coupled_block(block);
    couplings.push_back(std::move(coupling));
    on_rigid_body.push_back(rigid);
    on_substructure.push_back(!touched_substructures.empty());
    build_matrices();
  }

  void
  SolidModel::interpolate_rigid_velocity(const Tensor<1, 3> &translation,
                                         const Tensor<1, 3> &angular_velocity,
                                         const Tensor<1, 3> &center,
                                         FieldVector        &v) const
  {
    const DoFHandler<3>                        &dofs = layout.dof_handler();
    std::map<types::global_dof_index, Point<3>> points;
    DoFTools::map_dofs_to_support_points(mapping, dofs, points);
    v.reinit(layout.partitioner());
    std::vector<types::global_dof_index> indices(fe.n_dofs_per_cell());
    for (const auto &cell : owned_cells(dofs))
      {
        cell->get_dof_indices(indices);
        for (unsigned int i = 0; i < indices.size(); ++i)
          if (v.in_local_range(indices[i]))
            {
              const unsigned int c = fe.system_to_component_index(i).first;
              const Tensor<1, 3> vel =
                  translation + cross_product_3d(angular_velocity, points.at(indices[i]) - center);
              v(indices[i]) = vel[c];
            }
      }
    if (substructures)
      substructures->rigid_velocity(translation, angular_velocity, center, v);
  }

  SolidModel::NodalLayout
  SolidModel::nodal_layout() const
  {
    const DoFHandler<3> &dofs = layout.dof_handler();
    NodalLayout          nodes;
    nodes.component.resize(dofs.n_dofs());
    nodes.x_dof.resize(dofs.n_dofs());
    nodes.position.resize(dofs.n_dofs());
    DoFTools::map_dofs_to_support_points(mapping, dofs, nodes.position);
    std::vector<types::global_dof_index> indices(fe.n_dofs_per_cell());
    for (const auto &cell : dofs.active_cell_iterators())
      {
        cell->get_dof_indices(indices);
        for (unsigned int i = 0; i < indices.size(); ++i)
          {
            const auto [c, base]        = fe.system_to_component_index(i);
            nodes.component[indices[i]] = c;
            nodes.x_dof[indices[i]]     = indices[fe.component_to_system_index(0, base)];
          }
      }
    return nodes;
  }

  double
  SolidModel::mass_of(const material_id body) const
  {
    return mass_model.mass_of(body);
  }

  unsigned int
  SolidModel::n_dofs() const
  {
    return layout.dof_handler().n_dofs();
  }

  void
  SolidModel::initialize_vector(FieldVector &v) const
  {
    v.reinit(layout.partitioner());
  }

  const FieldVector &
  SolidModel::ghosted(const FieldVector &u) const
  {
    ghost_u.copy_locally_owned_data_from(u);
    CommunicationClock::Scope exchange;
    ghost_u.update_ghost_values();
    return ghost_u;
  }

  const FieldVector &
  SolidModel::ghosted_velocity(const FieldVector &v_owned) const
  {
    if (v_owned.size() != n_dofs())
      return v_owned;
    ghost_v.copy_locally_owned_data_from(v_owned);
    CommunicationClock::Scope exchange;
    ghost_v.update_ghost_values();
    return ghost_v;
  }

  const SparseMatrix<double> &
  SolidModel::serial_mass() const
  {
    return mass_model.serial();
  }

  std::vector<bool>
  SolidModel::prescribed_dofs() const
  {
    AssertThrow(Utilities::MPI::n_mpi_processes(mpi_communicator) == 1,
                ExcMessage("prescribed_dofs() over all DoFs is for one rank"));
    const std::vector<bool> &flags = layout.prescribed_flags();
    return std::vector<bool>(flags.begin(), flags.begin() + n_dofs());
  }

  void
  SolidModel::set_prescribed_values(const double t, FieldVector &u) const
  {
    layout.set_prescribed_values(t, u);
  }

  void
  SolidModel::zero_prescribed_entries(FieldVector &r) const
  {
    layout.zero_prescribed_entries(r);
  }

  bool
  SolidModel::is_prescribed(const unsigned int i) const
  {
    return layout.is_prescribed(i);
  }

  void
  SolidModel::mass_vmult(FieldVector &out, const FieldVector &in) const
  {
    if (!rigid_bodies && !substructures)
      {
        mass_model.vmult(out, in);
        return;
      }
    // T^T M T: the rigid bodies' mass condensed on their masters. The substructures' mass
    // M(z) of their coordinates at the last state (their FE mass acts on zeros).
    if (expanded_mass_argument.size() != in.size())
      expanded_mass_argument.reinit(in, true);
    expanded_mass_argument.copy_locally_owned_data_from(in);
    if (rigid_bodies)
      rigid_bodies->expand(expanded_mass_argument);
    if (substructures)
      substructures->zero_bodies(expanded_mass_argument);
    mass_model.vmult(out, expanded_mass_argument);
    if (rigid_bodies)
      rigid_bodies->condense(out);
    if (substructures)
      substructures->add_mass_vmult(out, in);
  }

  const FieldVector &
  SolidModel::expanded(const FieldVector &field, FieldVector &scratch, const bool velocity) const
  {
    if ((!rigid_bodies && !substructures) || field.size() != n_dofs())
      return field;
    if (scratch.size() != field.size())
      scratch.reinit(field, true);
    scratch.copy_locally_owned_data_from(field);
    if (rigid_bodies)
      rigid_bodies->expand(scratch);
    if (substructures)
      {
        if (velocity)
          substructures->expand_velocity(scratch);
        else
          substructures->expand_displacement(scratch);
      }
    return scratch;
  }

  void
  SolidModel::condense_forces(SystemForces &forces, const double geometric_weight) const
  {
    if (rigid_bodies)
      for (FieldVector *f : {&forces.internal, &forces.damping, &forces.external})
        rigid_bodies->condense(*f);
    if (substructures)
      {
        substructures->condense(forces.internal, geometric_weight);
        substructures->condense(forces.damping, geometric_weight);
        substructures->condense(forces.external, -geometric_weight);
        forces.strain_energy += substructures->add_forces(
            forces.internal, forces.damping, damping.stiffness_coefficient);
      }
  }

  void
  SolidModel::evaluate(const double               t,
                       const FieldVector         &u_owned,
                       const FieldVector         &v_owned,
                       SystemForces              &forces,
                       const TangentCoefficients *coefficients)
  {
    const auto start = std::chrono::steady_clock::now();
    if (forces.internal.size() != n_dofs())
      forces.reinit(ghost_u);
    else
      for (FieldVector *f : {&forces.internal, &forces.damping, &forces.external})
        *f = 0.0;
    forces.strain_energy = 0.0;
    // The cells and couplings read ghost entries: ghosted copies of u and v, of the rigid
    // bodies' nodes following their masters (u = T u_hat) and of the substructures' nodes
    // at the motion of their coordinates.
    if (substructures)
      {
        substructures->set_state(u_owned, v_owned);
        substructures->clear_moments();
      }
    const FieldVector &u_full = expanded(u_owned, expanded_u);
    const FieldVector &v_full = expanded(v_owned, expanded_v, true);
    const FieldVector &u      = ghosted(u_full);
    const FieldVector &v      = ghosted_velocity(v_full);
    if (coefficients == nullptr && residual_forces)
      {
        const FieldVector &velocity = v.size() == n_dofs() ? v : zero_velocity;
        forces.strain_energy =
            residual_forces->apply(u, velocity, forces.internal, forces.damping, no_bulk_viscosity);
        add_mass_damping(v_full, forces);
        add_loads_and_couplings(t, u, forces, 0.0);
        condense_forces(forces, 0.0);
        assembly_seconds += seconds_since(start);
        return;
      }

    // A linear model's tangent depends on the coefficients only: keep its factorization.
    const bool reuse = coefficients != nullptr && has_constant_tangent() &&
                       std::all_of(couplings.begin(),
                                   couplings.end(),
                                   [](const auto &c) { return c->has_constant_tangent(); }) &&
                       system_tangent.holds(*coefficients);
    const bool                   assemble_matrix = coefficients != nullptr && !reuse;
    CellAssembly::TangentWeights weights;
    if (assemble_matrix)
      {
        weights.material =
            coefficients->stiffness + coefficients->damping * damping.stiffness_coefficient;
        weights.geometric       = coefficients->stiffness;
        system_tangent.matrix() = 0.0;
        if (rigid_coupling_tangent.m() > 0)
          rigid_coupling_tangent = 0.0;
        if (substructure_coupling_tangent.m() > 0)
          substructure_coupling_tangent = 0.0;
      }
    const bool with_matrix =
        assemble_matrix && (weights.material != 0.0 || weights.geometric != 0.0);
    cells.assemble(u, v, weights, forces, with_matrix ? &system_tangent.matrix() : nullptr);

    add_mass_damping(v_full, forces);
    add_loads_and_couplings(
        t, u, forces, assemble_matrix && coefficients->couplings ? weights.geometric : 0.0);
    condense_forces(forces, assemble_matrix ? weights.geometric : 0.0);

    if (assemble_matrix)
      {
        // The cells' entries of rows other ranks own travel to them here.
        {
          CommunicationClock::Scope exchange;
          system_tangent.matrix().compress(VectorOperation::add);
        }
        const double c_mass = coefficients->mass + coefficients->damping * damping.mass_coefficient;
        if (c_mass != 0.0)
          system_tangent.matrix().add(c_mass, mass_model.consistent());
        if (rigid_bodies || substructures)
          {
            std::vector<DenseBlock>               blocks;
            std::vector<const Epetra_CrsMatrix *> condensed;
            if (rigid_bodies)
              {
                blocks = rigid_body_blocks(u_full, c_mass, weights);
                if (rigid_coupling_tangent.m() > 0)
                  {
                    rigid_coupling_tangent.compress(VectorOperation::add);
                    condensed_coupling_tangent = rigid_bodies->condense(rigid_coupling_tangent);
                    condensed.push_back(condensed_coupling_tangent.get());
                  }
              }
            if (substructures)
              {
                for (auto &block :
                     substructures->blocks(c_mass, coefficients->damping, weights.material))
                  blocks.push_back(std::move(block));
                if (substructure_coupling_tangent.m() > 0)
                  {
                    substructure_coupling_tangent.compress(VectorOperation::add);
                    condensed_substructure_couplings =
                        substructures->condense(substructure_coupling_tangent);
                    condensed.push_back(condensed_substructure_couplings.get());
                  }
              }
            system_tangent.constrain(layout, *coefficients, blocks, condensed);
          }
        else
          system_tangent.constrain(layout, *coefficients);
        if (corotated_tangent)
          corotated_tangent->forget_factorization();
      }
    assembly_seconds += seconds_since(start);
  }

  void
  SolidModel::add_mass_damping(const FieldVector &v, SystemForces &forces) const
  {
    // Mass-proportional damping alpha_R M v (consistent mass).
    if (damping.mass_coefficient == 0.0 || v.size() != n_dofs())
      return;
    FieldVector Mv(layout.partitioner());
    mass_model.vmult(Mv, v);
    forces.damping.add(damping.mass_coefficient, Mv);
  }

  void
  SolidModel::add_loads_and_couplings(const double       t,
                                      const FieldVector &u,
                                      SystemForces      &forces,
                                      const double       tangent_factor)
  {
    dead_loads.add_to(t, forces.external);
    forces.joint_energy = 0.0;
    for (unsigned int c = 0; c < couplings.size(); ++c)
      {
        const Coupling &coupling = *couplings[c];
        coupling.add_force(t, u, forces.internal, forces.external);
        forces.joint_energy += coupling.stored_energy(u);
        if (tangent_factor != 0.0)
          coupling.add_tangent(t,
                               u,
                               tangent_factor,
                               on_rigid_body[c]     ? rigid_coupling_tangent
                               : on_substructure[c] ? substructure_coupling_tangent
                                                    : system_tangent.matrix());
      }
  }

  std::vector<bool>
  SolidModel::dofs_outside(const material_id body) const
  {
    const DoFHandler<3>                 &dofs = layout.dof_handler();
    std::vector<bool>                    outside(dofs.n_dofs(), true);
    std::vector<types::global_dof_index> indices(fe.n_dofs_per_cell());
    for (const auto &cell : dofs.active_cell_iterators())
      if (cell->material_id() == body)
        {
          cell->get_dof_indices(indices);
          for (const auto i : indices)
            outside[i] = false;
        }
    return outside;
  }

  void
  SolidModel::setup_residual_sweep()
  {
    // The substructures' cells are left out: their forces come from their modes.
    std::map<material_id, const Material *> swept = materials;
    for (const auto &b : body_list)
      if (b.substructure && substructures)
        swept.erase(b.id);
    // The vectorized kernel (where the processor has one): its forces are closer to the
    // assembled ones than deal.II's scalar sweep, whose round-off stalled Newton on the
    // 1000x stiffer three-bar (doc/benchmarks.md).
    residual_forces =
        std::make_unique<InternalForceOperator>(mapping,
                                                layout.dof_handler(),
                                                fe.degree,
                                                formulation,
                                                swept,
                                                damping.stiffness_coefficient,
                                                InternalForceOperator::BulkViscosity{0.0, 0.0},
                                                ForceKernelPath::automatic);
    zero_velocity.reinit(layout.partitioner());
  }

  void
  SolidModel::setup_explicit(const InternalForceOperator::BulkViscosity &bulk_viscosity,
                             const ForceKernelPath                       kernel)
  {
    for (const auto &b : body_list)
      {
        check_input(!b.rigid,
                    "Body " + b.name +
                        "/Model: a rigid body is for the implicit schemes (its nodes follow "
                        "four masters, whose mass is not diagonal); with Central difference "
                        "use Model = Finite elements");
        check_input(!b.substructure,
                    "Body " + b.name +
                        "/Model: a substructure is for the implicit schemes so far (its mass "
                        "over its coordinates is not diagonal); with Central difference use "
                        "Model = Finite elements");
      }
    for (const auto &coupling : couplings)
      {
        const std::string obstacle = coupling->explicit_integration_obstacle();
        check_input(obstacle.empty(), obstacle);
      }
    explicit_forces = std::make_unique<InternalForceOperator>(mapping,
                                                              layout.dof_handler(),
                                                              fe.degree,
                                                              formulation,
                                                              materials,
                                                              damping.stiffness_coefficient,
                                                              bulk_viscosity,
                                                              kernel);
    stable_increment.compute_element_frequencies(fe, mapping, quadrature, materials);
  }

  ForceKernelPath
  SolidModel::explicit_force_kernel() const
  {
    Assert(explicit_forces, ExcMessage("setup_explicit() first"));
    return explicit_forces->kernel_path();
  }

  double
  SolidModel::scale_mass_to_increment(const double target_increment)
  {
    Assert(explicit_forces, ExcMessage("setup_explicit() first"));
    return mass_model.scale_to_increment(stable_increment.element_frequencies_squared(),
                                         target_increment);
  }

  FrequencyEstimate
  SolidModel::estimate_frequencies(const double t, const FieldVector &u_owned, const bool global)
  {
    Assert(explicit_forces, ExcMessage("setup_explicit() first"));
    FrequencyEstimate estimate;
    auto             &matrix_K = system_tangent.matrix();
    const auto        matrix   = [&matrix_K](FieldVector &dst, const FieldVector &src) {
      matrix_K.vmult(dst, src);
    };
    estimate.element            = stable_increment.largest_element_frequency_squared();
    const FieldVector &u        = ghosted(u_owned);
    const auto         bounding = [](const auto &c) { return c->bounds_stable_increment(); };
    if (std::any_of(couplings.begin(), couplings.end(), bounding))
      {
        // The couplings on their own: their penalty Hessians against the lumped mass.
        matrix_K = 0.0;
        for (const auto &coupling : couplings)
          if (coupling->bounds_stable_increment())
            coupling->add_tangent(t, u, 1.0, matrix_K);
        matrix_K.compress(VectorOperation::add);
        estimate.couplings = stable_increment.largest_eigenvalue(matrix);
        estimate.element   = std::max(estimate.element, estimate.couplings);
      }
    if (global)
      {
        // The whole linearized operator at u: elements (with the geometric stiffness of the
        // current stress) and couplings together.
        SystemForces        scratch;
        TangentCoefficients stiffness_only{0.0, 0.0, 1.0};
        evaluate(t, u_owned, FieldVector(), scratch, &stiffness_only);
        estimate.global = stable_increment.largest_eigenvalue(matrix);
      }
    if (explicit_forces->has_damping() || damping.mass_coefficient != 0.0)
      {
        // The damping operator C(u) v: Rayleigh plus the linear bulk viscosity, whose
        // highest mode sets xi (with Q2's 27 points it damps more than b1 alone).
        const FieldVector &lumped           = mass_model.lumped();
        const auto         damping_operator = [&](FieldVector &dst, const FieldVector &src) {
          explicit_forces->apply_linear_damping(u_owned, src, dst);
          for (unsigned int k = 0; k < src.locally_owned_size(); ++k)
            dst.local_element(k) +=
                damping.mass_coefficient * lumped.local_element(k) * src.local_element(k);
        };
        estimate.damping = stable_increment.largest_eigenvalue(damping_operator);
      }
    return estimate;
  }

  void
  SolidModel::evaluate_explicit(const double       t,
                                const FieldVector &u,
                                const FieldVector &v,
                                SystemForces      &forces)
  {
    Assert(explicit_forces, ExcMessage("setup_explicit() first"));
    const auto start = std::chrono::steady_clock::now();
    // The others are overwritten by the sweep.
    if (forces.external.size() != n_dofs())
      forces.external.reinit(layout.partitioner());
    else
      forces.external = 0.0;
    forces.strain_energy =
        explicit_forces->apply(u, v, forces.internal, forces.damping, forces.bulk_viscosity);
    if (damping.mass_coefficient != 0.0)
      {
        const FieldVector &lumped = mass_model.lumped();
        for (unsigned int k = 0; k < v.locally_owned_size(); ++k)
          forces.damping.local_element(k) +=
              damping.mass_coefficient * lumped.local_element(k) * v.local_element(k);
      }
    add_loads_and_couplings(t, ghosted(u), forces, 0.0);
    assembly_seconds += seconds_since(start);
  }

  void
  SolidModel::solve_tangent(FieldVector &x, const FieldVector &b)
  {
    const auto start = std::chrono::steady_clock::now();
    system_tangent.solve(layout, x, b);
    solver_seconds += seconds_since(start);
  }

  bool
  SolidModel::turn_tangent(const FieldVector &u_tangent, const FieldVector &u)
  {
    // A substructure turns through its frame coordinates, not through its nodes.
    if (substructures)
      return false;
    if (!corotated_tangent)
      {
        FieldVector layout_field;
        initialize_vector(layout_field);
        corotated_tangent = std::make_unique<CorotatedTangent>(
            layout.dof_handler(),
            mapping,
            couplings,
            layout_field,
            [this](FieldVector &x, const FieldVector &b) { solve_tangent(x, b); },
            [this](FieldVector &w) { layout.zero_prescribed_entries(w); },
            [this](FieldVector &w) {
              if (rigid_bodies)
                rigid_bodies->condense(w);
            });
      }
    corotated_tangent->turn(u_tangent, u);
    return true;
  }

  void
  SolidModel::solve_turned_tangent(FieldVector &z, const FieldVector &r)
  {
    corotated_tangent->solve(z, r);
  }
} // namespace flexmbd
