#pragma once

#include <deal.II/base/tensor.h>
#include <deal.II/lac/full_matrix.h>

#include <flexmbd/materials/material.h>

#include <array>

namespace flexmbd
{
  /**
   * The stiffness of a rigid body's one remaining deformation (doc/theory.md Sec. 3.1): its
   * nodes follow four masters, so its displacement gradient H = sum_k u_k (x) g_k is the same
   * everywhere (g_k = grad lambda_k, the gradients of the barycentric coordinates), and its
   * cells' strain energy is V W(H), V its volume and W the (stiffened) material's energy
   * density. Its Hessian by the twelve master displacements u_k is
   *
   *   K_(kc),(ld) = V [ w_g delta_cd g_k . S g_l + w_m (F (C : sym(F^T (e_d (x) g_l))) g_k)_c ]
   *
   * with the weights of the tangent's material (w_m) and geometric (w_g) parts. It is what the
   * body's cells would give condensed on the masters, T^T K_cells T, without forming it.
   */
  class HomogeneousStrain
  {
  public:
    HomogeneousStrain(const Material                    &stiffened,
                      double                             volume,
                      const std::array<Tensor<1, 3>, 4> &gradients);

    /** The 12 x 12 Hessian at @p u, its material part weighted by @p material_weight and its
     *  geometric (initial stress) part by @p geometric_weight. */
    dealii::FullMatrix<double>
    tangent(const std::array<double, 12> &u, double material_weight, double geometric_weight) const;

  private:
    /** H = F - I at the masters' displacements @p u (x, y, z of each master). */
    Tensor<2, 3>
    displacement_gradient(const std::array<double, 12> &u) const;

    const Material             &material;
    double                      V;
    std::array<Tensor<1, 3>, 4> g;
  };
} // namespace flexmbd
