#pragma once

#include <flexmbd/materials/material.h>

namespace flexmbd
{
  /**
   * St. Venant–Kirchhoff: S = lambda tr(E) I + 2 mu E, W = lambda/2 tr(E)^2 + mu E:E
   * (doc/theory.md, Eq. 4). Right for large rotations with small strains; softens without
   * bound in compression, so keep strains small (it is the benchmark's material).
   */
  class StVenantKirchhoff : public Material
  {
  public:
    StVenantKirchhoff(double youngs_modulus, double poissons_ratio, double density);

    std::shared_ptr<const Material>
    stiffened(double factor) const override;

    void
    evaluate(const Tensor<2, 3>    &H,
             SymmetricTensor<2, 3> &S,
             SymmetricTensor<4, 3> *C,
             double                *W) const override;
  };
} // namespace flexmbd
