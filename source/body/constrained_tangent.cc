#include <flexmbd/body/constrained_tangent.h>

#include <algorithm>
#include <cmath>

#include <Epetra_CrsMatrix.h>
#include <Epetra_Map.h>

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
    const IndexSet &owned = layout.owned_dofs();
    tangent_matrix.reinit(owned, owned, sparsity, layout.communicator());
    constrained_matrix.reinit(owned, owned, sparsity, layout.communicator());
    solver.choose(constrained_matrix);
    assembled  = false;
    factorized = false;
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
  ConstrainedTangent::constrain(const DofLayout &layout, const TangentCoefficients &coefficients)
  {
    // Each rank edits its own rows, in place in Trilinos' storage.
    if (rigid_bodies)
      rigid_bodies->condense(tangent_matrix, constrained_matrix);
    else
      constrained_matrix.copy_from(tangent_matrix);
    // A column of T^T K T may be any DoF of a rigid body, not only the rank's own and ghosts.
    const auto &partitioner = *layout.partitioner();
    const auto  held        = [&](const types::global_dof_index j) {
      if (rigid_bodies && rigid_bodies->is_follower(j))
        return true;
      if (!partitioner.in_local_range(j) && !partitioner.is_ghost_entry(j))
        return false; // a rigid body's DoF elsewhere, never prescribed (SolidModel::setup)
      return layout.is_prescribed(j);
    };
    double diagonal_scale = 0.0;
    for (const auto i : layout.owned_dofs())
      diagonal_scale = std::max(diagonal_scale, std::abs(tangent_matrix.diag_element(i)));
    diagonal_scale           = Utilities::MPI::max(diagonal_scale, layout.communicator());
    auto             &epetra = const_cast<Epetra_CrsMatrix &>(constrained_matrix.trilinos_matrix());
    const Epetra_Map &columns = epetra.ColMap();
    for (int row = 0; row < epetra.NumMyRows(); ++row)
      {
        const auto i = static_cast<types::global_dof_index>(epetra.GRID(row));
        int        length;
        double    *values;
        int       *indices;
        epetra.ExtractMyRowView(row, length, values, indices);
        const bool row_prescribed = held(i);
        for (int k = 0; k < length; ++k)
          {
            const auto j = static_cast<types::global_dof_index>(columns.GID(indices[k]));
            if (row_prescribed || held(j))
              values[k] = (j == i) ? diagonal_scale : 0.0;
          }
      }
    // Factorized on the first solve: the last Newton evaluation of a step needs none.
    factorized             = false;
    assembled              = true;
    coefficients_assembled = coefficients;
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
      }
    if (rigid_bodies)
      rigid_bodies->condense(lifted);
    layout.zero_prescribed_entries(lifted);
    solver.solve(x, lifted);
    for (const unsigned int k : layout.prescribed_owned())
      x.local_element(k) = x_prescribed.local_element(k);
    if (rigid_bodies)
      rigid_bodies->expand(x);
  }
} // namespace flexmbd
