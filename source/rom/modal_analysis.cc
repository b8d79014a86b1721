#include <deal.II/lac/arpack_solver.h>
#include <deal.II/lac/solver_control.h>

#include <flexmbd/base/input_error.h>
#include <flexmbd/rom/modal_analysis.h>
#include <flexmbd/rom/saddle_point_solver.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <numeric>

namespace flexmbd
{
  using namespace dealii;

  ModalAnalysis::ModalAnalysis(const SparseMatrix<double>   &stiffness,
                               const SparseMatrix<double>   &mass,
                               const std::vector<bool>      &constrained,
                               const Parameters             &p,
                               const std::vector<SparseRow> &constraints)
  {
    const unsigned int n = stiffness.m();
    const unsigned int n_free =
        std::count(constrained.begin(), constrained.end(), false) - constraints.size();
    check_input(p.n_modes >= 1 && p.n_modes < n_free / 2,
                "the number of modes must be at least 1 and below half the free DoFs (" +
                    std::to_string(n_free / 2) + ") (got " + std::to_string(p.n_modes) + ")");
    check_input(p.shift_frequency >= 0.0,
                "the shift frequency must be >= 0 (got " + std::to_string(p.shift_frequency) + ")");

    // Excluded DoFs removed: zero rows and columns in M (infinite eigenvalues), a scaled
    // identity in K - sigma M (SaddlePointSolver), which also carries the constraints C phi = 0.
    SparseMatrix<double> M(mass.get_sparsity_pattern());
    M.copy_from(mass);
    for (unsigned int i = 0; i < n; ++i)
      for (auto e = M.begin(i); e != M.end(i); ++e)
        if (constrained[i] || constrained[e->column()])
          e->value() = 0.0;
    // One shift-invert Lanczos solve at sigma = -(2 pi f_s)^2 (< 0: K - sigma M definite, also
    // for free bodies): modes nearest sigma, ascending, mass-normalized.
    const auto solve_at = [&](const double shift_frequency) {
      const double         sigma = -std::pow(2.0 * M_PI * shift_frequency, 2);
      SparseMatrix<double> shifted(stiffness.get_sparsity_pattern());
      shifted.copy_from(stiffness);
      shifted.add(-sigma, M);
      const SaddlePointSolver inverse(shifted, constraints, constrained);

      const unsigned int n_arnoldi = std::min(n_free - 1, std::max(3 * p.n_modes + 1, 40u));
      SolverControl      control(std::max(1000u, 50 * p.n_modes), p.tolerance, false, false);
      ArpackSolver::AdditionalData data(
          n_arnoldi, ArpackSolver::WhichEigenvalues::largest_magnitude, true);
      ArpackSolver solver(control, data);
      solver.set_shift(sigma);
      // A start vector without components on the constrained DoFs.
      Vector<double> start(n);
      for (unsigned int i = 0; i < n; ++i)
        if (!constrained[i])
          start[i] = 1.0 + 0.5 * std::sin(12.9898 * i + 78.233);
      solver.set_initial_vector(start);
      std::vector<std::complex<double>> eigenvalues(p.n_modes);
      std::vector<Vector<double>>       vectors(p.n_modes + 1, Vector<double>(n));
      try
        {
          solver.solve(M, M, inverse, eigenvalues, vectors, p.n_modes);
        }
      catch (const std::exception &e)
        {
          throw SolverError(std::string("frequency analysis: ARPACK failed: ") + e.what());
        }
      std::vector<unsigned int> order(p.n_modes);
      std::iota(order.begin(), order.end(), 0u);
      std::sort(order.begin(), order.end(), [&](unsigned int a, unsigned int b) {
        return eigenvalues[a].real() < eigenvalues[b].real();
      });
      omega_squared.clear();
      modes.clear();
      Vector<double> Mphi(n);
      for (const unsigned int k : order)
        {
          omega_squared.push_back(eigenvalues[k].real());
          Vector<double> phi = vectors[k];
          M.vmult(Mphi, phi);
          phi /= std::sqrt(phi * Mphi);
          modes.push_back(std::move(phi));
        }
    };

    if (p.shift_frequency > 0.0)
      solve_at(p.shift_frequency);
    else
      {
        // Automatic shift: the six rigid modes of a free body at sigma = -(2 pi)^2 would
        // dominate (K - sigma M)^-1 by orders of magnitude and ARPACK then accepts
        // unconverged partners of repeated frequencies; a second solve with the shift at a
        // tenth of the highest frequency found is graded gently and converges them all.
        solve_at(1.0);
        solve_at(std::max(1.0, 0.1 * frequency(n_modes() - 1)));
      }

    // Relative residuals |K phi - omega^2 M phi| / (omega_max^2 |M phi|), free DoFs only.
    const double   scale = std::max(std::abs(omega_squared.back()), 1e-300);
    Vector<double> Kphi(n), Mphi(n);
    for (unsigned int k = 0; k < n_modes(); ++k)
      {
        stiffness.vmult(Kphi, modes[k]);
        M.vmult(Mphi, modes[k]);
        for (unsigned int i = 0; i < n; ++i)
          if (constrained[i])
            Kphi[i] = Mphi[i] = 0.0;
        Kphi.add(-omega_squared[k], Mphi);
        // Constrained (fixed-interface) problems carry C^T mu in the residual: project it out
        // by measuring only where no constraint acts is not possible in general, so the
        // residual is reported for unconstrained problems only.
        if (constraints.empty())
          largest_residual = std::max(largest_residual, Kphi.l2_norm() / (scale * Mphi.l2_norm()));
      }
  }

  double
  ModalAnalysis::frequency(const unsigned int k) const
  {
    return std::sqrt(std::max(omega_squared[k], 0.0)) / (2.0 * M_PI);
  }
} // namespace flexmbd
