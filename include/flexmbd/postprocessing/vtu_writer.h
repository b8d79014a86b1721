#pragma once

#include <deal.II/lac/vector.h>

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
   */
  class VtuWriter
  {
  public:
    /** Frames go to OUTPUT_DIRECTORY/BASE/BASE_NNNNN.vtu, listed in OUTPUT_DIRECTORY/BASE.pvd. */
    VtuWriter(const SolidModel  &model,
              const std::string &output_directory,
              const std::string &base_name = "solution");

    void
    write(double time, const dealii::Vector<double> &u, const dealii::Vector<double> &v);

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
    /** BASE/BASE_NNNNN.vtu of frame @p index. */
    std::string
    frame_name(std::size_t index) const;
    /** solution.pvd, written whole and renamed. */
    void
    write_pvd() const;

    const SolidModel                           &model;
    std::string                                 directory;
    std::string                                 base;
    std::vector<std::pair<double, std::string>> record;
  };
} // namespace flexmbd
