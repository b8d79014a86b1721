#pragma once

#include <deal.II/lac/vector.h>

#include <flexmbd/body/solid_model.h>

#include <string>
#include <utility>
#include <vector>

namespace flexmbd
{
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

    unsigned int
    n_frames() const
    {
      return static_cast<unsigned int>(record.size());
    }

  private:
    const SolidModel                           &model;
    std::string                                 directory;
    std::string                                 base;
    std::vector<std::pair<double, std::string>> record;
  };
} // namespace flexmbd
