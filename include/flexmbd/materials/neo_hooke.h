#pragma once

#include <flexmbd/materials/material.h>

namespace flexmbd
{
  /**
   * Compressible neo-Hookean material, W = mu/2 (tr C - 3) - mu ln J + lambda/2 (ln J)^2, with
   * S = mu (I - C^-1) + lambda ln J C^-1 and
   * C = lambda C^-1 x C^-1 + 2 (mu - lambda ln J) I_{C^-1} (doc/theory.md, Eq. 5).
   * Same lambda, mu as the small-strain law it reduces to.
   */
  class NeoHooke : public Material
  {
  public:
    NeoHooke(double youngs_modulus, double poissons_ratio, double density);

    std::shared_ptr<const Material>
    stiffened(double factor) const override;

    void
    evaluate(const Tensor<2, 3>    &H,
             SymmetricTensor<2, 3> &S,
             SymmetricTensor<4, 3> *C,
             double                *W) const override;
  };
} // namespace flexmbd
