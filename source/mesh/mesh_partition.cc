#include <deal.II/base/utilities.h>
#include <deal.II/distributed/fully_distributed_tria.h>
#include <deal.II/grid/grid_tools.h>
#include <deal.II/grid/tria_description.h>

#include <flexmbd/base/root_process.h>
#include <flexmbd/mesh/mesh_partition.h>

#include <iomanip>
#include <map>
#include <sstream>
#include <stdexcept>

#include <boost/serialization/map.hpp>

namespace flexmbd
{
  using namespace dealii;

  namespace
  {
    /** What must survive the partition: cells per material id, boundary faces per id. */
    struct IdCounts
    {
      std::map<unsigned int, unsigned long long> cells;
      std::map<unsigned int, unsigned long long> faces;

      template <class Archive>
      void
      serialize(Archive &ar, const unsigned int)
      {
        ar &cells &faces;
      }
    };

    /** The counts over the cells this rank owns (every cell of a serial triangulation). Ghost
     *  cells are left out: their faces towards the missing cells look like boundary. */
    IdCounts
    count_ids(const Triangulation<3> &tria)
    {
      IdCounts counts;
      for (const auto &cell : tria.active_cell_iterators())
        if (cell->is_locally_owned())
          {
            ++counts.cells[cell->material_id()];
            for (const auto &face : cell->face_iterators())
              if (face->at_boundary())
                ++counts.faces[face->boundary_id()];
          }
      return counts;
    }

    std::string
    listing(const std::map<unsigned int, unsigned long long> &counts)
    {
      std::ostringstream out;
      for (const auto &[id, n] : counts)
        out << (out.tellp() > 0 ? ", " : "") << id << ": " << n;
      return "{" + out.str() + "}";
    }
  } // namespace

  std::unique_ptr<Triangulation<3>>
  MeshPartition::create(const std::function<void(Triangulation<3> &)> &read_serial,
                        const MPI_Comm                                 comm)
  {
    if (!is_distributed(comm))
      {
        // Exactly the serial mesh of a one-process run: no partition, no reordering.
        auto tria = std::make_unique<Triangulation<3>>();
        read_serial(*tria);
        return tria;
      }

    // The serial mesh exists on rank 0 only. It is read before deal.II's description is
    // built, so that a reader's error reaches every rank (the other ranks would otherwise wait
    // for descriptions that never come).
    std::unique_ptr<Triangulation<3>> serial;
    IdCounts                          serial_counts;
    run_on_rank_zero(comm, [&]() {
      serial = std::make_unique<Triangulation<3>>();
      read_serial(*serial);
      serial_counts = count_ids(*serial);
    });

    // One group: rank 0 partitions with METIS and sends each rank its cells and ghosts.
    const unsigned int n_ranks = Utilities::MPI::n_mpi_processes(comm);
    const auto         description =
        TriangulationDescription::Utilities::create_description_from_triangulation_in_groups<3, 3>(
            [&serial](Triangulation<3> &tria) { tria = std::move(*serial); },
            [](Triangulation<3> &tria, const MPI_Comm &group_comm, const unsigned int) {
              GridTools::partition_triangulation(Utilities::MPI::n_mpi_processes(group_comm), tria);
            },
            comm,
            n_ranks);
    serial.reset();
    auto tria = std::make_unique<parallel::fullydistributed::Triangulation<3>>(comm);
    tria->create_triangulation(description);

    // Material and boundary ids are what the bodies, loads and joints are found by: check that
    // the owned cells of all ranks together carry exactly the serial mesh's.
    serial_counts = Utilities::MPI::broadcast(comm, serial_counts, 0);
    IdCounts total;
    for (const auto &counts : Utilities::MPI::all_gather(comm, count_ids(*tria)))
      {
        for (const auto &[id, n] : counts.cells)
          total.cells[id] += n;
        for (const auto &[id, n] : counts.faces)
          total.faces[id] += n;
      }
    if (total.cells != serial_counts.cells || total.faces != serial_counts.faces)
      throw std::logic_error(
          "MeshPartition: the partitioned mesh lost ids: cells per material id " +
          listing(total.cells) + " (serial " + listing(serial_counts.cells) +
          "), boundary faces per id " + listing(total.faces) + " (serial " +
          listing(serial_counts.faces) + ")");
    return tria;
  }

  MeshPartition::Facts
  MeshPartition::gather_facts(const Triangulation<3> &tria, const MPI_Comm comm)
  {
    std::vector<unsigned long long> mine(4, 0);
    for (const auto &cell : tria.active_cell_iterators())
      if (cell->is_locally_owned())
        ++mine[0];
      else if (cell->is_ghost())
        ++mine[1];
    mine[2] = tria.memory_consumption();
    Utilities::System::MemoryStats stats;
    Utilities::System::get_memory_stats(stats);
    mine[3] = stats.VmRSS;

    Facts      facts;
    const auto all = is_distributed(comm) ? Utilities::MPI::gather(comm, mine, 0)
                                          : std::vector<std::vector<unsigned long long>>(1, mine);
    for (const auto &r : all)
      {
        RankFacts rank;
        rank.owned_cells         = r[0];
        rank.ghost_cells         = r[1];
        rank.triangulation_bytes = r[2];
        rank.rss_kb              = r[3];
        facts.ranks.push_back(rank);
      }
    return facts;
  }

  void
  MeshPartition::Facts::print(std::ostream &out) const
  {
    const auto flags     = out.flags();
    const auto precision = out.precision();
    for (std::size_t r = 0; r < ranks.size(); ++r)
      out << "  rank " << std::setw(3) << r << ": " << std::setw(8) << ranks[r].owned_cells
          << " owned cells, " << std::setw(6) << ranks[r].ghost_cells << " ghost cells, "
          << "triangulation " << std::fixed << std::setprecision(2) << std::setw(8)
          << ranks[r].triangulation_bytes / 1048576.0 << " MiB, VmRSS " << std::setw(8)
          << ranks[r].rss_kb / 1024.0 << " MiB\n";
    out.flags(flags);
    out.precision(precision);
  }
} // namespace flexmbd
