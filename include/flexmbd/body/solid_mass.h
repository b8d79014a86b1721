#pragma once

#include <deal.II/base/quadrature.h>
#include <deal.II/fe/fe.h>
#include <deal.II/fe/mapping.h>
#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/sparse_matrix.h>
#include <deal.II/lac/trilinos_sparse_matrix.h>
#include <deal.II/lac/vector.h>

#include <flexmbd/base/field_vector.h>
#include <flexmbd/body/dof_layout.h>
#include <flexmbd/materials/material.h>
#include <flexmbd/solvers/serial_matrix.h>

#include <map>
#include <memory>
#include <vector>

namespace flexmbd
{
  /**
   * The inertia of the bodies: the consistent mass matrix M (density times the shape
   * functions' products), each cell's HRZ-lumped mass (doc/theory.md, Eq. 25), the lumped
   * mass vector M_L of the explicit scheme, and the fixed mass scaling that raises the lumped
   * mass of the cells whose own stable increment is below a target (Abaqus' "target time
   * increment").
   */
  class SolidMass
  {
  public:
    /** The mass of the DoFs of @p layout; the density of a cell comes from
     *  @p materials[material id]. */
    SolidMass(const DofLayout                                              &layout,
              const dealii::FiniteElement<3>                               &fe,
              const dealii::Mapping<3>                                     &mapping,
              const dealii::Quadrature<3>                                  &quadrature,
              const std::map<dealii::types::material_id, const Material *> &materials);

    /** Assemble M over @p sparsity (this rank's cells), each cell's lumped mass and M_L
     *  (with the scale factors kept from before); also M over @p component_sparsity (each
     *  component coupled with itself only) for vmult(). Collective. */
    void
    assemble(const dealii::DynamicSparsityPattern &sparsity,
             const dealii::DynamicSparsityPattern &component_sparsity);

    /** out = M in, by the copy of M without the other components' (zero) entries: a third
     *  of the memory traffic, the same sums (zero terms left out change no bit). */
    void
    vmult(FieldVector &out, const FieldVector &in) const
    {
      component_mass.vmult(out, in);
    }

    /**
     * Scale the lumped mass of every cell whose own stable increment 2/omega_e (from
     * @p cell_frequency_squared, omega_e^2 in 1/s^2 per active cell) is below
     * @p target_increment (s) by (target / dt_e)^2, so that its increment becomes the target.
     * Returns the added mass, summed over the ranks.
     */
    double
    scale_to_increment(const std::vector<double> &cell_frequency_squared, double target_increment);

    /** The consistent mass matrix, over all DoFs (rows distributed). */
    const dealii::TrilinosWrappers::SparseMatrix &
    consistent() const
    {
      return mass_matrix;
    }
    /** M_L: the HRZ-lumped mass of the cells, mass scaling included. */
    const FieldVector &
    lumped() const
    {
      return lumped_mass;
    }
    /** The unscaled lumped mass of active cell @p k's DoFs, in the cell's DoF order. */
    const dealii::Vector<double> &
    cell_lumped(const unsigned int k) const
    {
      return lumped_of_cell[k];
    }
    /** The mass-scaling factor of each active cell (1: unscaled). */
    const std::vector<double> &
    cell_scale() const
    {
      return cell_mass_scale;
    }
    /** 1^T M 1 over the x-components of one body: its mass. Collective. */
    double
    mass_of(dealii::types::material_id body) const;
    /** A deal.II copy of M, for the serial reductions (one rank only; made on the first
     *  call after each assemble()). */
    const dealii::SparseMatrix<double> &
    serial() const;

  private:
    /** Rebuild M_L from the cells' lumped masses and scale factors. */
    void
    assemble_lumped();

    const DofLayout                                              &layout;
    const dealii::FiniteElement<3>                               &fe;
    const dealii::Mapping<3>                                     &mapping;
    const dealii::Quadrature<3>                                  &quadrature;
    const std::map<dealii::types::material_id, const Material *> &materials;
    dealii::TrilinosWrappers::SparseMatrix                        mass_matrix;
    dealii::TrilinosWrappers::SparseMatrix                        component_mass; ///< for vmult
    FieldVector                                                   lumped_mass;
    std::vector<dealii::Vector<double>>                           lumped_of_cell; ///< unscaled
    std::vector<double>                                           cell_mass_scale;
    mutable std::unique_ptr<SerialMatrix>                         serial_copy;
  };
} // namespace flexmbd
