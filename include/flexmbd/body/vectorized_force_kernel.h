#pragma once

#include <deal.II/base/partitioner.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/fe/mapping.h>

#include <flexmbd/body/force_kernel_path.h>
#include <flexmbd/body/force_sweep_data.h>
#include <flexmbd/materials/material.h>

#include <map>
#include <vector>

namespace flexmbd
{
  /**
   * The explicit sweep's own SIMD kernel (source/body/force_sweep_kernel.h): this rank's cells
   * in batches of one cell per lane, with everything the kernel reads laid out lane-innermost
   * (DoF indices, inverse Jacobians and JxW at the Gauss points, material constants), and the
   * kernel of the chosen instruction set. Total Lagrangian forces (the same as the updated
   * Lagrangian ones), St. Venant-Kirchhoff and neo-Hookean, degree 1 or 2.
   */
  class VectorizedForceKernel
  {
  public:
    /** Whether the kernel takes these materials (St. Venant-Kirchhoff, neo-Hooke). */
    static bool
    takes(const std::map<dealii::types::material_id, const Material *> &materials);

    /** @p path a vectorized path this processor runs; @p layout the partitioner of the
     *  vectors the sweep reads and writes (its ghosts hold every DoF of the owned cells). */
    VectorizedForceKernel(const dealii::Mapping<3>                                     &mapping,
                          const dealii::DoFHandler<3>                                  &dofs,
                          unsigned int                                                  degree,
                          const std::map<dealii::types::material_id, const Material *> &materials,
                          const dealii::Utilities::MPI::Partitioner                    &layout,
                          ForceKernelPath                                               path,
                          double stiffness_damping,
                          double linear_bulk_viscosity);

    unsigned int
    n_batches() const
    {
      return data.n_batches;
    }

    /** Batches [first, last) into @p out, with @p quadratic_bulk_viscosity as b2. */
    void
    sweep(unsigned int      first,
          unsigned int      last,
          double            quadratic_bulk_viscosity,
          ForceSweepOutput &out) const;

  private:
    ForceSweepData             data;
    ForceSweepFunction         function;
    std::vector<double>        shape_values, collocation_gradients, geometry, material_lanes;
    std::vector<unsigned int>  dof_indices;
    std::vector<unsigned char> neo_hookean;
  };
} // namespace flexmbd
