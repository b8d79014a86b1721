// Material laws: tangents against central finite differences of S(E), S = dW/dE against
// finite differences of W, and objectivity (S unchanged when a rotation is superposed).

#include <deal.II/physics/transformations.h>

#include <flexmbd/materials/neo_hooke.h>
#include <flexmbd/materials/st_venant_kirchhoff.h>

#include "check.h"

using namespace dealii;
using namespace flexmbd;

namespace
{
  const Tensor<2, 3> I3 = unit_symmetric_tensor<3>();

  // A deformation with stretch, shear and a large rotation: all tensor slots are exercised.
  Tensor<2, 3>
  sample_F()
  {
    Tensor<2, 3> U;
    U[0][0] = 1.08;
    U[1][1] = 0.95;
    U[2][2] = 1.03;
    U[0][1] = U[1][0] = 0.04;
    U[1][2] = U[2][1] = -0.03;
    U[0][2] = U[2][0]    = 0.02;
    const Tensor<2, 3> R = Physics::Transformations::Rotations::rotation_matrix_3d(
        Tensor<1, 3>({0.3, -0.5, 0.8}) / std::sqrt(0.98), 1.1);
    return R * U;
  }

  // F with C = F^T F = C_0 + 2 dE: F_0 times the stretch of the perturbed C relative to C_0.
  Tensor<2, 3>
  perturbed_F(const Tensor<2, 3> &F0, const SymmetricTensor<2, 3> &dE)
  {
    // Right stretch of the new C via the symmetric square root (spectral decomposition).
    const SymmetricTensor<2, 3> C   = symmetrize(transpose(F0) * F0) + 2.0 * dE;
    const auto                  eig = eigenvectors(C);
    Tensor<2, 3>                U;
    for (const auto &[lambda, n] : eig)
      U += std::sqrt(lambda) * outer_product(n, n);
    return U; // any F with F^T F = C gives the same S
  }

  void
  test_material(const Material &m)
  {
    std::cout << m.name() << '\n';
    const Tensor<2, 3>    F = sample_F();
    SymmetricTensor<2, 3> S;
    SymmetricTensor<4, 3> C;
    double                W;
    m.evaluate(F - I3, S, &C, &W);
    const double h = 1e-6;

    double max_tangent_error = 0, max_stress_error = 0, scale_C = C.norm(), scale_S = S.norm();
    for (unsigned int k = 0; k < 3; ++k)
      for (unsigned int l = k; l < 3; ++l)
        {
          // dE with unit (k,l) and (l,k) entries: d/dE_kl in the symmetric sense.
          SymmetricTensor<2, 3> dE;
          dE[k][l] = (k == l) ? h : 0.5 * h;
          SymmetricTensor<2, 3> Sp, Sm;
          double                Wp, Wm;
          m.evaluate(perturbed_F(F, dE) - I3, Sp, nullptr, &Wp);
          m.evaluate(perturbed_F(F, -dE) - I3, Sm, nullptr, &Wm);
          const SymmetricTensor<2, 3> dS_fd = (Sp - Sm) / (2.0 * h);
          SymmetricTensor<2, 3>       unit;
          unit[k][l]                        = (k == l) ? 1.0 : 0.5;
          const SymmetricTensor<2, 3> dS_an = C * unit;
          max_tangent_error = std::max(max_tangent_error, (dS_fd - dS_an).norm() / scale_C);
          // dW = S : dE
          const double dW_fd = (Wp - Wm) / (2.0 * h);
          const double dW_an = S * unit;
          max_stress_error   = std::max(max_stress_error, std::abs(dW_fd - dW_an) / scale_S);
        }
    test::check_below("tangent vs finite differences of S (relative)", max_tangent_error, 1e-7);
    test::check_below("stress vs finite differences of W (relative)", max_stress_error, 1e-7);

    // Objectivity: F -> Q F leaves S and W unchanged.
    const Tensor<2, 3> Q = Physics::Transformations::Rotations::rotation_matrix_3d(
        Tensor<1, 3>({1.0, 2.0, -2.0}) / 3.0, 2.3);
    SymmetricTensor<2, 3> SQ;
    double                WQ;
    m.evaluate(Q * F - I3, SQ, nullptr, &WQ);
    test::check_below("objectivity: |S(QF) - S(F)| / |S|", (SQ - S).norm() / scale_S, 1e-13);
    test::check_close("objectivity: W(QF)", WQ, W, 1e-13);

    // At F = I the tangent is the small-strain elasticity tensor.
    SymmetricTensor<4, 3> C0;
    m.evaluate(Tensor<2, 3>(), S, &C0, &W);
    test::check_below("tangent at F = I equals lambda I x I + 2 mu II",
                      (C0 - m.linear_elasticity_tensor()).norm() / C0.norm(),
                      1e-14);
    test::check_below("stress free at F = I", S.norm(), 1e-10);
  }
} // namespace

int
main()
{
  test_material(StVenantKirchhoff(70000, 0.29, 7.8e-9));
  test_material(NeoHooke(70000, 0.29, 7.8e-9));
  // Lame constants of the benchmark's material against their definitions.
  const StVenantKirchhoff m(70000, 0.29, 7.8e-9);
  test::check_close("mu = E / (2 (1 + nu))", m.mu(), 70000 / 2.58, 1e-15);
  test::check_close("c_d = sqrt((lambda + 2 mu) / rho) (mm/s)",
                    m.dilatational_wave_speed(),
                    std::sqrt((70000 * 0.29 / (1.29 * 0.42) + 70000 / 1.29) / 7.8e-9),
                    1e-14);
  return test::result();
}
