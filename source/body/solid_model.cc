#include <deal.II/base/timer.h>
#include <deal.II/base/work_stream.h>
#include <deal.II/dofs/dof_renumbering.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/fe/mapping_q_eulerian.h>
#include <deal.II/grid/filtered_iterator.h>
#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/lapack_full_matrix.h>
#include <deal.II/lac/sparsity_tools.h>
#include <deal.II/lac/utilities.h>
#include <deal.II/lac/vector_memory.h>

#include <flexmbd/base/communication_clock.h>
#include <flexmbd/base/input_error.h>
#include <flexmbd/base/root_process.h>
#include <flexmbd/body/solid_model.h>

#include <algorithm>
#include <chrono>
#include <functional>
#include <mutex>
#include <set>

#include <Epetra_CrsMatrix.h>
#include <Epetra_Map.h>

namespace flexmbd
{
  using namespace dealii;

  namespace
  {
    /** The cells this rank assembles (all of them on a serial mesh). */
    using OwnedCell = FilteredIterator<DoFHandler<3>::active_cell_iterator>;
    OwnedCell
    owned_begin(const DoFHandler<3> &dofs)
    {
      return OwnedCell(IteratorFilters::LocallyOwnedCell(), dofs.begin_active());
    }
    OwnedCell
    owned_end(const DoFHandler<3> &dofs)
    {
      return OwnedCell(IteratorFilters::LocallyOwnedCell(), dofs.end());
    }
    IteratorRange<OwnedCell>
    owned_cells(const DoFHandler<3> &dofs)
    {
      return {owned_begin(dofs), owned_end(dofs)};
    }

    bool
    any_rank(const bool value, const MPI_Comm comm)
    {
      return Utilities::MPI::max(value ? 1 : 0, comm) > 0;
    }
  } // namespace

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
      , damping(damping)
      , fe(FE_Q<3>(degree), 3)
      , quadrature(degree + 1)
      , face_quadrature(degree + 1)
      , dofs(triangulation)
      , mpi_communicator(triangulation.get_communicator())
      , solver(linear_solver)
  {
    check_input(degree == 1 || degree == 2,
                "Discretization/Polynomial degree must be 1 or 2 (got " + std::to_string(degree) +
                    ")");
    for (const auto &b : body_list)
      materials[b.id] = b.material.get();
    for (const auto &cell : triangulation.active_cell_iterators())
      check_input(!cell->is_locally_owned() || materials.count(cell->material_id()) > 0,
                  "the mesh has cells of volume tag " + std::to_string(cell->material_id()) +
                      " that no body claims (list every body's physical group in Bodies)");
    check_input(linear_solver.type != LinearSolver::Type::umfpack ||
                    Utilities::MPI::n_mpi_processes(mpi_communicator) == 1,
                "Linear solver/Type: UMFPACK runs on one MPI rank; with several use MUMPS, KLU "
                "or CG+AMG");
  }

  const Material &
  SolidModel::material(const material_id id) const
  {
    return *materials.at(id);
  }

  void
  SolidModel::add_prescribed_motion(const boundary_id                    face,
                                    const std::array<bool, 3>           &components,
                                    std::shared_ptr<dealii::Function<3>> value,
                                    std::shared_ptr<const Amplitude>     amplitude)
  {
    PrescribedMotion m;
    m.face      = face;
    m.mask      = components;
    m.value     = std::move(value);
    m.amplitude = std::move(amplitude);
    motions.push_back(std::move(m));
  }

  void
  SolidModel::add_traction(const boundary_id                face,
                           const Tensor<1, 3>              &traction,
                           std::shared_ptr<const Amplitude> amplitude)
  {
    pending_loads.push_back({true, face, traction, std::move(amplitude)});
  }

  void
  SolidModel::add_body_force(const material_id                body,
                             const Tensor<1, 3>              &force_per_volume,
                             std::shared_ptr<const Amplitude> amplitude)
  {
    pending_loads.push_back({false, body, force_per_volume, std::move(amplitude)});
  }

  void
  SolidModel::setup()
  {
    dofs.distribute_dofs(fe);
    DoFRenumbering::Cuthill_McKee(dofs);
    owned_dofs = dofs.locally_owned_dofs();
    DoFTools::extract_locally_relevant_dofs(dofs, relevant_dofs);

    // Prescribed DoFs: gather them per motion with their support points and components, on
    // this rank's own cells (the ranks' lists together hold each prescribed DoF once).
    std::map<types::global_dof_index, Point<3>> support_points;
    DoFTools::map_dofs_to_support_points(mapping, dofs, support_points);
    std::vector<types::global_dof_index> local(fe.n_dofs_per_face());
    for (auto &m : motions)
      {
        std::set<types::global_dof_index> taken;
        bool                              found_face = false;
        for (const auto &cell : owned_cells(dofs))
          for (const unsigned int f : cell->face_indices())
            if (cell->face(f)->at_boundary() && cell->face(f)->boundary_id() == m.face)
              {
                found_face = true;
                cell->face(f)->get_dof_indices(local);
                for (unsigned int i = 0; i < local.size(); ++i)
                  {
                    const unsigned int c = fe.face_system_to_component_index(i, f).first;
                    if (m.mask[c] && owned_dofs.is_element(local[i]) &&
                        taken.insert(local[i]).second)
                      {
                        m.dofs.push_back(local[i]);
                        m.components.push_back(c);
                        m.points.push_back(support_points.at(local[i]));
                      }
                  }
              }
        check_input(any_rank(found_face, mpi_communicator),
                    "a boundary condition names face tag " + std::to_string(m.face) +
                        " that has no faces on the mesh boundary");
      }
    if (solver.is_iterative())
      {
        // Location and component of each owned DoF, in the owned order.
        std::vector<Point<3>>                location(owned_dofs.n_elements());
        std::vector<unsigned int>            component(owned_dofs.n_elements());
        std::vector<types::global_dof_index> cell_dofs(fe.n_dofs_per_cell());
        for (const auto &cell : owned_cells(dofs))
          {
            cell->get_dof_indices(cell_dofs);
            for (unsigned int i = 0; i < cell_dofs.size(); ++i)
              if (owned_dofs.is_element(cell_dofs[i]))
                {
                  const auto k = owned_dofs.index_within_set(cell_dofs[i]);
                  component[k] = fe.system_to_component_index(i).first;
                  location[k]  = support_points.at(cell_dofs[i]);
                }
          }
        solver.set_rigid_body_modes(location, component);
      }
    build_sparsity();
    assemble_loads();
  }

  void
  SolidModel::build_partitioner()
  {
    IndexSet ghosts = relevant_dofs;
    for (const auto &block : coupled_dofs)
      for (const unsigned int i : block)
        ghosts.add_index(i);
    partitioner =
        std::make_shared<Utilities::MPI::Partitioner>(owned_dofs, ghosts, mpi_communicator);

    // The prescribed flags of the owned DoFs, carried to every rank that reads them.
    FieldVector flags(partitioner);
    for (const auto &m : motions)
      for (const auto i : m.dofs)
        flags(i) = 1.0;
    flags.update_ghost_values();
    const unsigned int n_local = partitioner->locally_owned_size() + partitioner->n_ghost_indices();
    prescribed.assign(n_local, false);
    prescribed_owned.clear();
    for (unsigned int k = 0; k < n_local; ++k)
      if (flags.local_element(k) != 0.0)
        {
          prescribed[k] = true;
          if (k < partitioner->locally_owned_size())
            prescribed_owned.push_back(k);
        }
    ghost_u.reinit(partitioner);
    ghost_v.reinit(partitioner);
  }

  void
  SolidModel::build_sparsity()
  {
    build_partitioner();
    DynamicSparsityPattern dsp(relevant_dofs);
    DoFTools::make_sparsity_pattern(dofs, dsp);
    for (const auto &block : coupled_dofs)
      for (const unsigned int i : block)
        if (owned_dofs.is_element(i))
          for (const unsigned int j : block)
            dsp.add(i, j);
    SparsityTools::distribute_sparsity_pattern(dsp, owned_dofs, mpi_communicator, relevant_dofs);
    mass_matrix.reinit(owned_dofs, owned_dofs, dsp, mpi_communicator);
    tangent_matrix.reinit(owned_dofs, owned_dofs, dsp, mpi_communicator);
    constrained_matrix.reinit(owned_dofs, owned_dofs, dsp, mpi_communicator);
    tangent_assembled  = false;
    tangent_factorized = false;
    mass_copy.reset();
    assemble_mass();
  }

  std::shared_ptr<Attachment>
  SolidModel::make_attachment(const std::string  &name,
                              const boundary_id   face,
                              const Tensor<1, 3> &axis,
                              const Tensor<1, 3> &inplane_direction) const
  {
    return std::make_shared<Attachment>(name, dofs, mapping, face, axis, inplane_direction);
  }

  void
  SolidModel::add_coupling(const std::vector<unsigned int> &coupled)
  {
    // Setup only: each coupling widens the pattern, so matrices are rebuilt (a few ms).
    coupled_dofs.push_back(coupled);
    build_sparsity();
  }

  void
  SolidModel::add_joint(std::shared_ptr<const RevoluteJoint> joint)
  {
    add_coupling(joint->dofs());
    joints.push_back(std::move(joint));
  }

  void
  SolidModel::add_rotation_driver(std::shared_ptr<const RotationDriver> driver)
  {
    add_coupling(driver->dofs());
    drivers.push_back(std::move(driver));
  }

  void
  SolidModel::add_face_moment(std::shared_ptr<const FaceMoment> moment)
  {
    add_coupling(moment->dofs());
    face_moments.push_back(std::move(moment));
  }

  void
  SolidModel::assemble_mass()
  {
    FEValues<3>        fe_values(mapping, fe, quadrature, update_values | update_JxW_values);
    const unsigned int n_local = fe.n_dofs_per_cell();
    FullMatrix<double> cell_mass(n_local, n_local);
    std::vector<types::global_dof_index> indices(n_local);
    cell_lumped.resize(triangulation.n_active_cells());
    cell_mass_scale.resize(triangulation.n_active_cells(), 1.0);
    for (const auto &cell : owned_cells(dofs))
      {
        fe_values.reinit(cell);
        cell_mass        = 0.0;
        const double rho = material(cell->material_id()).density();
        for (unsigned int q = 0; q < quadrature.size(); ++q)
          for (unsigned int i = 0; i < n_local; ++i)
            {
              const unsigned int ci = fe.system_to_component_index(i).first;
              for (unsigned int j = 0; j < n_local; ++j)
                if (fe.system_to_component_index(j).first == ci)
                  cell_mass(i, j) += rho * fe_values.shape_value(i, q) *
                                     fe_values.shape_value(j, q) * fe_values.JxW(q);
            }
        cell->get_dof_indices(indices);
        mass_matrix.add(indices, cell_mass);

        // HRZ lumping (theory Eq. 25): the diagonal, scaled per component so that each
        // component carries the element's mass. Positive for Q2 (for an affine Q2 cell it
        // equals nodal Gauss-Lobatto quadrature), exact in total.
        dealii::Vector<double> &diagonal = cell_lumped[cell->active_cell_index()];
        diagonal.reinit(n_local);
        for (unsigned int c = 0; c < 3; ++c)
          {
            double element_mass = 0.0, diagonal_sum = 0.0;
            for (unsigned int i = 0; i < n_local; ++i)
              if (fe.system_to_component_index(i).first == c)
                {
                  diagonal_sum += cell_mass(i, i);
                  for (unsigned int j = 0; j < n_local; ++j)
                    element_mass += cell_mass(i, j);
                }
            for (unsigned int i = 0; i < n_local; ++i)
              if (fe.system_to_component_index(i).first == c)
                diagonal[i] = cell_mass(i, i) * element_mass / diagonal_sum;
          }
      }
    mass_matrix.compress(VectorOperation::add);
    assemble_lumped_mass();
  }

  void
  SolidModel::assemble_lumped_mass()
  {
    lumped.reinit(partitioner);
    std::vector<types::global_dof_index> indices(fe.n_dofs_per_cell());
    for (const auto &cell : owned_cells(dofs))
      {
        const unsigned int k = cell->active_cell_index();
        cell->get_dof_indices(indices);
        for (unsigned int i = 0; i < indices.size(); ++i)
          lumped(indices[i]) += cell_mass_scale[k] * cell_lumped[k][i];
      }
    lumped.compress(VectorOperation::add);
  }

  void
  SolidModel::assemble_loads()
  {
    FEValues<3>        fe_values(mapping, fe, quadrature, update_values | update_JxW_values);
    FEFaceValues<3>    fe_face(mapping, fe, face_quadrature, update_values | update_JxW_values);
    const unsigned int n_local = fe.n_dofs_per_cell();
    std::vector<types::global_dof_index> indices(n_local);
    for (const auto &load : pending_loads)
      {
        DeadLoad dead{FieldVector(partitioner), load.amplitude};
        bool     found = false;
        for (const auto &cell : owned_cells(dofs))
          {
            cell->get_dof_indices(indices);
            if (load.is_traction)
              {
                for (const unsigned int f : cell->face_indices())
                  if (cell->face(f)->at_boundary() && cell->face(f)->boundary_id() == load.id)
                    {
                      found = true;
                      fe_face.reinit(cell, f);
                      for (unsigned int q = 0; q < face_quadrature.size(); ++q)
                        for (unsigned int i = 0; i < n_local; ++i)
                          dead.unit_vector(indices[i]) +=
                              load.vector[fe.system_to_component_index(i).first] *
                              fe_face.shape_value(i, q) * fe_face.JxW(q);
                    }
              }
            else if (cell->material_id() == load.id)
              {
                found = true;
                fe_values.reinit(cell);
                for (unsigned int q = 0; q < quadrature.size(); ++q)
                  for (unsigned int i = 0; i < n_local; ++i)
                    dead.unit_vector(indices[i]) +=
                        load.vector[fe.system_to_component_index(i).first] *
                        fe_values.shape_value(i, q) * fe_values.JxW(q);
              }
          }
        dead.unit_vector.compress(VectorOperation::add);
        check_input(any_rank(found, mpi_communicator),
                    std::string(load.is_traction ? "a traction names face tag "
                                                 : "a body force names volume tag ") +
                        std::to_string(load.id) + " that has no " +
                        (load.is_traction ? "boundary faces" : "cells"));
        loads.push_back(std::move(dead));
      }
  }

  void
  SolidModel::interpolate_rigid_velocity(const Tensor<1, 3> &translation,
                                         const Tensor<1, 3> &angular_velocity,
                                         const Tensor<1, 3> &center,
                                         FieldVector        &v) const
  {
    std::map<types::global_dof_index, Point<3>> points;
    DoFTools::map_dofs_to_support_points(mapping, dofs, points);
    v.reinit(partitioner);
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
  }

  SolidModel::NodalLayout
  SolidModel::nodal_layout() const
  {
    NodalLayout layout;
    layout.component.resize(dofs.n_dofs());
    layout.x_dof.resize(dofs.n_dofs());
    layout.position.resize(dofs.n_dofs());
    DoFTools::map_dofs_to_support_points(mapping, dofs, layout.position);
    std::vector<types::global_dof_index> indices(fe.n_dofs_per_cell());
    for (const auto &cell : dofs.active_cell_iterators())
      {
        cell->get_dof_indices(indices);
        for (unsigned int i = 0; i < indices.size(); ++i)
          {
            const auto [c, base]         = fe.system_to_component_index(i);
            layout.component[indices[i]] = c;
            layout.x_dof[indices[i]]     = indices[fe.component_to_system_index(0, base)];
          }
      }
    return layout;
  }

  double
  SolidModel::mass_of(const material_id body) const
  {
    FieldVector                          ones(partitioner), Mones(partitioner);
    std::vector<types::global_dof_index> indices(fe.n_dofs_per_cell());
    for (const auto &cell : owned_cells(dofs))
      if (cell->material_id() == body)
        {
          cell->get_dof_indices(indices);
          for (unsigned int i = 0; i < indices.size(); ++i)
            if (fe.system_to_component_index(i).first == 0)
              ones(indices[i]) = 1.0;
        }
    ones.compress(VectorOperation::max);
    mass_matrix.vmult(Mones, ones);
    return ones * Mones;
  }

  unsigned int
  SolidModel::n_dofs() const
  {
    return dofs.n_dofs();
  }

  void
  SolidModel::initialize_vector(FieldVector &v) const
  {
    v.reinit(partitioner);
  }

  const FieldVector &
  SolidModel::ghosted(const FieldVector &u) const
  {
    ghost_u.copy_locally_owned_data_from(u);
    CommunicationClock::Scope exchange;
    ghost_u.update_ghost_values();
    return ghost_u;
  }

  const SparseMatrix<double> &
  SolidModel::serial_mass() const
  {
    if (!mass_copy)
      mass_copy = std::make_unique<SerialMatrix>(mass_matrix);
    return mass_copy->matrix();
  }

  std::vector<bool>
  SolidModel::prescribed_dofs() const
  {
    AssertThrow(Utilities::MPI::n_mpi_processes(mpi_communicator) == 1,
                ExcMessage("prescribed_dofs() over all DoFs is for one rank"));
    return std::vector<bool>(prescribed.begin(), prescribed.begin() + dofs.n_dofs());
  }

  void
  SolidModel::set_prescribed_values(const double t, FieldVector &u) const
  {
    for (const auto &m : motions)
      {
        m.value->set_time(t);
        const double A = m.amplitude->value(t);
        for (unsigned int k = 0; k < m.dofs.size(); ++k)
          u(m.dofs[k]) = A * m.value->value(m.points[k], m.components[k]);
      }
  }

  void
  SolidModel::zero_prescribed_entries(FieldVector &r) const
  {
    for (const unsigned int k : prescribed_owned)
      r.local_element(k) = 0.0;
  }

  bool
  SolidModel::is_prescribed(const unsigned int i) const
  {
    return prescribed[partitioner->global_to_local(i)];
  }

  void
  SolidModel::mass_vmult(FieldVector &out, const FieldVector &in) const
  {
    mass_matrix.vmult(out, in);
  }

  void
  SolidModel::evaluate(const double               t,
                       const FieldVector         &u_owned,
                       const FieldVector         &v_owned,
                       SystemForces              &forces,
                       const TangentCoefficients *tangent)
  {
    const auto         start = std::chrono::steady_clock::now();
    const unsigned int n     = dofs.n_dofs();
    if (forces.internal.size() != n)
      forces.reinit(ghost_u);
    else
      for (FieldVector *f : {&forces.internal, &forces.damping, &forces.external})
        *f = 0.0;
    forces.strain_energy = 0.0;
    // The cells and couplings read ghost entries: ghosted copies of u and v.
    const FieldVector &u = ghosted(u_owned);
    if (v_owned.size() == n)
      {
        ghost_v.copy_locally_owned_data_from(v_owned);
        CommunicationClock::Scope exchange;
        ghost_v.update_ghost_values();
      }
    const FieldVector &v = v_owned.size() == n ? ghost_v : v_owned;
    if (tangent == nullptr && residual_forces)
      {
        const FieldVector &velocity = v.size() == n ? v : zero_velocity;
        forces.strain_energy =
            residual_forces->apply(u, velocity, forces.internal, forces.damping, no_bulk_viscosity);
        add_mass_damping(v_owned, forces);
        add_loads_and_couplings(t, u, forces, 0.0);
        assembly_seconds += seconds_since(start);
        return;
      }

    // A linear model's tangent depends on the coefficients only: keep its factorization.
    const bool reuse = tangent != nullptr && has_constant_tangent() && face_moments.empty() &&
                       drivers.empty() && tangent_assembled &&
                       tangent->mass == factorized_coefficients.mass &&
                       tangent->damping == factorized_coefficients.damping &&
                       tangent->stiffness == factorized_coefficients.stiffness;
    const bool   assemble_matrix = tangent != nullptr && !reuse;
    const double c_material =
        assemble_matrix ? tangent->stiffness + tangent->damping * damping.stiffness_coefficient
                        : 0.0;
    const double c_geometric  = assemble_matrix ? tangent->stiffness : 0.0;
    const bool   stiffness_on = c_material != 0.0 || c_geometric != 0.0;
    if (assemble_matrix)
      tangent_matrix = 0.0;

    const bool current = kinematics->uses_current_configuration();
    std::unique_ptr<MappingQEulerian<3, FieldVector>> eulerian;
    if (current)
      {
        current_displacement = u;
        current_displacement.update_ghost_values();
        eulerian = std::make_unique<MappingQEulerian<3, FieldVector>>(
            fe.degree, dofs, current_displacement);
      }
    const Mapping<3> &cell_mapping = current ? static_cast<const Mapping<3> &>(*eulerian) : mapping;
    const unsigned int        n_local     = fe.n_dofs_per_cell();
    const unsigned int        n_q         = quadrature.size();
    const double              beta_R      = damping.stiffness_coefficient;
    const bool                with_matrix = assemble_matrix && stiffness_on;
    std::vector<unsigned int> component(n_local);
    for (unsigned int i = 0; i < n_local; ++i)
      component[i] = fe.system_to_component_index(i).first;
    // The tangent is formed node by node: node a's DoF of component c is node_dof[3 a + c].
    const unsigned int        n_nodes = n_local / 3;
    std::vector<unsigned int> node_dof(n_local), node_of(n_local);
    for (unsigned int i = 0; i < n_local; ++i)
      {
        node_of[i]                              = fe.system_to_component_index(i).second;
        node_dof[3 * node_of[i] + component[i]] = i;
      }

    // Cells are processed in parallel (WorkStream); each thread has its own scratch, and the
    // copier adds the cell contributions to the global objects one cell at a time.
    struct Scratch
    {
      Scratch(const Mapping<3> &m, const FiniteElement<3> &fe, const Quadrature<3> &q)
          : fe_values(m, fe, q, update_gradients | update_JxW_values)
          , local_u(fe.n_dofs_per_cell())
          , local_v(fe.n_dofs_per_cell())
          , grad(fe.n_dofs_per_cell())
          , node_grad(fe.n_dofs_per_cell() / 3)
          , stress_grad(fe.n_dofs_per_cell() / 3)
          , h(fe.n_dofs_per_cell() / 3 * 27)
          , node_matrix(fe.n_dofs_per_cell() / 3 * fe.n_dofs_per_cell() / 3 * 9)
      {
      }
      Scratch(const Scratch &other)
          : Scratch(other.fe_values.get_mapping(),
                    other.fe_values.get_fe(),
                    other.fe_values.get_quadrature())
      {
      }
      FEValues<3>               fe_values;
      Vector<double>            local_u, local_v;
      std::vector<Tensor<1, 3>> grad;
      std::vector<Tensor<1, 3>> node_grad, stress_grad; ///< g_a and S g_a, per node
      std::vector<double>       h;                      ///< g_a . A^{ce}, per node
      std::vector<double>       node_matrix;            ///< K_ab[c][e], b >= a
    };
    struct Copy
    {
      std::vector<types::global_dof_index> indices;
      Vector<double>                       internal, damping;
      FullMatrix<double>                   matrix;
      double                               energy = 0.0;
    };
    std::mutex  failure_mutex;
    std::string failure;

    // The tangent of one quadrature point, node by node (theory Eq. 11): with
    // B_(a,c) = sym(F_c x g_a), F_c the c-th row of the strain map,
    //   K_(a,c)(b,e) = c_mat g_a . A^ce g_b + c_geo delta_ce g_a . S g_b,
    //   A^ce_JL = F_cI C_IJKL F_eK,
    // which is the DoF-by-DoF B_i : C : B_j at a third of the operations.
    const auto add_node_tangent = [&](const KernelResponse &r, const double JxW, auto &scratch) {
      double C[3][3][3][3], CF[3][3][3][3], A[3][3][3][3];
      for (unsigned int I = 0; I < 3; ++I)
        for (unsigned int J = 0; J < 3; ++J)
          for (unsigned int K = 0; K < 3; ++K)
            for (unsigned int L = 0; L < 3; ++L)
              C[I][J][K][L] = r.tangent[I][J][K][L];
      const Tensor<2, 3> &F = r.strain_map;
      for (unsigned int c = 0; c < 3; ++c)
        for (unsigned int J = 0; J < 3; ++J)
          for (unsigned int K = 0; K < 3; ++K)
            for (unsigned int L = 0; L < 3; ++L)
              CF[c][J][K][L] =
                  F[c][0] * C[0][J][K][L] + F[c][1] * C[1][J][K][L] + F[c][2] * C[2][J][K][L];
      for (unsigned int c = 0; c < 3; ++c)
        for (unsigned int e = 0; e < 3; ++e)
          for (unsigned int J = 0; J < 3; ++J)
            for (unsigned int L = 0; L < 3; ++L)
              A[c][e][J][L] =
                  CF[c][J][0][L] * F[e][0] + CF[c][J][1][L] * F[e][1] + CF[c][J][2][L] * F[e][2];
      const double w_material = c_material * JxW, w_geometric = c_geometric * JxW;
      for (unsigned int a = 0; a < n_nodes; ++a)
        {
          const Tensor<1, 3> &g = scratch.node_grad[a];
          double             *h = &scratch.h[27 * a];
          for (unsigned int c = 0; c < 3; ++c)
            for (unsigned int e = 0; e < 3; ++e)
              for (unsigned int L = 0; L < 3; ++L)
                h[9 * c + 3 * e + L] = w_material * (g[0] * A[c][e][0][L] + g[1] * A[c][e][1][L] +
                                                     g[2] * A[c][e][2][L]);
          scratch.stress_grad[a] = w_geometric * (r.geometric_stress * g);
        }
      for (unsigned int a = 0; a < n_nodes; ++a)
        {
          const double       *h  = &scratch.h[27 * a];
          const Tensor<1, 3> &sg = scratch.stress_grad[a];
          for (unsigned int b = a; b < n_nodes; ++b)
            {
              const Tensor<1, 3> &g   = scratch.node_grad[b];
              double             *k   = &scratch.node_matrix[(a * n_nodes + b) * 9];
              const double        geo = sg[0] * g[0] + sg[1] * g[1] + sg[2] * g[2];
              for (unsigned int ce = 0; ce < 9; ++ce)
                k[ce] += h[3 * ce] * g[0] + h[3 * ce + 1] * g[1] + h[3 * ce + 2] * g[2];
              k[0] += geo;
              k[4] += geo;
              k[8] += geo;
            }
        }
    };

    const auto worker = [&](const OwnedCell &cell, Scratch &scratch, Copy &copy) {
      copy.indices.resize(n_local);
      copy.internal.reinit(n_local);
      copy.damping.reinit(n_local);
      if (with_matrix)
        copy.matrix.reinit(n_local, n_local);
      copy.energy = 0.0;
      if (with_matrix)
        std::fill(scratch.node_matrix.begin(), scratch.node_matrix.end(), 0.0);
      try
        {
          auto &fe_values = scratch.fe_values;
          auto &grad      = scratch.grad;
          fe_values.reinit(cell);
          cell->get_dof_indices(copy.indices);
          for (unsigned int i = 0; i < n_local; ++i)
            {
              scratch.local_u[i] = u(copy.indices[i]);
              scratch.local_v[i] = v.size() ? v(copy.indices[i]) : 0.0;
            }
          const Material &mat = material(cell->material_id());
          for (unsigned int q = 0; q < n_q; ++q)
            {
              Tensor<2, 3> grad_u, grad_v;
              for (unsigned int i = 0; i < n_local; ++i)
                {
                  grad[i] = fe_values.shape_grad(i, q);
                  if (with_matrix && component[i] == 0)
                    scratch.node_grad[node_of[i]] = grad[i];
                  for (unsigned int d = 0; d < 3; ++d)
                    {
                      grad_u[component[i]][d] += scratch.local_u[i] * grad[i][d];
                      grad_v[component[i]][d] += scratch.local_v[i] * grad[i][d];
                    }
                }
              const KernelResponse r =
                  kinematics->evaluate(mat, grad_u, grad_v, beta_R, with_matrix);
              const double JxW = fe_values.JxW(q);
              copy.energy += r.energy_density * JxW;
              for (unsigned int i = 0; i < n_local; ++i)
                {
                  const unsigned int c = component[i];
                  double             f = 0.0, fd = 0.0;
                  for (unsigned int d = 0; d < 3; ++d)
                    {
                      f += r.stress[c][d] * grad[i][d];
                      fd += r.viscous_stress[c][d] * grad[i][d];
                    }
                  copy.internal[i] += f * JxW;
                  copy.damping[i] += fd * JxW;
                }
              if (!with_matrix)
                continue;
              add_node_tangent(r, JxW, scratch);
            }
          if (with_matrix)
            for (unsigned int a = 0; a < n_nodes; ++a)
              for (unsigned int b = a; b < n_nodes; ++b)
                {
                  const double *k = &scratch.node_matrix[(a * n_nodes + b) * 9];
                  for (unsigned int c = 0; c < 3; ++c)
                    for (unsigned int e = 0; e < 3; ++e)
                      {
                        const unsigned int i = node_dof[3 * a + c], j = node_dof[3 * b + e];
                        copy.matrix(i, j) = k[3 * c + e];
                        copy.matrix(j, i) = k[3 * c + e];
                      }
                }
        }
      catch (const SolverError &e)
        {
          // Reported after the loop: exceptions must not cross the thread pool.
          std::lock_guard<std::mutex> lock(failure_mutex);
          failure = e.what();
          copy.indices.clear();
        }
    };
    const auto copier = [&](const Copy &copy) {
      if (copy.indices.empty())
        return;
      forces.strain_energy += copy.energy;
      for (unsigned int i = 0; i < n_local; ++i)
        {
          forces.internal(copy.indices[i]) += copy.internal[i];
          forces.damping(copy.indices[i]) += copy.damping[i];
        }
      if (with_matrix)
        tangent_matrix.add(copy.indices, copy.matrix);
    };
    WorkStream::run(owned_begin(dofs),
                    owned_end(dofs),
                    worker,
                    copier,
                    Scratch(cell_mapping, fe, quadrature),
                    Copy());
    {
      CommunicationClock::Scope exchange;
      // Every rank stops alike when an element inverts on any of them.
      if (is_distributed(mpi_communicator))
        for (const auto &f : Utilities::MPI::all_gather(mpi_communicator, failure))
          if (failure.empty())
            failure = f;
      if (!failure.empty())
        throw SolverError(failure);
      forces.internal.compress(VectorOperation::add);
      forces.damping.compress(VectorOperation::add);
      forces.strain_energy = Utilities::MPI::sum(forces.strain_energy, mpi_communicator);
    }

    add_mass_damping(v_owned, forces);
    add_loads_and_couplings(
        t, u, forces, assemble_matrix && tangent->couplings ? c_geometric : 0.0);

    if (assemble_matrix)
      {
        // The cells' entries of rows other ranks own travel to them here.
        {
          CommunicationClock::Scope exchange;
          tangent_matrix.compress(VectorOperation::add);
        }
        const double c_mass = tangent->mass + tangent->damping * damping.mass_coefficient;
        if (c_mass != 0.0)
          tangent_matrix.add(c_mass, mass_matrix);
        // The matrix that is factorized: prescribed rows and columns replaced by the identity
        // (scaled like the diagonal), so the free DoFs see a symmetric system. Each rank
        // edits its own rows, in place in Trilinos' storage.
        constrained_matrix.copy_from(tangent_matrix);
        double diagonal_scale = 0.0;
        for (const auto i : owned_dofs)
          diagonal_scale = std::max(diagonal_scale, std::abs(tangent_matrix.diag_element(i)));
        diagonal_scale = Utilities::MPI::max(diagonal_scale, mpi_communicator);
        auto &epetra   = const_cast<Epetra_CrsMatrix &>(constrained_matrix.trilinos_matrix());
        const Epetra_Map &columns = epetra.ColMap();
        for (int row = 0; row < epetra.NumMyRows(); ++row)
          {
            const auto i = static_cast<types::global_dof_index>(epetra.GRID(row));
            int        length;
            double    *values;
            int       *indices;
            epetra.ExtractMyRowView(row, length, values, indices);
            const bool row_prescribed = prescribed[partitioner->global_to_local(i)];
            for (int k = 0; k < length; ++k)
              {
                const auto j = static_cast<types::global_dof_index>(columns.GID(indices[k]));
                if (row_prescribed || prescribed[partitioner->global_to_local(j)])
                  values[k] = (j == i) ? diagonal_scale : 0.0;
              }
          }
        // Factorized on the first solve: the last Newton evaluation of a step needs none.
        tangent_factorized      = false;
        tangent_assembled       = true;
        factorized_coefficients = *tangent;
      }
    assembly_seconds += seconds_since(start);
  }

  void
  SolidModel::add_mass_damping(const FieldVector &v, SystemForces &forces) const
  {
    // Mass-proportional damping alpha_R M v (consistent mass).
    if (damping.mass_coefficient == 0.0 || v.size() != dofs.n_dofs())
      return;
    FieldVector Mv(partitioner);
    mass_matrix.vmult(Mv, v);
    forces.damping.add(damping.mass_coefficient, Mv);
  }

  void
  SolidModel::add_loads_and_couplings(const double       t,
                                      const FieldVector &u,
                                      SystemForces      &forces,
                                      const double       tangent_factor)
  {
    for (const auto &load : loads)
      forces.external.add(load.amplitude->value(t), load.unit_vector);
    forces.joint_energy = 0.0;
    for (const auto &joint : joints)
      {
        joint->add_force(u, forces.internal);
        forces.joint_energy += joint->energy(u);
        if (tangent_factor != 0.0)
          joint->add_tangent(u, tangent_factor, tangent_matrix);
      }
    for (const auto &moment : face_moments)
      {
        moment->add_force(t, u, forces.external);
        if (tangent_factor != 0.0)
          moment->add_tangent(t, u, tangent_factor, tangent_matrix);
      }
    for (const auto &driver : drivers)
      {
        driver->add_force(t, u, forces.external);
        if (tangent_factor != 0.0)
          driver->add_tangent(t, u, tangent_factor, tangent_matrix);
      }
  }

  std::vector<bool>
  SolidModel::dofs_outside(const material_id body) const
  {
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

  bool
  SolidModel::has_nitsche_joints() const
  {
    return std::any_of(joints.begin(), joints.end(), [](const auto &j) { return j->is_nitsche(); });
  }

  void
  SolidModel::setup_residual_sweep()
  {
    residual_forces =
        std::make_unique<InternalForceOperator>(mapping,
                                                dofs,
                                                fe.degree,
                                                formulation,
                                                materials,
                                                damping.stiffness_coefficient,
                                                InternalForceOperator::BulkViscosity{0.0, 0.0});
    zero_velocity.reinit(partitioner);
  }

  void
  SolidModel::setup_explicit(const InternalForceOperator::BulkViscosity &bulk_viscosity)
  {
    for (const auto &joint : joints)
      check_input(!joint->is_nitsche(),
                  "Joint " + joint->name() +
                      "/Enforcement: Nitsche is for the implicit schemes (its multiplier comes "
                      "from the face stress, not from a stable penalty); with Central "
                      "difference use Enforcement = Penalty");
    explicit_forces = std::make_unique<InternalForceOperator>(mapping,
                                                              dofs,
                                                              fe.degree,
                                                              formulation,
                                                              materials,
                                                              damping.stiffness_coefficient,
                                                              bulk_viscosity);

    // Each element's own omega_e^2: the largest eigenvalue of M_e^-1/2 K_e M_e^-1/2 with its
    // lumped mass and small-strain stiffness at the reference configuration. Rigid motions
    // leave it unchanged; what the deformation adds is in the global estimate.
    FEValues<3>        fe_values(mapping, fe, quadrature, update_gradients | update_JxW_values);
    const unsigned int n_local = fe.n_dofs_per_cell();
    LAPACKFullMatrix<double>           scaled(n_local, n_local);
    std::vector<SymmetricTensor<2, 3>> B(n_local);
    cell_frequency_squared.assign(triangulation.n_active_cells(), 0.0);
    for (const auto &cell : owned_cells(dofs))
      {
        fe_values.reinit(cell);
        const SymmetricTensor<4, 3> C = material(cell->material_id()).linear_elasticity_tensor();
        FullMatrix<double>          K(n_local, n_local);
        for (unsigned int q = 0; q < quadrature.size(); ++q)
          {
            for (unsigned int i = 0; i < n_local; ++i)
              {
                Tensor<2, 3> G;
                G[fe.system_to_component_index(i).first] = fe_values.shape_grad(i, q);
                B[i]                                     = symmetrize(G);
              }
            for (unsigned int i = 0; i < n_local; ++i)
              {
                const SymmetricTensor<2, 3> CB = C * B[i];
                for (unsigned int j = 0; j < n_local; ++j)
                  K(i, j) += (CB * B[j]) * fe_values.JxW(q);
              }
          }
        const dealii::Vector<double> &m = cell_lumped[cell->active_cell_index()];
        for (unsigned int i = 0; i < n_local; ++i)
          for (unsigned int j = 0; j < n_local; ++j)
            scaled(i, j) = K(i, j) / std::sqrt(m[i] * m[j]);
        dealii::Vector<double> eigenvalues;
        FullMatrix<double>     eigenvectors;
        scaled.compute_eigenvalues_symmetric(
            -1.0, std::numeric_limits<double>::max(), 0.0, eigenvalues, eigenvectors);
        cell_frequency_squared[cell->active_cell_index()] =
            *std::max_element(eigenvalues.begin(), eigenvalues.end());
      }
  }

  double
  SolidModel::scale_mass_to_increment(const double target_increment)
  {
    Assert(explicit_forces, ExcMessage("setup_explicit() first"));
    double added = 0.0;
    for (const auto &cell : owned_cells(dofs))
      {
        const unsigned int k      = cell->active_cell_index();
        const double       dt_e   = 2.0 / std::sqrt(cell_frequency_squared[k]);
        cell_mass_scale[k]        = std::max(1.0, std::pow(target_increment / dt_e, 2));
        const double element_mass = cell_lumped[k].l1_norm() / 3.0;
        added += (cell_mass_scale[k] - 1.0) * element_mass;
      }
    assemble_lumped_mass();
    return Utilities::MPI::sum(added, mpi_communicator);
  }

  double
  SolidModel::largest_eigenvalue(
      const std::function<void(FieldVector &, const FieldVector &)> &A) const
  {
    const unsigned int lanczos_steps = 40;
    // The operator D^-1/2 A D^-1/2 over the free DoFs: similar to M_L^-1 A, and symmetric.
    struct ScaledOperator
    {
      const std::function<void(FieldVector &, const FieldVector &)> &A;
      FieldVector                                                    inverse_sqrt_mass;
      mutable FieldVector                                            scaled;
      void
      vmult(FieldVector &dst, const FieldVector &src) const
      {
        scaled = src;
        scaled.scale(inverse_sqrt_mass);
        A(dst, scaled);
        dst.scale(inverse_sqrt_mass);
      }
    };
    ScaledOperator op{A, FieldVector(partitioner), FieldVector(partitioner)};
    FieldVector    start(partitioner);
    const auto     first = partitioner->local_range().first;
    for (unsigned int k = 0; k < partitioner->locally_owned_size(); ++k)
      if (!prescribed[k])
        {
          op.inverse_sqrt_mass.local_element(k) = 1.0 / std::sqrt(lumped.local_element(k));
          // A fixed pseudo-random start, so runs repeat exactly (by the global DoF index).
          const double i         = static_cast<double>(first + k);
          start.local_element(k) = 1.0 + 0.5 * std::sin(12.9898 * i + 78.233);
        }
    GrowingVectorMemory<FieldVector> memory;
    std::vector<double>              ritz_values;
    const double                     bound = Utilities::LinearAlgebra::lanczos_largest_eigenvalue(
        op, start, lanczos_steps, memory, &ritz_values);
    // The largest Ritz value: it converges from below, to 1e-6 in 40 steps on these models
    // (tests/unit/explicit_operator.cc), while the bound above it is 10-25 % loose. The
    // safety factor covers the gap.
    (void)bound;
    return ritz_values.back();
  }

  FrequencyEstimate
  SolidModel::estimate_frequencies(const double t, const FieldVector &u_owned, const bool global)
  {
    Assert(explicit_forces, ExcMessage("setup_explicit() first"));
    FrequencyEstimate estimate;
    const auto        matrix = [this](FieldVector &dst, const FieldVector &src) {
      tangent_matrix.vmult(dst, src);
    };
    for (unsigned int k = 0; k < cell_frequency_squared.size(); ++k)
      estimate.element = std::max(estimate.element, cell_frequency_squared[k] / cell_mass_scale[k]);
    estimate.element     = Utilities::MPI::max(estimate.element, mpi_communicator);
    const FieldVector &u = ghosted(u_owned);
    if (!joints.empty() || !drivers.empty())
      {
        // The couplings on their own: their penalty Hessians against the lumped mass.
        tangent_matrix = 0.0;
        for (const auto &joint : joints)
          joint->add_tangent(u, 1.0, tangent_matrix);
        for (const auto &driver : drivers)
          driver->add_tangent(t, u, 1.0, tangent_matrix);
        tangent_matrix.compress(VectorOperation::add);
        estimate.couplings = largest_eigenvalue(matrix);
        estimate.element   = std::max(estimate.element, estimate.couplings);
      }
    if (global)
      {
        // The whole linearized operator at u: elements (with the geometric stiffness of the
        // current stress) and couplings together.
        SystemForces        scratch;
        TangentCoefficients stiffness_only{0.0, 0.0, 1.0};
        evaluate(t, u_owned, FieldVector(), scratch, &stiffness_only);
        estimate.global = largest_eigenvalue(matrix);
      }
    if (explicit_forces->has_damping() || damping.mass_coefficient != 0.0)
      {
        // The damping operator C(u) v: Rayleigh plus the linear bulk viscosity, whose
        // highest mode sets xi (with Q2's 27 points it damps more than b1 alone).
        const auto damping_operator = [&](FieldVector &dst, const FieldVector &src) {
          explicit_forces->apply_linear_damping(u_owned, src, dst);
          for (unsigned int k = 0; k < src.locally_owned_size(); ++k)
            dst.local_element(k) +=
                damping.mass_coefficient * lumped.local_element(k) * src.local_element(k);
        };
        estimate.damping = largest_eigenvalue(damping_operator);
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
    if (forces.external.size() != dofs.n_dofs())
      forces.external.reinit(partitioner);
    else
      forces.external = 0.0;
    forces.strain_energy =
        explicit_forces->apply(u, v, forces.internal, forces.damping, forces.bulk_viscosity);
    if (damping.mass_coefficient != 0.0)
      for (unsigned int k = 0; k < v.locally_owned_size(); ++k)
        forces.damping.local_element(k) +=
            damping.mass_coefficient * lumped.local_element(k) * v.local_element(k);
    add_loads_and_couplings(t, ghosted(u), forces, 0.0);
    assembly_seconds += seconds_since(start);
  }

  void
  SolidModel::solve_tangent(FieldVector &x, const FieldVector &b)
  {
    Assert(tangent_assembled, ExcMessage("solve_tangent() before a tangent was assembled"));
    const auto start = std::chrono::steady_clock::now();
    if (!tangent_factorized)
      {
        solver.factorize(constrained_matrix);
        tangent_factorized = true;
      }
    // Lift the prescribed correction: b_free - A_free,prescribed x_prescribed.
    FieldVector lifted(b), x_prescribed(partitioner);
    for (const unsigned int k : prescribed_owned)
      x_prescribed.local_element(k) = x.local_element(k);
    if (x_prescribed.linfty_norm() > 0.0)
      {
        FieldVector coupling(partitioner);
        tangent_matrix.vmult(coupling, x_prescribed);
        lifted -= coupling;
      }
    zero_prescribed_entries(lifted);
    solver.solve(x, lifted);
    for (const unsigned int k : prescribed_owned)
      x.local_element(k) = x_prescribed.local_element(k);
    solver_seconds += seconds_since(start);
  }
} // namespace flexmbd
