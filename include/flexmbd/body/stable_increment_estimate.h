#pragma once

#include <deal.II/base/quadrature.h>
#include <deal.II/fe/fe.h>
#include <deal.II/fe/mapping.h>

#include <flexmbd/base/field_vector.h>
#include <flexmbd/body/dof_layout.h>
#include <flexmbd/body/solid_mass.h>
#include <flexmbd/materials/material.h>

#include <functional>
#include <map>
#include <vector>

namespace flexmbd
{
  /**
   * The frequencies that bound the explicit increment (doc/theory.md, Eq. 27): each element's
   * own omega_e^2 (its lumped mass against its small-strain stiffness at the reference
   * configuration), the largest over the elements with the mass scaling, and the largest
   * eigenvalue of M_L^-1 A over the free DoFs for an assembled or matrix-free operator A (the
   * couplings' penalties, the whole tangent, the damping operator) by Lanczos' method.
   */
  class StableIncrementEstimate
  {
  public:
    /** A symmetric operator dst = A src over the fields. */
    using Operator = std::function<void(FieldVector &, const FieldVector &)>;

    /** Estimates over the DoFs of @p layout with the lumped mass of @p mass. */
    StableIncrementEstimate(const DofLayout &layout, const SolidMass &mass);

    /**
     * Each element's omega_e^2 (1/s^2): the largest eigenvalue of M_e^-1/2 K_e M_e^-1/2 with
     * its unscaled lumped mass and small-strain stiffness at the reference configuration.
     * Rigid motions leave it unchanged; what the deformation adds is in the global estimate.
     */
    void
    compute_element_frequencies(
        const dealii::FiniteElement<3>                               &fe,
        const dealii::Mapping<3>                                     &mapping,
        const dealii::Quadrature<3>                                  &quadrature,
        const std::map<dealii::types::material_id, const Material *> &materials);

    /** omega_e^2 per active cell (1/s^2), without mass scaling. */
    const std::vector<double> &
    element_frequencies_squared() const
    {
      return cell_frequency_squared;
    }

    /** The largest omega_e^2 / s_e over the elements of every rank, s_e the mass scaling of
     *  @p mass. Collective. */
    double
    largest_element_frequency_squared() const;

    /** Largest eigenvalue of M_L^-1 A over the free DoFs (A symmetric), by 40 Lanczos steps
     *  from a fixed start, so that runs repeat exactly. Collective. */
    double
    largest_eigenvalue(const Operator &A) const;

  private:
    const DofLayout    &layout;
    const SolidMass    &mass;
    std::vector<double> cell_frequency_squared; ///< omega_e^2, unscaled
  };
} // namespace flexmbd
