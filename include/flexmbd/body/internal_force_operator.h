#pragma once

#include <deal.II/base/vectorization.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/fe/mapping.h>
#include <deal.II/matrix_free/matrix_free.h>

#include <flexmbd/base/field_vector.h>
#include <flexmbd/body/force_kernel_path.h>
#include <flexmbd/body/vectorized_force_kernel.h>
#include <flexmbd/kinematics/kinematics_kernel.h>
#include <flexmbd/materials/material.h>

#include <functional>
#include <map>
#include <memory>
#include <vector>

namespace flexmbd
{
  /**
   * The internal forces of the explicit solver, matrix-free (deal.II's MatrixFree and
   * FEEvaluation: sum factorization, cells in parallel, no matrix): one sweep gives
   *  - the elastic force f_int = ∫ P : Grad N dV and the strain energy ∫ W dV,
   *  - the Rayleigh stiffness-damping force ∫ P_v : Grad N dV,
   *  - the bulk-viscosity force ∫ J q F^-T : Grad N dV (doc/theory.md, Eq. 26).
   *
   * Everything is evaluated over the reference configuration with the total Lagrangian
   * kernel: ∫ sigma : grad_x N dv equals ∫ P : Grad_X N dV exactly, so an updated Lagrangian
   * model gets the same forces (its implicit path checks this to 1e-12).
   *
   * Two kernels do the cell work (ForceKernelPath): deal.II's FEEvaluation one cell at a time
   * (scalar), or our own over batches of 2, 4 or 8 cells in SIMD lanes (VectorizedForceKernel,
   * St. Venant-Kirchhoff and neo-Hooke in the nonlinear formulations). Either way the cells
   * are split into one contiguous range per thread, each into private force vectors.
   */
  class InternalForceOperator
  {
  public:
    /** Abaqus/Explicit's bulk viscosity: q = rho L_e eps_vol_dot (b1 c_d - b2^2 L_e min(0,
     *  eps_vol_dot)), a pressure against the volumetric strain rate. */
    struct BulkViscosity
    {
      double linear    = 0.06; ///< b1
      double quadratic = 1.2;  ///< b2
    };

    InternalForceOperator(const dealii::Mapping<3>                                     &mapping,
                          const dealii::DoFHandler<3>                                  &dofs,
                          unsigned int                                                  degree,
                          Formulation                                                   formulation,
                          const std::map<dealii::types::material_id, const Material *> &materials,
                          double          stiffness_damping,
                          BulkViscosity   bulk_viscosity,
                          ForceKernelPath kernel_path = ForceKernelPath::scalar);

    /** The kernel that runs: the path asked for, or scalar where the vectorized kernel does
     *  not take the model (geometrically linear, another material). */
    ForceKernelPath
    kernel_path() const
    {
      return path;
    }

    /**
     * One sweep at displacement @p u and velocity @p v (the half-step velocity in the
     * central-difference scheme): the elastic force, the Rayleigh stiffness-damping force
     * (zero without beta_R) and the bulk-viscosity force, overwritten; returns the strain
     * energy. Throws SolverError where an element inverts.
     */
    double
    apply(const FieldVector &u,
          const FieldVector &v,
          FieldVector       &elastic,
          FieldVector       &damping,
          FieldVector       &bulk_viscosity) const;

    /**
     * The linear damping operator at @p u applied to @p v: the Rayleigh stiffness-damping
     * force plus the linear (b1) bulk-viscosity force, overwritten into @p out. For the
     * stable increment's damping estimate.
     */
    void
    apply_linear_damping(const FieldVector &u, const FieldVector &v, FieldVector &out) const;

    /** Whether any damping (Rayleigh stiffness or bulk viscosity) is on. */
    bool
    has_damping() const
    {
      return beta_R != 0.0 || bulk.linear != 0.0 || bulk.quadratic != 0.0;
    }

  private:
    /** One sweep into sweep.elastic, sweep.damping, sweep.bulk_viscosity. */
    template <int degree>
    double
    apply_degree(const FieldVector &u, const FieldVector &v, double quadratic_bulk_viscosity) const;
    /** The same sweep by the vectorized kernel. */
    double
    apply_vectorized(const FieldVector &u,
                     const FieldVector &v,
                     double             quadratic_bulk_viscosity) const;
    /** The force vectors one thread's part of a sweep adds into. */
    using PartWork = std::function<void(std::pair<unsigned int, unsigned int> range,
                                        FieldVector                          &elastic,
                                        FieldVector                          &damping,
                                        FieldVector                          &bulk_viscosity)>;
    /** @p work on @p n_items items (cells or batches) split into one contiguous range per
     *  thread: the caller's into the sweep's vectors, the others' into their own, zeroed first. */
    void
    in_parts(unsigned int n_items, const PartWork &work) const;
    /** Copy @p u and @p v into the sweep's vectors, exchange their ghosts, zero the forces. */
    void
    load_sweep_state(const FieldVector &u, const FieldVector &v) const;
    /** Sum the threads' forces and @p batch_energy, send the ghosts' contributions to their
     *  owners; the strain energy over the ranks, or a SolverError on every rank if an element
     *  @p inverted on any. */
    double
    finish_sweep(const std::vector<double> &batch_energy, bool inverted) const;
    /** Zero @p f's owned and ghost entries. */
    void
    zero_with_ghosts(FieldVector &f) const;
    /** @p to gets @p from's owned values (sized first if it has another size). */
    void
    copy_out(const FieldVector &from, FieldVector &to) const;

    dealii::MatrixFree<3, double>          matrix_free;
    unsigned int                           degree;
    ForceKernelPath                        path;
    std::unique_ptr<VectorizedForceKernel> vectorized; ///< for the vectorized paths
    std::unique_ptr<KinematicsKernel>      kernel;
    double                                 beta_R;
    BulkViscosity                          bulk;
    /** Per cell batch, one lane each: material constants and L_e (shortest edge over the
     *  degree: the node spacing). */
    struct LaneParameters
    {
      dealii::VectorizedArray<double> lambda = 0.0, mu = 0.0, density = 0.0, wave_speed = 0.0,
                                      length = 1.0;
    };
    std::vector<LaneParameters> batch_parameters;
    /** Private force vectors of the threads other than the caller's. */
    struct ThreadForces
    {
      FieldVector elastic, damping, bulk_viscosity;
    };
    mutable std::vector<ThreadForces> thread_forces;
    /** The sweep's own vectors, in MatrixFree's layout. */
    struct SweepVectors
    {
      FieldVector u, v, elastic, damping, bulk_viscosity;
    };
    mutable SweepVectors sweep;
    bool                 all_st_venant_kirchhoff = false; ///< and not linear
    bool                 linear_kinematics       = false;
    /** Per cell batch and lane: the material (generic path). */
    std::vector<std::vector<const Material *>> batch_material;
  };
} // namespace flexmbd
