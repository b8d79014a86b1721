#include <flexmbd/base/input_error.h>
#include <flexmbd/materials/material.h>

#include <cmath>
#include <sstream>

namespace flexmbd
{
  Material::Material(const std::string &name,
                     const double       youngs_modulus,
                     const double       poissons_ratio,
                     const double       density)
      : material_name(name)
      , E(youngs_modulus)
      , nu(poissons_ratio)
      , rho(density)
  {
    std::ostringstream got_E, got_nu, got_rho;
    got_E << E;
    got_nu << nu;
    got_rho << rho;
    check_input(E > 0.0, "Young's modulus must be > 0 (got " + got_E.str() + ")");
    check_input(nu > -1.0 && nu < 0.5,
                "Poisson's ratio must lie in (-1, 0.5) (got " + got_nu.str() + ")");
    check_input(rho > 0.0, "Density must be > 0 (got " + got_rho.str() + ")");
    lame_lambda = E * nu / ((1.0 + nu) * (1.0 - 2.0 * nu));
    lame_mu     = E / (2.0 * (1.0 + nu));
  }

  SymmetricTensor<4, 3>
  Material::linear_elasticity_tensor() const
  {
    const SymmetricTensor<2, 3> I = dealii::unit_symmetric_tensor<3>();
    return lame_lambda * dealii::outer_product(I, I) + 2.0 * lame_mu * dealii::identity_tensor<3>();
  }

  double
  Material::dilatational_wave_speed() const
  {
    return std::sqrt((lame_lambda + 2.0 * lame_mu) / rho);
  }
} // namespace flexmbd
