#pragma once

#include <flexmbd/body/solid_model.h>

#include <string>
#include <utility>
#include <vector>

namespace flexmbd
{
  class Checkpoint;

  /**
   * The ParaView series: solution/solution_NNNNN.vtu on the reference mesh with the
   * displacement vector (Warp By Vector shows the deformed shape), velocity, Cauchy stress,
   * von Mises and body id, and solution.pvd listing them with their times. The PVD record is
   * this object's state and is rewritten after every frame.
   *
   * On several MPI ranks each rank writes its own cells as BASE_NNNNN.rankRRRR.vtu (with a
   * cell field "rank"), and rank 0 the parallel record BASE_NNNNN.pvtu that lists them; the
   * PVD lists the .pvtu files, so ParaView opens one dataset either way.
   */
  class VtuWriter
  {
  public:
    /** Frames go to OUTPUT_DIRECTORY/BASE/BASE_NNNNN.vtu, listed in OUTPUT_DIRECTORY/BASE.pvd. */
    VtuWriter(const SolidModel  &model,
              const std::string &output_directory,
              const std::string &base_name = "solution");

    void
    write(double time, const FieldVector &u, const FieldVector &v);

    /** The frames written so far (their times). */
    void
    save(Checkpoint &checkpoint) const;
    /** A restart: the frames of the checkpoint; solution.pvd lists them again, no later one. */
    void
    load(const Checkpoint &checkpoint);

    unsigned int
    n_frames() const
    {
      return static_cast<unsigned int>(record.size());
    }

  private:
    /** BASE/BASE_NNNNN.vtu (one rank) or BASE/BASE_NNNNN.pvtu of frame @p index. */
    std::string
    frame_name(std::size_t index) const;
    /** The file of frame @p index that rank @p piece_rank writes. */
    std::string
    piece_name(std::size_t index, unsigned int piece_rank) const;
    /** solution.pvd, written whole and renamed. */
    void
    write_pvd() const;

    const SolidModel                           &model;
    std::string                                 directory;
    std::string                                 base;
    unsigned int                                rank, n_ranks;
    std::vector<std::pair<double, std::string>> record;
  };
} // namespace flexmbd
