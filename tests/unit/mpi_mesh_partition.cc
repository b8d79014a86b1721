// MeshPartition on several ranks (ctest runs this on 2): the three-bar mesh, three disconnected
// bars, split by METIS into a fully distributed triangulation. Checked against the serial mesh
// that every rank reads here for comparison: the owned cells add up to the serial ones and are
// balanced; every ghost is owned by the rank it names, with the same centre there, and the
// ghost layer holds every cell that shares a vertex with an owned one; each owned cell has its
// serial cell's material id, centre and face boundary ids; cells per material id, boundary
// faces per id and the volume add up to the serial mesh's. An error of the serial reader on
// rank 0 reaches every rank. Optional arguments N_ALONG N_ACROSS check only that mesh (to
// measure a larger one).

#include <deal.II/base/mpi.h>
#include <deal.II/grid/grid_tools.h>

#include <flexmbd/base/input_error.h>
#include <flexmbd/base/root_process.h>
#include <flexmbd/mesh/mesh_partition.h>

#include <algorithm>
#include <array>
#include <map>
#include <numeric>
#include <set>
#include <string>
#include <vector>

#include "check.h"
#include "three_bar_mesh.h"
#include <boost/serialization/string.hpp>
#include <boost/serialization/utility.hpp>

using namespace dealii;
using namespace flexmbd;

namespace
{
  const MPI_Comm comm = MPI_COMM_WORLD;

  bool
  on_root()
  {
    return Utilities::MPI::this_mpi_process(comm) == 0;
  }

  /** Checks print on rank 0 only; every rank computes the same (reduced) numbers. */
  void
  check_equal(const std::string &what, const double value, const double expected)
  {
    if (on_root())
      test::check_close(what, value, expected, 0.0, 1.0);
  }

  /** Histograms indexed by id (material ids 1..3, boundary ids 0..6 on the three-bar). */
  constexpr unsigned int max_id = 16;

  void
  check_mesh(const int n_along, const int n_across)
  {
    const unsigned int rank    = Utilities::MPI::this_mpi_process(comm);
    const unsigned int n_ranks = Utilities::MPI::n_mpi_processes(comm);
    auto               tria    = MeshPartition::create(
        [&](Triangulation<3> &serial) { test::read_three_bar_mesh(serial, n_along, n_across); },
        comm);
    // Before the serial reference below adds to the memory of every rank.
    const auto facts = MeshPartition::gather_facts(*tria, comm);
    // The reference: the serial mesh, now meshed by rank 0, read on every rank.
    Triangulation<3> serial;
    test::read_three_bar_mesh(serial, n_along, n_across);
    if (on_root())
      std::cout << "three-bar mesh " << n_along << " x " << n_across << ": "
                << serial.n_active_cells() << " cells on " << n_ranks << " ranks\n";

    // Owned cells: each against its serial cell (the coarse cell id is the serial index).
    std::vector<double>             owned_per_rank(n_ranks, 0.0);
    std::vector<double>             materials(max_id, 0.0), boundary_faces(max_id, 0.0);
    double                          volume = 0, cell_mismatches = 0, order_breaks = 0;
    std::set<std::string>           owned_ids;
    std::map<std::string, Point<3>> owned_centers;
    std::vector<bool>               vertex_of_owned(serial.n_vertices(), false);
    unsigned int                    previous = 0;
    bool                            first    = true;
    for (const auto &cell : tria->active_cell_iterators())
      if (cell->is_locally_owned())
        {
          const auto s = serial.create_cell_iterator(cell->id());
          owned_per_rank[rank] += 1;
          ++materials.at(cell->material_id());
          volume += cell->measure();
          owned_ids.insert(cell->id().to_string());
          owned_centers[cell->id().to_string()] = cell->center();
          if (cell->material_id() != s->material_id() ||
              cell->center().distance(s->center()) > 1e-12 * s->diameter())
            ++cell_mismatches;
          for (const unsigned int f : cell->face_indices())
            {
              if (cell->face(f)->at_boundary() != s->face(f)->at_boundary() ||
                  (s->face(f)->at_boundary() &&
                   cell->face(f)->boundary_id() != s->face(f)->boundary_id()))
                ++cell_mismatches;
              if (cell->face(f)->at_boundary())
                ++boundary_faces.at(cell->face(f)->boundary_id());
            }
          for (const unsigned int v : s->vertex_indices())
            vertex_of_owned[s->vertex_index(v)] = true;
          if (!first && s->index() < static_cast<int>(previous))
            ++order_breaks;
          previous = s->index();
          first    = false;
        }
    Utilities::MPI::sum(owned_per_rank, comm, owned_per_rank);
    Utilities::MPI::sum(materials, comm, materials);
    Utilities::MPI::sum(boundary_faces, comm, boundary_faces);
    volume          = Utilities::MPI::sum(volume, comm);
    cell_mismatches = Utilities::MPI::sum(cell_mismatches, comm);
    order_breaks    = Utilities::MPI::sum(order_breaks, comm);

    // The serial mesh's numbers.
    std::vector<double> serial_materials(max_id, 0.0), serial_faces(max_id, 0.0);
    double              serial_volume = 0;
    for (const auto &cell : serial.active_cell_iterators())
      {
        ++serial_materials.at(cell->material_id());
        serial_volume += cell->measure();
        for (const auto &face : cell->face_iterators())
          if (face->at_boundary())
            ++serial_faces.at(face->boundary_id());
      }

    // Ghosts: (cell id, owner, centre), sent to all; each rank checks those naming it.
    using Ghost = std::pair<std::string, std::array<double, 4>>;
    std::vector<Ghost> ghosts;
    double             ghost_mismatches = 0, spurious_ghost_boundary = 0;
    std::set<int>      ghost_serial_indices;
    for (const auto &cell : tria->active_cell_iterators())
      if (cell->is_ghost())
        {
          const auto s = serial.create_cell_iterator(cell->id());
          ghosts.emplace_back(cell->id().to_string(),
                              std::array<double, 4>{{double(cell->subdomain_id()),
                                                     cell->center()[0],
                                                     cell->center()[1],
                                                     cell->center()[2]}});
          ghost_serial_indices.insert(s->index());
          if (cell->subdomain_id() == rank || cell->subdomain_id() >= n_ranks ||
              cell->material_id() != s->material_id())
            ++ghost_mismatches;
          // A ghost's faces towards cells this rank does not have are local boundary.
          for (const unsigned int f : cell->face_indices())
            if (cell->face(f)->at_boundary() && !s->face(f)->at_boundary())
              ++spurious_ghost_boundary;
        }
      else
        Assert(cell->is_locally_owned(), ExcMessage("artificial cell"));
    double ghost_count = ghosts.size();
    for (const auto &from_rank : Utilities::MPI::all_gather(comm, ghosts))
      for (const auto &[id, owner_center] : from_rank)
        if (static_cast<unsigned int>(owner_center[0]) == rank)
          {
            const auto it = owned_centers.find(id);
            if (it == owned_centers.end() ||
                it->second.distance(Point<3>(owner_center[1], owner_center[2], owner_center[3])) >
                    1e-12)
              ++ghost_mismatches;
          }
    // The ghost layer is complete: every serial cell not owned here that shares a vertex
    // with an owned cell is a ghost, and no other cell is.
    double layer_mismatches = 0;
    for (const auto &s : serial.active_cell_iterators())
      if (owned_ids.count(s->id().to_string()) == 0)
        {
          bool touches = false;
          for (const unsigned int v : s->vertex_indices())
            touches = touches || vertex_of_owned[s->vertex_index(v)];
          if (touches != (ghost_serial_indices.count(s->index()) > 0))
            ++layer_mismatches;
        }
    std::vector<double> ghosts_per_rank(n_ranks, 0.0);
    ghosts_per_rank[rank] = ghost_count;
    Utilities::MPI::sum(ghosts_per_rank, comm, ghosts_per_rank);
    ghost_mismatches        = Utilities::MPI::sum(ghost_mismatches, comm);
    layer_mismatches        = Utilities::MPI::sum(layer_mismatches, comm);
    spurious_ghost_boundary = Utilities::MPI::sum(spurious_ghost_boundary, comm);

    if (on_root())
      {
        facts.print(std::cout);
        std::cout << "  (ghost faces that are boundary only locally: " << spurious_ghost_boundary
                  << "; owned cells out of serial order: " << order_breaks << ")\n";
      }

    const double n_cells = serial.n_active_cells();
    check_equal("owned cells over all ranks",
                std::accumulate(owned_per_rank.begin(), owned_per_rank.end(), 0.0),
                n_cells);
    const double fewest = *std::min_element(owned_per_rank.begin(), owned_per_rank.end());
    const double most   = *std::max_element(owned_per_rank.begin(), owned_per_rank.end());
    if (on_root())
      {
        test::check_below("-(owned cells of the rank with the fewest) < 0", -fewest, -1.0);
        test::check_below(
            "imbalance: most owned cells / mean - 1", most / (n_cells / n_ranks) - 1, 0.2);
        for (unsigned int r = 0; r < n_ranks; ++r)
          test::check_close("rank " + std::to_string(r) + ": owned cells in the facts",
                            facts.ranks[r].owned_cells,
                            owned_per_rank[r],
                            0.0,
                            1.0);
        for (unsigned int r = 0; r < n_ranks; ++r)
          test::check_close("rank " + std::to_string(r) + ": ghost cells in the facts",
                            facts.ranks[r].ghost_cells,
                            ghosts_per_rank[r],
                            0.0,
                            1.0);
      }
    check_equal(
        "owned cells unlike their serial cell (material id, centre, face ids)", cell_mismatches, 0);
    check_equal(
        "ghosts not owned by the rank they name (or unlike the serial cell)", ghost_mismatches, 0);
    check_equal("ghost layer: cells at an owned vertex that are not ghosts, or vice versa",
                layer_mismatches,
                0);
    for (unsigned int id = 0; id < max_id; ++id)
      if (serial_materials[id] > 0 || materials[id] > 0)
        check_equal(
            "cells of material id " + std::to_string(id), materials[id], serial_materials[id]);
    for (unsigned int id = 0; id < max_id; ++id)
      if (serial_faces[id] > 0 || boundary_faces[id] > 0)
        check_equal(
            "boundary faces of id " + std::to_string(id), boundary_faces[id], serial_faces[id]);
    if (on_root())
      test::check_close("volume of the owned cells over all ranks", volume, serial_volume, 1e-12);
  }

  /** A reader's error on rank 0 is the same error on every rank, not a hang. */
  void
  check_reader_error()
  {
    std::string message;
    try
      {
        MeshPartition::create(
            [](Triangulation<3> &) { throw InputError("test.prm: Mesh: cannot read mesh 'x'"); },
            comm);
      }
    catch (const InputError &e)
      {
        message = e.what();
      }
    const auto messages = Utilities::MPI::all_gather(comm, message);
    double     agreeing = 0;
    for (const auto &m : messages)
      agreeing += (m == "test.prm: Mesh: cannot read mesh 'x'");
    check_equal("ranks that got rank 0's InputError", agreeing, messages.size());

    std::string other;
    try
      {
        run_on_rank_zero(comm, []() { throw std::out_of_range("rank 0 failed"); });
      }
    catch (const std::runtime_error &e)
      {
        other = e.what();
      }
    agreeing = 0;
    for (const auto &m : Utilities::MPI::all_gather(comm, other))
      agreeing += (m == "rank 0 failed");
    check_equal("ranks that got rank 0's other error", agreeing, messages.size());
  }
} // namespace

int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  if (argc == 3)
    check_mesh(std::stoi(argv[1]), std::stoi(argv[2]));
  else
    {
      // The coarse mesh of most regression tests, the default of prm/three_bar.prm, and one
      // with 2 x 2 elements across (interfaces across the bar, not just along it).
      for (const auto &[n_along, n_across] :
           std::vector<std::pair<int, int>>{{8, 1}, {32, 1}, {16, 2}})
        check_mesh(n_along, n_across);
      check_reader_error();
    }
  // Every rank returns rank 0's verdict.
  test::failures = Utilities::MPI::broadcast(comm, test::failures, 0);
  if (on_root())
    return test::result();
  return test::failures == 0 ? 0 : 1;
}
