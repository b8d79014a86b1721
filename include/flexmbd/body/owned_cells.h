#pragma once

#include <deal.II/base/iterator_range.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/grid/filtered_iterator.h>

namespace flexmbd
{
  /** An iterator over the cells this rank assembles (all of them on a serial mesh). */
  using OwnedCell = dealii::FilteredIterator<dealii::DoFHandler<3>::active_cell_iterator>;

  /** The first of this rank's cells of @p dofs. */
  inline OwnedCell
  owned_begin(const dealii::DoFHandler<3> &dofs)
  {
    return OwnedCell(dealii::IteratorFilters::LocallyOwnedCell(), dofs.begin_active());
  }

  /** The end of this rank's cells of @p dofs. */
  inline OwnedCell
  owned_end(const dealii::DoFHandler<3> &dofs)
  {
    return OwnedCell(dealii::IteratorFilters::LocallyOwnedCell(), dofs.end());
  }

  /** This rank's cells of @p dofs, for a range-based loop. */
  inline dealii::IteratorRange<OwnedCell>
  owned_cells(const dealii::DoFHandler<3> &dofs)
  {
    return {owned_begin(dofs), owned_end(dofs)};
  }
} // namespace flexmbd
