#pragma once

#include <deal.II/base/symmetric_tensor.h>
#include <deal.II/base/tensor.h>

#include <memory>
#include <string>

namespace flexmbd
{
  using dealii::SymmetricTensor;
  using dealii::Tensor;

  /**
   * A hyperelastic material in material (Lagrangian) form: strain energy W(F) per unit
   * reference volume, second Piola–Kirchhoff stress S = dW/dE and the material tangent
   * C = dS/dE (doc/theory.md, Eqs. 3–6). Kinematics kernels push these forward for the UL form.
   *
   * Elastic constants in the user's consistent units (the examples use MPa and t/mm^3).
   */
  class Material
  {
  public:
    Material(const std::string &name, double youngs_modulus, double poissons_ratio, double density);
    virtual ~Material() = default;

    /** The same law with Young's modulus times @p factor (the same Poisson's ratio and
     *  density): what holds a rigid body's nodes to a rigid motion (SolidModel). */
    virtual std::shared_ptr<const Material>
    stiffened(double factor) const = 0;

    /**
     * Evaluate at the displacement gradient @p H = F - I (given instead of F so that small
     * strains E = (H + H^T + H^T H)/2 are computed without cancellation against I): the
     * stress @p S, and when requested the tangent @p C and the strain energy density @p W.
     * Throws SolverError when det F <= 0 and the model is undefined there (a Newton step too
     * large), so the caller can cut back.
     */
    virtual void
    evaluate(const Tensor<2, 3>    &H,
             SymmetricTensor<2, 3> &S,
             SymmetricTensor<4, 3> *C,
             double                *W) const = 0;

    /** The small-strain elasticity tensor lambda I x I + 2 mu II (the tangent at F = I). */
    SymmetricTensor<4, 3>
    linear_elasticity_tensor() const;

    const std::string &
    name() const
    {
      return material_name;
    }
    double
    density() const
    {
      return rho;
    }
    double
    youngs_modulus() const
    {
      return E;
    }
    double
    poissons_ratio() const
    {
      return nu;
    }
    /** Lame's first parameter lambda = E nu / ((1 + nu)(1 - 2 nu)). */
    double
    lambda() const
    {
      return lame_lambda;
    }
    /** Shear modulus mu = E / (2 (1 + nu)). */
    double
    mu() const
    {
      return lame_mu;
    }
    /** Dilatational wave speed sqrt((lambda + 2 mu) / rho): bounds the explicit step. */
    double
    dilatational_wave_speed() const;

  protected:
    std::string material_name;
    double      E;
    double      nu;
    double      rho;
    double      lame_lambda;
    double      lame_mu;
  };
} // namespace flexmbd
