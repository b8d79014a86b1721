#include <deal.II/fe/fe_values.h>
#include <deal.II/lac/full_matrix.h>

#include <flexmbd/body/owned_cells.h>
#include <flexmbd/body/solid_mass.h>

#include <algorithm>
#include <cmath>

namespace flexmbd
{
  using namespace dealii;

  SolidMass::SolidMass(const DofLayout                                      &layout,
                       const FiniteElement<3>                               &fe,
                       const Mapping<3>                                     &mapping,
                       const Quadrature<3>                                  &quadrature,
                       const std::map<types::material_id, const Material *> &materials)
      : layout(layout)
      , fe(fe)
      , mapping(mapping)
      , quadrature(quadrature)
      , materials(materials)
  {
  }

  void
  SolidMass::assemble(const DynamicSparsityPattern &sparsity,
                      const DynamicSparsityPattern &component_sparsity)
  {
    const DoFHandler<3> &dofs = layout.dof_handler();
    mass_matrix.reinit(layout.owned_dofs(), layout.owned_dofs(), sparsity, layout.communicator());
    component_mass.reinit(
        layout.owned_dofs(), layout.owned_dofs(), component_sparsity, layout.communicator());
    serial_copy.reset();
    FEValues<3>        fe_values(mapping, fe, quadrature, update_values | update_JxW_values);
    const unsigned int n_local = fe.n_dofs_per_cell();
    FullMatrix<double> cell_mass(n_local, n_local);
    std::vector<types::global_dof_index> indices(n_local);
    const unsigned int                   n_cells = dofs.get_triangulation().n_active_cells();
    lumped_of_cell.resize(n_cells);
    cell_mass_scale.resize(n_cells, 1.0);
    for (const auto &cell : owned_cells(dofs))
      {
        fe_values.reinit(cell);
        cell_mass        = 0.0;
        const double rho = materials.at(cell->material_id())->density();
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
        component_mass.add(indices, cell_mass);

        // HRZ lumping (theory Eq. 25): the diagonal, scaled per component so that each
        // component carries the element's mass. Positive for Q2 (for an affine Q2 cell it
        // equals nodal Gauss-Lobatto quadrature), exact in total.
        dealii::Vector<double> &diagonal = lumped_of_cell[cell->active_cell_index()];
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
    component_mass.compress(VectorOperation::add);
    assemble_lumped();
  }

  void
  SolidMass::assemble_lumped()
  {
    const DoFHandler<3> &dofs = layout.dof_handler();
    lumped_mass.reinit(layout.partitioner());
    std::vector<types::global_dof_index> indices(fe.n_dofs_per_cell());
    for (const auto &cell : owned_cells(dofs))
      {
        const unsigned int k = cell->active_cell_index();
        cell->get_dof_indices(indices);
        for (unsigned int i = 0; i < indices.size(); ++i)
          lumped_mass(indices[i]) += cell_mass_scale[k] * lumped_of_cell[k][i];
      }
    lumped_mass.compress(VectorOperation::add);
  }

  double
  SolidMass::scale_to_increment(const std::vector<double> &cell_frequency_squared,
                                const double               target_increment)
  {
    double added = 0.0;
    for (const auto &cell : owned_cells(layout.dof_handler()))
      {
        const unsigned int k      = cell->active_cell_index();
        const double       dt_e   = 2.0 / std::sqrt(cell_frequency_squared[k]);
        cell_mass_scale[k]        = std::max(1.0, std::pow(target_increment / dt_e, 2));
        const double element_mass = lumped_of_cell[k].l1_norm() / 3.0;
        added += (cell_mass_scale[k] - 1.0) * element_mass;
      }
    assemble_lumped();
    return Utilities::MPI::sum(added, layout.communicator());
  }

  double
  SolidMass::mass_of(const types::material_id body) const
  {
    FieldVector                          ones(layout.partitioner()), Mones(layout.partitioner());
    std::vector<types::global_dof_index> indices(fe.n_dofs_per_cell());
    for (const auto &cell : owned_cells(layout.dof_handler()))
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

  const SparseMatrix<double> &
  SolidMass::serial() const
  {
    if (!serial_copy)
      serial_copy = std::make_unique<SerialMatrix>(mass_matrix);
    return serial_copy->matrix();
  }
} // namespace flexmbd
