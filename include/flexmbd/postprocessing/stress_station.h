#pragma once

#include <deal.II/base/symmetric_tensor.h>
#include <deal.II/lac/full_matrix.h>

#include <flexmbd/postprocessing/field_sampler.h>

#include <string>
#include <vector>

namespace flexmbd
{
  /**
   * A cross-section of a bar at which the largest von Mises stress is reported: an
   * n x n grid of sample points over the rectangle centre +- w1 e1 +- w2 e2, where e1 = e_up x
   * e_axis and e2 = e_up (doc/postprocessing.md). The corners are included, moved inside the
   * body by a hair so that the point search does not fall off the surface.
   */
  class StressStation
  {
  public:
    StressStation(const SolidModel       &model,
                  const std::string      &name,
                  const dealii::Point<3> &center,
                  const Tensor<1, 3>     &axis,
                  const Tensor<1, 3>     &up,
                  double                  half_width,
                  double                  half_height,
                  unsigned int            samples_per_side);

    /** Largest von Mises stress over the section (@p u ghosted; collective). */
    double
    von_mises(const FieldVector &u) const;

    /**
     * Small-strain stress shapes of @p fields at the samples: row k holds C0 : sym(grad f_k) at
     * sample 0 as (s_xx, s_yy, s_zz, s_xy, s_xz, s_yz), then at sample 1, ... (the modal stress
     * recovery of the reduced bodies, doc/formats.md).
     */
    dealii::FullMatrix<double>
    stress_shapes(const std::vector<dealii::Vector<double>> &fields,
                  const SymmetricTensor<4, 3>               &C0) const;

    const std::string &
    name() const
    {
      return station_name;
    }
    /** The section's sample points (n x n). */
    const std::vector<FieldSampler> &
    sample_points() const
    {
      return samples;
    }

  private:
    std::string               station_name;
    std::vector<FieldSampler> samples;
  };
} // namespace flexmbd
