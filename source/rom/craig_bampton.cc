#include <flexmbd/base/input_error.h>
#include <flexmbd/rom/craig_bampton.h>
#include <flexmbd/rom/modal_analysis.h>
#include <flexmbd/rom/orthonormal_modes.h>
#include <flexmbd/rom/saddle_point_solver.h>

#include <algorithm>
#include <cmath>

namespace flexmbd
{
  using namespace dealii;

  CraigBampton::CraigBampton(const SparseMatrix<double>              &K,
                             const SparseMatrix<double>              &M,
                             const std::vector<bool>                 &excluded,
                             const std::vector<InterfaceCoordinates> &interfaces,
                             const Parameters                        &p)
  {
    check_input(!interfaces.empty(), "a reduced body needs at least one interface");
    std::vector<SparseRow> rows;
    for (const auto &face : interfaces)
      for (unsigned int k = 0; k < 6; ++k)
        rows.push_back(face.row(k));
    const unsigned int n = K.m(), b = rows.size();

    // Static constraint modes: one factorization, b solves.
    const SaddlePointSolver statics(K, rows, excluded);
    for (unsigned int j = 0; j < b; ++j)
      {
        Vector<double> unit(b), psi;
        unit[j] = 1.0;
        statics.solve(Vector<double>(n), unit, psi);
        constraint_modes.push_back(std::move(psi));
      }

    // Fixed-interface normal modes.
    if (p.n_normal_modes > 0)
      {
        ModalAnalysis::Parameters mp;
        mp.n_modes         = p.n_normal_modes;
        mp.shift_frequency = p.shift_frequency;
        const ModalAnalysis fixed(K, M, excluded, mp, rows);
        for (unsigned int k = 0; k < fixed.n_modes(); ++k)
          {
            normal_modes.push_back(fixed.mode(k));
            fixed_frequencies.push_back(fixed.frequency(k));
          }
      }
    basis = constraint_modes;
    basis.insert(basis.end(), normal_modes.begin(), normal_modes.end());

    // Reduced matrices over T = [Psi Phi].
    const unsigned int m = basis.size();
    M_hat.reinit(m, m);
    K_hat.reinit(m, m);
    Vector<double> Mt(n), Kt(n);
    for (unsigned int j = 0; j < m; ++j)
      {
        M.vmult(Mt, basis[j]);
        K.vmult(Kt, basis[j]);
        for (unsigned int i = 0; i < m; ++i)
          {
            M_hat(i, j) = basis[i] * Mt;
            K_hat(i, j) = basis[i] * Kt;
          }
      }
    for (unsigned int i = 0; i < m; ++i)
      for (unsigned int j = 0; j < i; ++j)
        {
          // Symmetric up to round-off: make it exactly so for the eigensolver.
          M_hat(i, j) = M_hat(j, i) = 0.5 * (M_hat(i, j) + M_hat(j, i));
          K_hat(i, j) = K_hat(j, i) = 0.5 * (K_hat(i, j) + K_hat(j, i));
        }

    // Orthonormalization: K^ q = lambda M^ q, q^T M^ q = 1.
    orthonormal_modes(K_hat, M_hat, lambda, Q);
  }

  double
  CraigBampton::modal_frequency(const unsigned int k) const
  {
    return std::sqrt(std::max(lambda[k], 0.0)) / (2.0 * M_PI);
  }

  Vector<double>
  CraigBampton::modal_shape(const unsigned int k) const
  {
    Vector<double> u(basis[0].size());
    for (unsigned int i = 0; i < basis.size(); ++i)
      u.add(Q(i, k), basis[i]);
    return u;
  }
} // namespace flexmbd
