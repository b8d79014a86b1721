#pragma once

#include <deal.II/base/symmetric_tensor.h>
#include <deal.II/base/tensor.h>

#include <flexmbd/materials/material.h>

#include <memory>
#include <string>

namespace flexmbd
{
  /** Which kinematic description the continuum uses (doc/theory.md, Sec. 2). */
  enum class Formulation
  {
    total_lagrangian,
    updated_lagrangian,
    geometrically_linear
  };

  /** The formulation's name ("Total Lagrangian"). */
  std::string
  to_string(Formulation f);
  /** The formulation named @p name (one of to_string's). */
  Formulation
  parse_formulation(const std::string &name);

  /**
   * What a kinematics kernel returns at one quadrature point, in the form the assembly needs.
   * With G_i the gradient of a vector shape function (reference gradient for TL and linear,
   * spatial gradient for UL):
   *  - internal force  r_i  = stress : G_i                                   (theory Eq. 10)
   *  - damping force   d_i  = viscous_stress : G_i
   *  - tangent         K_ij = B_i : tangent : B_j + G_i : (G_j geometric_stress)
   *    with B_i = sym(strain_map^T G_i)                                       (theory Eq. 11)
   * all times the kernel's measure (dV for TL, dv for UL).
   */
  struct KernelResponse
  {
    Tensor<2, 3>          stress;           ///< P (TL), sigma (UL and linear)
    Tensor<2, 3>          viscous_stress;   ///< the stiffness-proportional damping stress
    SymmetricTensor<2, 3> geometric_stress; ///< S (TL), sigma (UL), 0 (linear), viscous included
    SymmetricTensor<4, 3> tangent;          ///< C (TL), c (UL), C_0 (linear)
    Tensor<2, 3>          strain_map;       ///< F (TL), I (UL and linear)
    double                energy_density = 0.0; ///< W per unit of the kernel's measure
  };

  /**
   * The constitutive update at a quadrature point for one kinematic description. The
   * kernels see gradients only; the assembly supplies reference or current-configuration
   * gradients as the kernel asks (uses_current_configuration()).
   */
  class KinematicsKernel
  {
  public:
    virtual ~KinematicsKernel() = default;

    /**
     * @param grad_u displacement gradient (w.r.t. X for TL and linear, w.r.t. x for UL)
     * @param grad_v velocity gradient, same reference
     * @param beta_R Rayleigh stiffness coefficient (s); the viscous stress is beta_R times the
     *               tangent applied to the objective strain rate
     */
    virtual KernelResponse
    evaluate(const Material     &material,
             const Tensor<2, 3> &grad_u,
             const Tensor<2, 3> &grad_v,
             double              beta_R,
             bool                need_tangent) const = 0;

    /** Whether gradients and measures are those of the current configuration (UL). */
    virtual bool
    uses_current_configuration() const
    {
      return false;
    }

    /** Cauchy stress from the reference displacement gradient, for output and stations. */
    virtual SymmetricTensor<2, 3>
    cauchy_stress(const Material &material, const Tensor<2, 3> &grad_X_u) const;

    /** The kernel for @p formulation. */
    static std::unique_ptr<KinematicsKernel>
    create(Formulation formulation);
  };

  /** Total Lagrangian: S, E, F over the reference configuration (theory Eqs. 8–11). */
  class TotalLagrangianKernel : public KinematicsKernel
  {
  public:
    KernelResponse
    evaluate(const Material &, const Tensor<2, 3> &, const Tensor<2, 3> &, double, bool)
        const override;
  };

  /**
   * Updated Lagrangian: Cauchy stress and the spatial tangent c = J^-1 F F F F : C over the
   * current configuration (theory Eqs. 12–14). Gradients come from an Eulerian mapping.
   */
  class UpdatedLagrangianKernel : public KinematicsKernel
  {
  public:
    KernelResponse
    evaluate(const Material &, const Tensor<2, 3> &, const Tensor<2, 3> &, double, bool)
        const override;
    bool
    uses_current_configuration() const override
    {
      return true;
    }
  };

  /** Geometrically linear: small strain, sigma = C_0 : eps over the reference configuration. */
  class GeometricallyLinearKernel : public KinematicsKernel
  {
  public:
    KernelResponse
    evaluate(const Material &, const Tensor<2, 3> &, const Tensor<2, 3> &, double, bool)
        const override;
    SymmetricTensor<2, 3>
    cauchy_stress(const Material &material, const Tensor<2, 3> &grad_X_u) const override;
  };

  /** Von Mises equivalent stress sqrt(3/2 s:s) of a Cauchy stress. */
  double
  von_mises_stress(const SymmetricTensor<2, 3> &sigma);
} // namespace flexmbd
