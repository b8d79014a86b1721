#pragma once

#include <deal.II/base/mpi.h>

#include <functional>

namespace flexmbd
{
  /** Whether @p comm has more than one rank (false when MPI is not initialized). */
  bool
  is_distributed(MPI_Comm comm);

  /** Whether this process is rank 0 of @p comm (true when MPI is not initialized): the one
   *  that writes the run's shared files. */
  bool
  is_root_process(MPI_Comm comm);

  /**
   * Run @p work on rank 0 of @p comm only, the other ranks waiting until it is done: for what
   * must happen once per run (gmsh, creating folders, reading the serial mesh). An exception
   * @p work throws is thrown on every rank, so a bad input stops all ranks with the same
   * message instead of leaving the others waiting for rank 0: an InputError or SolverError as
   * itself, anything else as a std::runtime_error with its what(). On one rank this is just
   * @p work(). Collective on @p comm.
   */
  void
  run_on_rank_zero(MPI_Comm comm, const std::function<void()> &work);
} // namespace flexmbd
