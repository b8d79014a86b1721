#include <deal.II/dofs/dof_renumbering.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/lac/sparsity_tools.h>

#include <flexmbd/base/input_error.h>
#include <flexmbd/body/dof_layout.h>
#include <flexmbd/body/owned_cells.h>

#include <map>
#include <set>

namespace flexmbd
{
  using namespace dealii;

  DofLayout::DofLayout(const Triangulation<3> &triangulation,
                       const FiniteElement<3> &fe,
                       const Mapping<3>       &mapping)
      : fe(fe)
      , mapping(mapping)
      , dofs(triangulation)
      , mpi_communicator(triangulation.get_communicator())
  {
  }

  void
  DofLayout::add_prescribed_motion(const types::boundary_id             face,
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
  DofLayout::distribute()
  {
    dofs.distribute_dofs(fe);
    DoFRenumbering::Cuthill_McKee(dofs);
    owned = dofs.locally_owned_dofs();
    DoFTools::extract_locally_relevant_dofs(dofs, relevant);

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
                    if (m.mask[c] && owned.is_element(local[i]) && taken.insert(local[i]).second)
                      {
                        m.dofs.push_back(local[i]);
                        m.components.push_back(c);
                        m.points.push_back(support_points.at(local[i]));
                      }
                  }
              }
        check_input(Utilities::MPI::max(found_face ? 1 : 0, mpi_communicator) > 0,
                    "a boundary condition names face tag " + std::to_string(m.face) +
                        " that has no faces on the mesh boundary");
      }
    build_partitioner();
  }

  void
  DofLayout::owned_support_points(std::vector<Point<3>>     &location,
                                  std::vector<unsigned int> &component) const
  {
    std::map<types::global_dof_index, Point<3>> support_points;
    DoFTools::map_dofs_to_support_points(mapping, dofs, support_points);
    location.assign(owned.n_elements(), Point<3>());
    component.assign(owned.n_elements(), 0);
    std::vector<types::global_dof_index> cell_dofs(fe.n_dofs_per_cell());
    for (const auto &cell : owned_cells(dofs))
      {
        cell->get_dof_indices(cell_dofs);
        for (unsigned int i = 0; i < cell_dofs.size(); ++i)
          if (owned.is_element(cell_dofs[i]))
            {
              const auto k = owned.index_within_set(cell_dofs[i]);
              component[k] = fe.system_to_component_index(i).first;
              location[k]  = support_points.at(cell_dofs[i]);
            }
      }
  }

  void
  DofLayout::add_coupled_block(const std::vector<unsigned int> &coupled)
  {
    coupled_dofs.push_back(coupled);
    build_partitioner();
  }

  void
  DofLayout::build_partitioner()
  {
    IndexSet ghosts = relevant;
    for (const auto &block : coupled_dofs)
      for (const unsigned int i : block)
        ghosts.add_index(i);
    field_partitioner =
        std::make_shared<Utilities::MPI::Partitioner>(owned, ghosts, mpi_communicator);

    // The prescribed flags of the owned DoFs, carried to every rank that reads them.
    FieldVector flags(field_partitioner);
    for (const auto &m : motions)
      for (const auto i : m.dofs)
        flags(i) = 1.0;
    flags.update_ghost_values();
    const unsigned int n_local =
        field_partitioner->locally_owned_size() + field_partitioner->n_ghost_indices();
    prescribed.assign(n_local, false);
    owned_prescribed.clear();
    for (unsigned int k = 0; k < n_local; ++k)
      if (flags.local_element(k) != 0.0)
        {
          prescribed[k] = true;
          if (k < field_partitioner->locally_owned_size())
            owned_prescribed.push_back(k);
        }
  }

  DynamicSparsityPattern
  DofLayout::sparsity_pattern() const
  {
    DynamicSparsityPattern dsp(relevant);
    DoFTools::make_sparsity_pattern(dofs, dsp);
    for (const auto &block : coupled_dofs)
      for (const unsigned int i : block)
        if (owned.is_element(i))
          for (const unsigned int j : block)
            dsp.add(i, j);
    SparsityTools::distribute_sparsity_pattern(dsp, owned, mpi_communicator, relevant);
    return dsp;
  }

  DynamicSparsityPattern
  DofLayout::component_sparsity_pattern() const
  {
    const unsigned int           n_components = dofs.get_fe().n_components();
    Table<2, DoFTools::Coupling> same_component(n_components, n_components);
    for (unsigned int a = 0; a < n_components; ++a)
      for (unsigned int b = 0; b < n_components; ++b)
        same_component(a, b) = a == b ? DoFTools::always : DoFTools::none;
    DynamicSparsityPattern dsp(relevant);
    DoFTools::make_sparsity_pattern(dofs, same_component, dsp);
    SparsityTools::distribute_sparsity_pattern(dsp, owned, mpi_communicator, relevant);
    return dsp;
  }

  void
  DofLayout::set_prescribed_values(const double t, FieldVector &u) const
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
  DofLayout::zero_prescribed_entries(FieldVector &r) const
  {
    for (const unsigned int k : owned_prescribed)
      r.local_element(k) = 0.0;
  }
} // namespace flexmbd
