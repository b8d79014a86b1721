#include <flexmbd/body/homogeneous_strain.h>

namespace flexmbd
{
  using namespace dealii;

  HomogeneousStrain::HomogeneousStrain(const Material                    &stiffened,
                                       const double                       volume,
                                       const std::array<Tensor<1, 3>, 4> &gradients)
      : material(stiffened)
      , V(volume)
      , g(gradients)
  {
  }

  Tensor<2, 3>
  HomogeneousStrain::displacement_gradient(const std::array<double, 12> &u) const
  {
    Tensor<2, 3> H;
    for (unsigned int k = 0; k < 4; ++k)
      for (unsigned int c = 0; c < 3; ++c)
        for (unsigned int d = 0; d < 3; ++d)
          H[c][d] += u[3 * k + c] * g[k][d];
    return H;
  }

  FullMatrix<double>
  HomogeneousStrain::tangent(const std::array<double, 12> &u,
                             const double                  material_weight,
                             const double                  geometric_weight) const
  {
    const Tensor<2, 3>    H = displacement_gradient(u);
    Tensor<2, 3>          F = H;
    SymmetricTensor<2, 3> S;
    SymmetricTensor<4, 3> C;
    material.evaluate(H, S, &C, nullptr);
    for (unsigned int d = 0; d < 3; ++d)
      F[d][d] += 1.0;
    FullMatrix<double> K(12, 12);
    for (unsigned int l = 0; l < 4; ++l)
      for (unsigned int d = 0; d < 3; ++d)
        {
          // The change of the first Piola stress P = F S for the motion of master l along e_d.
          Tensor<2, 3> dF;
          dF[d]                          = g[l];
          const SymmetricTensor<2, 3> dE = symmetrize(transpose(F) * dF);
          const Tensor<2, 3>          dP =
              geometric_weight * dF * Tensor<2, 3>(S) + material_weight * F * Tensor<2, 3>(C * dE);
          for (unsigned int k = 0; k < 4; ++k)
            {
              const Tensor<1, 3> column = dP * g[k];
              for (unsigned int c = 0; c < 3; ++c)
                K(3 * k + c, 3 * l + d) = V * column[c];
            }
        }
    return K;
  }
} // namespace flexmbd
