#include <flexmbd/base/input_error.h>
#include <flexmbd/materials/neo_hooke.h>

#include <cmath>

namespace flexmbd
{
  NeoHooke::NeoHooke(const double youngs_modulus, const double poissons_ratio, const double density)
      : Material("Neo-Hookean", youngs_modulus, poissons_ratio, density)
  {
  }

  void
  NeoHooke::evaluate(const Tensor<2, 3>    &H,
                     SymmetricTensor<2, 3> &S,
                     SymmetricTensor<4, 3> *C,
                     double                *W) const
  {
    // J - 1 = tr H + (tr^2 H - tr H^2)/2 + det H, without cancellation for small H.
    const double tr_H = dealii::trace(H);
    const double J_m1 = tr_H + 0.5 * (tr_H * tr_H - dealii::trace(H * H)) + dealii::determinant(H);
    const double J    = 1.0 + J_m1;
    if (!(J > 0.0))
      throw SolverError("neo-Hookean material: det F = " + std::to_string(J) +
                        " <= 0 (element inverted)");
    const SymmetricTensor<2, 3> I = dealii::unit_symmetric_tensor<3>();
    const SymmetricTensor<2, 3> two_E =
        dealii::symmetrize(H + dealii::transpose(H) + dealii::transpose(H) * H);
    const SymmetricTensor<2, 3> C_inv = dealii::invert(I + two_E);
    const double                log_J = std::log1p(J_m1);
    // I - C^-1 = C^-1 (C - I) = C^-1 2E, again without cancellation.
    S = lame_mu * dealii::symmetrize(Tensor<2, 3>(C_inv) * Tensor<2, 3>(two_E)) +
        lame_lambda * log_J * C_inv;
    if (C != nullptr)
      {
        // I_{C^-1}: (C^-1_IK C^-1_JL + C^-1_IL C^-1_JK) / 2, symmetric in both index pairs.
        SymmetricTensor<4, 3> I_Cinv;
        for (unsigned int i = 0; i < 3; ++i)
          for (unsigned int j = i; j < 3; ++j)
            for (unsigned int k = 0; k < 3; ++k)
              for (unsigned int l = k; l < 3; ++l)
                I_Cinv[i][j][k][l] = 0.5 * (C_inv[i][k] * C_inv[j][l] + C_inv[i][l] * C_inv[j][k]);
        *C = lame_lambda * dealii::outer_product(C_inv, C_inv) +
             2.0 * (lame_mu - lame_lambda * log_J) * I_Cinv;
      }
    if (W != nullptr)
      *W = 0.5 * lame_mu * dealii::trace(two_E) - lame_mu * log_J +
           0.5 * lame_lambda * log_J * log_J;
  }

  std::shared_ptr<const Material>
  NeoHooke::stiffened(const double factor) const
  {
    return std::make_shared<NeoHooke>(factor * E, nu, rho);
  }
} // namespace flexmbd
