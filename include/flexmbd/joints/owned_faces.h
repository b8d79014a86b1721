#pragma once

#include <deal.II/dofs/dof_handler.h>

#include <utility>
#include <vector>

namespace flexmbd
{
  /**
   * The faces of this rank's cells that lie on the boundary part @p face, as (cell, face
   * number) pairs in the order of the cells: the integration domain of every face functional
   * (attachments, stress resultants).
   */
  inline std::vector<std::pair<dealii::DoFHandler<3>::active_cell_iterator, unsigned int>>
  owned_faces_on(const dealii::DoFHandler<3> &dofs, const dealii::types::boundary_id face)
  {
    std::vector<std::pair<dealii::DoFHandler<3>::active_cell_iterator, unsigned int>> faces;
    for (const auto &cell : dofs.active_cell_iterators())
      if (cell->is_locally_owned())
        for (const unsigned int f : cell->face_indices())
          if (cell->face(f)->at_boundary() && cell->face(f)->boundary_id() == face)
            faces.emplace_back(cell, f);
    return faces;
  }
} // namespace flexmbd
