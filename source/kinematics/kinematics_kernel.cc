#include <flexmbd/base/input_error.h>
#include <flexmbd/base/named_choice.h>
#include <flexmbd/kinematics/kinematics_kernel.h>

#include <cmath>

namespace flexmbd
{
  using dealii::SymmetricTensor;
  using dealii::Tensor;

  namespace
  {
    const Tensor<2, 3> identity = dealii::unit_symmetric_tensor<3>();

    // Push-forward of a material tangent, c_ijkl = F_iI F_jJ F_kK F_lL C_IJKL / J (theory Eq. 13).
    SymmetricTensor<4, 3>
    push_forward(const SymmetricTensor<4, 3> &C, const Tensor<2, 3> &F, const double J)
    {
      // Contract one index at a time: 4 x 81 x 3 multiplications instead of 81 x 81.
      double a[3][3][3][3], b[3][3][3][3];
      for (unsigned int I = 0; I < 3; ++I)
        for (unsigned int J_ = 0; J_ < 3; ++J_)
          for (unsigned int K = 0; K < 3; ++K)
            for (unsigned int L = 0; L < 3; ++L)
              a[I][J_][K][L] = C[I][J_][K][L];
      for (unsigned int i = 0; i < 3; ++i)
        for (unsigned int J_ = 0; J_ < 3; ++J_)
          for (unsigned int K = 0; K < 3; ++K)
            for (unsigned int L = 0; L < 3; ++L)
              {
                double s = 0;
                for (unsigned int I = 0; I < 3; ++I)
                  s += F[i][I] * a[I][J_][K][L];
                b[i][J_][K][L] = s;
              }
      for (unsigned int i = 0; i < 3; ++i)
        for (unsigned int j = 0; j < 3; ++j)
          for (unsigned int K = 0; K < 3; ++K)
            for (unsigned int L = 0; L < 3; ++L)
              {
                double s = 0;
                for (unsigned int J_ = 0; J_ < 3; ++J_)
                  s += F[j][J_] * b[i][J_][K][L];
                a[i][j][K][L] = s;
              }
      for (unsigned int i = 0; i < 3; ++i)
        for (unsigned int j = 0; j < 3; ++j)
          for (unsigned int k = 0; k < 3; ++k)
            for (unsigned int L = 0; L < 3; ++L)
              {
                double s = 0;
                for (unsigned int K = 0; K < 3; ++K)
                  s += F[k][K] * a[i][j][K][L];
                b[i][j][k][L] = s;
              }
      SymmetricTensor<4, 3> c;
      for (unsigned int i = 0; i < 3; ++i)
        for (unsigned int j = i; j < 3; ++j)
          for (unsigned int k = 0; k < 3; ++k)
            for (unsigned int l = k; l < 3; ++l)
              {
                double s = 0;
                for (unsigned int L = 0; L < 3; ++L)
                  s += F[l][L] * b[i][j][k][L];
                c[i][j][k][l] = s / J;
              }
      return c;
    }
  } // namespace

  namespace
  {
    constexpr NamedChoices<Formulation, 3> formulation_names{
        {{Formulation::total_lagrangian, "Total Lagrangian"},
         {Formulation::updated_lagrangian, "Updated Lagrangian"},
         {Formulation::geometrically_linear, "Geometrically linear"}}};
  } // namespace

  std::string
  to_string(const Formulation f)
  {
    return choice_name(formulation_names, f);
  }

  Formulation
  parse_formulation(const std::string &name)
  {
    return parse_choice(formulation_names, name);
  }

  std::unique_ptr<KinematicsKernel>
  KinematicsKernel::create(const Formulation formulation)
  {
    switch (formulation)
      {
        case Formulation::total_lagrangian:
          return std::make_unique<TotalLagrangianKernel>();
        case Formulation::updated_lagrangian:
          return std::make_unique<UpdatedLagrangianKernel>();
        default:
          return std::make_unique<GeometricallyLinearKernel>();
      }
  }

  SymmetricTensor<2, 3>
  KinematicsKernel::cauchy_stress(const Material &material, const Tensor<2, 3> &grad_X_u) const
  {
    const Tensor<2, 3>    F = identity + grad_X_u;
    SymmetricTensor<2, 3> S;
    material.evaluate(grad_X_u, S, nullptr, nullptr);
    // sigma = F S F^T / J (theory Eq. 7)
    return dealii::symmetrize(F * Tensor<2, 3>(S) * dealii::transpose(F)) / dealii::determinant(F);
  }

  KernelResponse
  TotalLagrangianKernel::evaluate(const Material     &material,
                                  const Tensor<2, 3> &grad_u,
                                  const Tensor<2, 3> &grad_v,
                                  const double        beta_R,
                                  const bool          need_tangent) const
  {
    KernelResponse        r;
    const Tensor<2, 3>    F = identity + grad_u;
    SymmetricTensor<2, 3> S;
    // The tangent is needed for the viscous stress too.
    const bool want_C = need_tangent || beta_R != 0.0;
    material.evaluate(grad_u, S, want_C ? &r.tangent : nullptr, &r.energy_density);
    r.stress           = F * Tensor<2, 3>(S);
    r.strain_map       = F;
    r.geometric_stress = S;
    if (beta_R != 0.0)
      {
        // Objective rate of Green-Lagrange strain, E_dot = sym(F^T grad v) (theory Eq. 15).
        const SymmetricTensor<2, 3> E_dot = dealii::symmetrize(dealii::transpose(F) * grad_v);
        const SymmetricTensor<2, 3> S_v   = beta_R * (r.tangent * E_dot);
        r.viscous_stress                  = F * Tensor<2, 3>(S_v);
        r.geometric_stress += S_v;
      }
    return r;
  }

  KernelResponse
  UpdatedLagrangianKernel::evaluate(const Material     &material,
                                    const Tensor<2, 3> &grad_x_u,
                                    const Tensor<2, 3> &grad_x_v,
                                    const double        beta_R,
                                    const bool          need_tangent) const
  {
    KernelResponse r;
    // x = X + u gives F^-1 = I - grad_x u (theory Eq. 12).
    const Tensor<2, 3> F_inv = identity - grad_x_u;
    const double       J_inv = dealii::determinant(F_inv);
    if (!(J_inv > 0.0))
      throw SolverError("updated Lagrangian kernel: element inverted (det F <= 0)");
    const Tensor<2, 3>    F = dealii::invert(F_inv);
    const double          J = 1.0 / J_inv;
    SymmetricTensor<2, 3> S;
    SymmetricTensor<4, 3> C;
    const bool            want_C = need_tangent || beta_R != 0.0;
    // F - I = F (I - F^-1) = F grad_x u, free of cancellation for small displacements.
    material.evaluate(F * grad_x_u, S, want_C ? &C : nullptr, &r.energy_density);
    r.energy_density /= J; // per unit current volume, so that W/J dv = W dV
    const SymmetricTensor<2, 3> sigma =
        dealii::symmetrize(F * Tensor<2, 3>(S) * dealii::transpose(F)) / J;
    r.stress           = sigma;
    r.geometric_stress = sigma;
    r.strain_map       = identity;
    if (want_C)
      r.tangent = push_forward(C, F, J);
    if (beta_R != 0.0)
      {
        // Rate of deformation d = sym(grad_x v): the push-forward of E_dot (theory Eq. 15).
        const SymmetricTensor<2, 3> sigma_v = beta_R * (r.tangent * dealii::symmetrize(grad_x_v));
        r.viscous_stress                    = sigma_v;
        r.geometric_stress += sigma_v;
      }
    return r;
  }

  KernelResponse
  GeometricallyLinearKernel::evaluate(const Material     &material,
                                      const Tensor<2, 3> &grad_u,
                                      const Tensor<2, 3> &grad_v,
                                      const double        beta_R,
                                      const bool /*need_tangent*/) const
  {
    KernelResponse r;
    r.tangent                         = material.linear_elasticity_tensor();
    r.strain_map                      = identity;
    const SymmetricTensor<2, 3> eps   = dealii::symmetrize(grad_u);
    const SymmetricTensor<2, 3> sigma = r.tangent * eps;
    r.stress                          = sigma;
    r.energy_density                  = 0.5 * (sigma * eps);
    if (beta_R != 0.0)
      r.viscous_stress = beta_R * (r.tangent * dealii::symmetrize(grad_v));
    return r; // no geometric stiffness in the linear theory
  }

  SymmetricTensor<2, 3>
  GeometricallyLinearKernel::cauchy_stress(const Material     &material,
                                           const Tensor<2, 3> &grad_X_u) const
  {
    return material.linear_elasticity_tensor() * dealii::symmetrize(grad_X_u);
  }

  double
  von_mises_stress(const SymmetricTensor<2, 3> &sigma)
  {
    const SymmetricTensor<2, 3> s = dealii::deviator(sigma);
    return std::sqrt(1.5 * (s * s));
  }
} // namespace flexmbd
