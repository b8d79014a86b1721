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
                "Frequency/Number of modes must be at least 1 and below half the free DoFs (" +
                    std::to_string(n_free / 2) + ") (got " + std::to_string(p.n_modes) + ")");
    check_input(p.shift_frequency > 0.0,
                "Frequency/Shift frequency must be > 0 (got " + std::to_string(p.shift_frequency) +
                    ")");

    // Excluded DoFs removed: zero rows and columns in M (infinite eigenvalues), a scaled
    // identity in K - sigma M (SaddlePointSolver), which also carries the constraints C phi = 0.
    SparseMatrix<double> M(mass.get_sparsity_pattern());
    M.copy_from(mass);
    for (unsigned int i = 0; i < n; ++i)
      for (auto e = M.begin(i); e != M.end(i); ++e)
        if (constrained[i] || constrained[e->column()])
          e->value() = 0.0;
    // (K - sigma M)^-1 with sigma < 0: definite, also for free bodies.
    const double         sigma = -std::pow(2.0 * M_PI * p.shift_frequency, 2);
    SparseMatrix<double> shifted(stiffness.get_sparsity_pattern());
    shifted.copy_from(stiffness);
    shifted.add(-sigma, M);
    const SaddlePointSolver inverse(shifted, constraints, constrained);

    const unsigned int n_arnoldi = std::min(n_free - 1, std::max(2 * p.n_modes + 1, 20u));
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

    // Ascending, mass-normalized.
    std::vector<unsigned int> order(p.n_modes);
    std::iota(order.begin(), order.end(), 0u);
    std::sort(order.begin(), order.end(), [&](unsigned int a, unsigned int b) {
      return eigenvalues[a].real() < eigenvalues[b].real();
    });
    Vector<double> Mphi(n);
    for (const unsigned int k : order)
      {
        omega_squared.push_back(eigenvalues[k].real());
        Vector<double> phi = vectors[k];
        M.vmult(Mphi, phi);
        phi /= std::sqrt(phi * Mphi);
        modes.push_back(std::move(phi));
      }
  }

  double
  ModalAnalysis::frequency(const unsigned int k) const
  {
    return std::sqrt(std::max(omega_squared[k], 0.0)) / (2.0 * M_PI);
  }
} // namespace flexmbd
