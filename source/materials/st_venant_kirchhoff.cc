#include <flexmbd/materials/st_venant_kirchhoff.h>

namespace flexmbd
{
  StVenantKirchhoff::StVenantKirchhoff(const double youngs_modulus,
                                       const double poissons_ratio,
                                       const double density)
      : Material("St. Venant-Kirchhoff", youngs_modulus, poissons_ratio, density)
  {
  }

  void
  StVenantKirchhoff::evaluate(const Tensor<2, 3>    &H,
                              SymmetricTensor<2, 3> &S,
                              SymmetricTensor<4, 3> *C,
                              double                *W) const
  {
    const SymmetricTensor<2, 3> I = dealii::unit_symmetric_tensor<3>();
    // Green-Lagrange strain E = (H + H^T + H^T H) / 2 (theory Eq. 2).
    const SymmetricTensor<2, 3> E_gl =
        dealii::symmetrize(H) + 0.5 * dealii::symmetrize(dealii::transpose(H) * H);
    const double tr = dealii::trace(E_gl);
    S               = lame_lambda * tr * I + 2.0 * lame_mu * E_gl;
    if (C != nullptr)
      *C = linear_elasticity_tensor();
    if (W != nullptr)
      *W = 0.5 * lame_lambda * tr * tr + lame_mu * (E_gl * E_gl);
  }

  std::shared_ptr<const Material>
  StVenantKirchhoff::stiffened(const double factor) const
  {
    return std::make_shared<StVenantKirchhoff>(factor * E, nu, rho);
  }
} // namespace flexmbd
