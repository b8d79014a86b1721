#pragma once

#include <deal.II/base/mpi.h>
#include <deal.II/lac/la_parallel_vector.h>
#include <deal.II/lac/vector.h>

#include <algorithm>

namespace flexmbd
{
  /**
   * A field over the DoFs of the FE model (displacements, velocities, forces), distributed
   * over the MPI ranks: each rank owns a contiguous range of DoFs and keeps read-only copies
   * (ghosts) of the DoFs its cells and couplings read. On one rank it is an ordinary vector.
   *
   * Conventions (doc/parallel.md): vector operations and norms act on the owned entries and
   * reduce over the ranks; forces are assembled into owned and ghost entries and summed with
   * compress(add); a reader of ghost entries calls update_ghost_values() first.
   */
  using FieldVector = dealii::LinearAlgebra::distributed::Vector<double>;

  /** f_i += value if this rank owns DoF i (couplings that every rank evaluates alike add
   *  their share once, on the owner). */
  inline void
  add_to_owned(FieldVector &f, const dealii::types::global_dof_index i, const double value)
  {
    if (f.in_local_range(i))
      f(i) += value;
  }
  /** A serial field (the reductions', the multibody fields') as a FieldVector on one rank. */
  inline FieldVector
  serial_field(const dealii::Vector<double> &v)
  {
    FieldVector f(v.size());
    std::copy(v.begin(), v.end(), f.begin());
    return f;
  }

  /** The other way: a FieldVector of one rank as a serial vector. */
  inline dealii::Vector<double>
  serial_vector(const FieldVector &f)
  {
    Assert(f.locally_owned_size() == f.size(), dealii::ExcMessage("a distributed field"));
    return dealii::Vector<double>(f.begin(), f.begin() + f.locally_owned_size());
  }
} // namespace flexmbd
