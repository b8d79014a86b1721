#pragma once

#include <deal.II/base/mpi.h>
#include <deal.II/grid/tria.h>

#include <cstddef>
#include <functional>
#include <memory>
#include <ostream>
#include <vector>

namespace flexmbd
{
  /**
   * The triangulation of a run on one or several MPI ranks, built from a serial mesh reader.
   *
   * On one rank it is a plain dealii::Triangulation<3> filled by the reader, the mesh a serial
   * run has always had (same cells, same order). On N > 1 ranks it is a
   * parallel::fullydistributed::Triangulation<3>: rank 0 alone reads the serial mesh, METIS
   * splits its cells into N parts, and every rank receives only its own cells and one layer of
   * ghost cells around them (the cells sharing a vertex with its own). The serial mesh is never
   * held by the other ranks, so the memory of rank r follows the cells of rank r.
   *
   * Material ids (one per body) and boundary ids (the faces' physical tags) come along with the
   * cells; create() checks that the owned cells of all ranks carry the serial mesh's numbers of
   * cells per material id and of boundary faces per boundary id.
   *
   * Only owned cells describe the mesh faithfully: a ghost cell's faces towards cells that are
   * not on this rank are boundary faces (id 0) of the local triangulation, so loops over
   * boundary faces must skip ghost cells.
   */
  class MeshPartition
  {
  public:
    /**
     * The triangulation on @p comm. @p read_serial fills an empty serial triangulation (e.g.
     * GridIn::read_msh); it runs on rank 0 only. An exception it throws is thrown on every
     * rank: an InputError as an InputError with the same message, anything else as a
     * std::runtime_error with its what(). Collective on @p comm.
     */
    static std::unique_ptr<dealii::Triangulation<3>>
    create(const std::function<void(dealii::Triangulation<3> &)> &read_serial, MPI_Comm comm);

    /** What one rank holds of the mesh. */
    struct RankFacts
    {
      unsigned int owned_cells = 0;
      unsigned int ghost_cells = 0;
      /** Triangulation::memory_consumption(), bytes. */
      std::size_t triangulation_bytes = 0;
      /** The process' resident set size (VmRSS of /proc/self/status), kB. */
      unsigned long rss_kb = 0;
    };

    /** The partition's facts of every rank, for a report. */
    struct Facts
    {
      /** Indexed by rank; filled on rank 0 only (empty on the other ranks). */
      std::vector<RankFacts> ranks;

      /** One line per rank: owned and ghost cells, triangulation memory, VmRSS. */
      void
      print(std::ostream &out) const;
    };

    /** Gather the facts of @p tria over @p comm to rank 0. Collective on @p comm. */
    static Facts
    gather_facts(const dealii::Triangulation<3> &tria, MPI_Comm comm);
  };
} // namespace flexmbd
