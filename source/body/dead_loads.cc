#include <deal.II/fe/fe_values.h>

#include <flexmbd/base/input_error.h>
#include <flexmbd/body/dead_loads.h>
#include <flexmbd/body/owned_cells.h>

namespace flexmbd
{
  using namespace dealii;

  void
  DeadLoads::add_traction(const types::boundary_id         face,
                          const Tensor<1, 3>              &traction,
                          std::shared_ptr<const Amplitude> amplitude)
  {
    pending.push_back({true, face, traction, std::move(amplitude)});
  }

  void
  DeadLoads::add_body_force(const types::material_id         body,
                            const Tensor<1, 3>              &force_per_volume,
                            std::shared_ptr<const Amplitude> amplitude)
  {
    pending.push_back({false, body, force_per_volume, std::move(amplitude)});
  }

  void
  DeadLoads::assemble(const DofLayout        &layout,
                      const FiniteElement<3> &fe,
                      const Mapping<3>       &mapping,
                      const Quadrature<3>    &quadrature,
                      const Quadrature<2>    &face_quadrature)
  {
    FEValues<3>        fe_values(mapping, fe, quadrature, update_values | update_JxW_values);
    FEFaceValues<3>    fe_face(mapping, fe, face_quadrature, update_values | update_JxW_values);
    const unsigned int n_local = fe.n_dofs_per_cell();
    std::vector<types::global_dof_index> indices(n_local);
    for (const auto &load : pending)
      {
        Assembled dead{FieldVector(layout.partitioner()), load.amplitude};
        bool      found = false;
        for (const auto &cell : owned_cells(layout.dof_handler()))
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
        check_input(Utilities::MPI::max(found ? 1 : 0, layout.communicator()) > 0,
                    std::string(load.is_traction ? "a traction names face tag "
                                                 : "a body force names volume tag ") +
                        std::to_string(load.id) + " that has no " +
                        (load.is_traction ? "boundary faces" : "cells"));
        loads.push_back(std::move(dead));
      }
    pending.clear();
  }

  void
  DeadLoads::add_to(const double t, FieldVector &external) const
  {
    for (const auto &load : loads)
      external.add(load.amplitude->value(t), load.unit_vector);
  }
} // namespace flexmbd
