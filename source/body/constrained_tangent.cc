#include <flexmbd/body/constrained_tangent.h>

#include <algorithm>
#include <cmath>
#include <functional>

#include <Epetra_CrsMatrix.h>
#include <Epetra_Map.h>
#include <Epetra_Vector.h>

namespace flexmbd
{
  using namespace dealii;

  ConstrainedTangent::ConstrainedTangent(const LinearSolver::Parameters &parameters)
      : solver(parameters)
  {
  }

  void
  ConstrainedTangent::reinit(const DofLayout &layout, const DynamicSparsityPattern &sparsity)
  {
    reinit(layout, sparsity, sparsity);
    own_pattern = false; // the same pattern: copied whole
  }

  void
  ConstrainedTangent::reinit(const DofLayout              &layout,
                             const DynamicSparsityPattern &sparsity,
                             const DynamicSparsityPattern &factorized_sparsity)
  {
    const IndexSet &owned = layout.owned_dofs();
    tangent_matrix.reinit(owned, owned, sparsity, layout.communicator());
    constrained_matrix.reinit(owned, owned, factorized_sparsity, layout.communicator());
    solver.choose(constrained_matrix);
    own_pattern = true;
    assembled   = false;
    factorized  = false;
  }

  bool
  ConstrainedTangent::holds(const TangentCoefficients &c) const
  {
    return assembled && c.mass == coefficients_assembled.mass &&
           c.damping == coefficients_assembled.damping &&
           c.stiffness == coefficients_assembled.stiffness;
  }

  void
  ConstrainedTangent::set_rigid_bodies(const RigidBodyKinematics *rigid)
  {
    rigid_bodies = rigid;
  }

  void
  ConstrainedTangent::set_substructures(const SubstructureKinematics *s)
  {
    substructures = s;
  }

  void
  ConstrainedTangent::constrain(const DofLayout                             &layout,
                                const TangentCoefficients                   &coefficients,
                                const std::vector<DenseBlock>               &blocks,
                                const std::vector<const Epetra_CrsMatrix *> &condensed_couplings)
  {
    // Each rank edits its own rows, in place in Trilinos' storage (or, into a pattern of the
    // copy's own, the entries it keeps).
    if (!own_pattern)
      constrained_matrix.copy_from(tangent_matrix);
    const auto &partitioner = *layout.partitioner();
    // With condensed bodies a column may be such a body's DoF of another rank, never
    // prescribed (SolidModel); without them every column is the rank's own or a ghost.
    const bool condensed_bodies = rigid_bodies || substructures;
    const auto prescribed       = [&](const types::global_dof_index j) {
      return (!condensed_bodies || partitioner.in_local_range(j) ||
              partitioner.is_ghost_entry(j)) &&
             layout.is_prescribed(j);
    };
    const auto follower = [&](const types::global_dof_index j) {
      return (rigid_bodies && rigid_bodies->is_follower(j)) ||
             (substructures && substructures->is_follower(j));
    };
    const auto rigid = [&](const types::global_dof_index j) {
      return (rigid_bodies && rigid_bodies->rigid_dofs().is_element(j)) ||
             (substructures && substructures->substructure_dofs().is_element(j));
    };
    double diagonal_scale = 0.0;
    for (const auto i : layout.owned_dofs())
      diagonal_scale = std::max(diagonal_scale, std::abs(tangent_matrix.diag_element(i)));
    diagonal_scale = Utilities::MPI::max(diagonal_scale, layout.communicator());
    // Where the cells and the mass put nothing (every body condensed, a static analysis),
    // the blocks' diagonal sets the held rows' scale.
    if (diagonal_scale == 0.0)
      {
        for (const auto &block : blocks)
          for (unsigned int r = 0; r < block.dofs.size(); ++r)
            diagonal_scale = std::max(diagonal_scale, std::abs(block.values(r, r)));
        diagonal_scale = Utilities::MPI::max(diagonal_scale, layout.communicator());
      }
    if (diagonal_scale == 0.0)
      diagonal_scale = 1.0;
    if (own_pattern)
      {
        constrained_matrix                              = 0.0;
        const Epetra_CrsMatrix              &source     = tangent_matrix.trilinos_matrix();
        const Epetra_Map                    &source_map = source.ColMap();
        std::vector<types::global_dof_index> kept_columns;
        std::vector<double>                  kept_values;
        for (int row = 0; row < source.NumMyRows(); ++row)
          {
            const auto i = static_cast<types::global_dof_index>(source.GRID(row));
            int        length;
            double    *values;
            int       *indices;
            source.ExtractMyRowView(row, length, values, indices);
            const bool row_held  = prescribed(i) || follower(i);
            const bool row_rigid = rigid(i);
            kept_columns.clear();
            kept_values.clear();
            for (int k = 0; k < length; ++k)
              {
                const auto j = static_cast<types::global_dof_index>(source_map.GID(indices[k]));
                if ((follower(i) || follower(j)) && j != i)
                  continue; // not in the copy's pattern (zero)
                kept_columns.push_back(j);
                kept_values.push_back((row_held || row_rigid || prescribed(j) || rigid(j))
                                          ? ((j == i && row_held) ? diagonal_scale : 0.0)
                                          : values[k]);
              }
            constrained_matrix.set(i, kept_columns.size(), kept_columns.data(), kept_values.data());
          }
        constrained_matrix.compress(VectorOperation::insert);
      }
    auto             &epetra = const_cast<Epetra_CrsMatrix &>(constrained_matrix.trilinos_matrix());
    const Epetra_Map &columns = epetra.ColMap();
    for (int row = 0; !own_pattern && row < epetra.NumMyRows(); ++row)
      {
        const auto i = static_cast<types::global_dof_index>(epetra.GRID(row));
        int        length;
        double    *values;
        int       *indices;
        epetra.ExtractMyRowView(row, length, values, indices);
        // Prescribed DoFs and a condensed body's followers: the identity. The DoFs that carry
        // a condensed body's coordinates: nothing here, their rows and columns are the blocks
        // added below.
        const bool row_held  = prescribed(i) || follower(i);
        const bool row_rigid = rigid(i);
        for (int k = 0; k < length; ++k)
          {
            const auto j = static_cast<types::global_dof_index>(columns.GID(indices[k]));
            if (row_held || row_rigid || prescribed(j) || rigid(j))
              values[k] = (j == i && row_held) ? diagonal_scale : 0.0;
          }
      }
    condensed_coupling_parts = condensed_couplings;
    if (condensed_bodies)
      add_condensed_bodies(blocks, condensed_couplings, prescribed, follower);
    // Factorized on the first solve: the last Newton evaluation of a step needs none.
    factorized             = false;
    assembled              = true;
    coefficients_assembled = coefficients;
  }

  void
  ConstrainedTangent::add_condensed_bodies(
      const std::vector<DenseBlock>                      &blocks,
      const std::vector<const Epetra_CrsMatrix *>        &couplings,
      const std::function<bool(types::global_dof_index)> &prescribed,
      const std::function<bool(types::global_dof_index)> &follower)
  {
    // Their mass and stiffness on the DoFs that carry their coordinates, and the couplings on
    // their faces condensed (T^T H T), each rank its own rows; the rows and columns held by
    // the identity keep it.
    const auto kept = [&](const types::global_dof_index i) {
      return !prescribed(i) && !follower(i);
    };
    for (const auto &block : blocks)
      for (unsigned int r = 0; r < block.dofs.size(); ++r)
        if (constrained_matrix.in_local_range(block.dofs[r]))
          for (unsigned int c = 0; c < block.dofs.size(); ++c)
            constrained_matrix.add(block.dofs[r], block.dofs[c], block.values(r, c));
    for (const Epetra_CrsMatrix *condensed : couplings)
      {
        const Epetra_CrsMatrix &epetra  = *condensed;
        const Epetra_Map       &columns = epetra.ColMap();
        for (int row = 0; row < epetra.NumMyRows(); ++row)
          {
            const auto i = static_cast<types::global_dof_index>(epetra.GRID(row));
            if (!kept(i))
              continue;
            int     length;
            double *values;
            int    *indices;
            epetra.ExtractMyRowView(row, length, values, indices);
            for (int k = 0; k < length; ++k)
              {
                const auto j = static_cast<types::global_dof_index>(columns.GID(indices[k]));
                if (kept(j) && values[k] != 0.0)
                  constrained_matrix.add(i, j, values[k]);
              }
          }
      }
    constrained_matrix.compress(VectorOperation::add);
  }

  void
  ConstrainedTangent::solve(const DofLayout &layout, FieldVector &x, const FieldVector &b)
  {
    Assert(assembled, ExcMessage("solve() before a tangent was assembled"));
    if (!factorized)
      {
        solver.factorize(constrained_matrix);
        factorized = true;
      }
    // Lift the prescribed correction: b_free - A_free,prescribed x_prescribed.
    FieldVector lifted(b), x_prescribed(layout.partitioner());
    for (const unsigned int k : layout.prescribed_owned())
      x_prescribed.local_element(k) = x.local_element(k);
    if (x_prescribed.linfty_norm() > 0.0)
      {
        FieldVector coupling(layout.partitioner());
        tangent_matrix.vmult(coupling, x_prescribed);
        lifted -= coupling;
        for (const Epetra_CrsMatrix *part : condensed_coupling_parts)
          {
            // Views of the owned entries (the product's row and domain maps are the owned
            // DoFs).
            Epetra_Vector x_view(View, part->DomainMap(), x_prescribed.begin());
            Epetra_Vector y_view(View, part->RangeMap(), coupling.begin());
            part->Multiply(false, x_view, y_view);
            lifted -= coupling;
          }
      }
    if (rigid_bodies)
      rigid_bodies->condense(lifted);
    if (substructures)
      substructures->zero_followers(lifted);
    layout.zero_prescribed_entries(lifted);
    solver.solve(x, lifted);
    for (const unsigned int k : layout.prescribed_owned())
      x.local_element(k) = x_prescribed.local_element(k);
    if (rigid_bodies)
      rigid_bodies->expand(x);
  }
} // namespace flexmbd
