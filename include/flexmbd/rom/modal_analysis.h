#pragma once

#include <deal.II/lac/sparse_matrix.h>
#include <deal.II/lac/vector.h>

#include <flexmbd/rom/interface_coordinates.h>

#include <string>
#include <vector>

namespace flexmbd
{
  using dealii::Vector;

  /**
   * Eigenfrequencies and mode shapes of K phi = omega^2 M phi (doc/theory.md, Sec. 8): the
   * modes nearest a shift sigma by ARPACK's implicitly restarted Lanczos in shift-invert mode,
   * (K - sigma M)^-1 factorized once by UMFPACK (with constraints: the saddle-point inverse).
   * Constrained DoFs are removed (their rows and columns of K replaced by a scaled identity, of M
   * by zero: their eigenvalues go to infinity). With sigma < 0, K - sigma M is definite even for
   * free bodies and mechanisms, whose rigid modes come out at omega^2 ~ 0.
   */
  class ModalAnalysis
  {
  public:
    struct Parameters
    {
      unsigned int n_modes         = 10;
      double       shift_frequency = 0.0;   ///< sigma = -(2 pi f_s)^2 (Hz); 0: automatic
      double       tolerance       = 1e-10; ///< ARPACK's relative tolerance
    };

    /**
     * Solve for the modes of (@p stiffness, @p mass) with @p constrained DoFs removed and, if
     * given, the linear @p constraints C phi = 0 (fixed interfaces of a Craig–Bampton body).
     */
    ModalAnalysis(const dealii::SparseMatrix<double> &stiffness,
                  const dealii::SparseMatrix<double> &mass,
                  const std::vector<bool>            &constrained,
                  const Parameters                   &parameters,
                  const std::vector<SparseRow>       &constraints = {});

    unsigned int
    n_modes() const
    {
      return omega_squared.size();
    }
    /** omega_k^2 (1/s^2), ascending. */
    double
    eigenvalue(unsigned int k) const
    {
      return omega_squared[k];
    }
    /** f_k = sqrt(max(omega_k^2, 0)) / (2 pi) (Hz). */
    double
    frequency(unsigned int k) const;
    /** phi_k, mass-normalized (phi^T M phi = 1). */
    const Vector<double> &
    mode(unsigned int k) const
    {
      return modes[k];
    }

    /** max_k |K phi_k - omega_k^2 M phi_k| / (omega_max^2 |M phi_k|) (unconstrained only). */
    double
    residual() const
    {
      return largest_residual;
    }

  private:
    double                      largest_residual = 0.0;
    std::vector<double>         omega_squared;
    std::vector<Vector<double>> modes;
  };
} // namespace flexmbd
