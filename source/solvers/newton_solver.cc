#include <flexmbd/base/wall_clock.h>
#include <flexmbd/solvers/newton_solver.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <limits>

namespace flexmbd
{
  namespace
  {
    // A residual this far below the force scale is round-off: a linear step has converged.
    constexpr double round_off_residual = 1e-13;
    // A correction this far below the increment moves nothing: the iterate has reached the
    // round-off floor of |R| (about cond(K) eps for a slender or very stiff body), so more
    // iterations are idle. Accepted while |R| is within this factor of its tolerance.
    constexpr double round_off_correction      = 1e-9;
    constexpr double round_off_residual_factor = 1e3;
    // A correction at machine precision: nothing moves at all (e.g. every force is itself
    // round-off, as in a free rigid motion, so |R|/scale is meaningless).
    constexpr double machine_correction = 1e-13;
    // Krylov acceleration: the loosest GMRES tolerance (relative to |R|), and the tightest is
    // 1e-5 of it, well above the tangent product's difference error (about 1e-8).
    constexpr double loosest_forcing = 0.1;
  } // namespace

  NewtonSolver::NewtonSolver(const Parameters &parameters, std::ostream &out)
      : parameters(parameters)
      , out(out)
  {
  }

  template <typename VectorType>
  NewtonSolver::Result
  NewtonSolver::solve(const ProblemOver<VectorType> &problem,
                      const VectorType              &layout,
                      const bool                     have_tangent) const
  {
    Result     result;
    VectorType residual(layout), du(layout);
    double     correction = std::numeric_limits<double>::infinity();
    double     previous   = std::numeric_limits<double>::infinity();
    bool       refresh    = parameters.full_newton || !have_tangent;
    // Krylov-accelerated: the renewal rule, and the cost of the tangent being formed (its
    // evaluation, then the solve that factorizes it).
    TangentRenewal *const renewal =
        !parameters.full_newton && parameters.krylov ? problem.renewal : nullptr;
    bool       fresh           = false; // the factorization was formed at this iterate
    double     renewal_seconds = -1.0;  // >= 0: the tangent being formed, not yet factorized
    const auto form_tangent    = [&]() {
      const auto   start = std::chrono::steady_clock::now();
      const double scale = problem.residual(residual, true);
      ++result.tangents;
      fresh           = true;
      renewal_seconds = seconds_since(start);
      return scale;
    };
    const auto direct_correction = [&]() {
      const auto start = std::chrono::steady_clock::now();
      problem.solve(du, residual);
      if (renewal != nullptr)
        {
          if (renewal_seconds >= 0.0)
            renewal->renewed(renewal_seconds + seconds_since(start));
          else
            renewal->direct_solve();
        }
      renewal_seconds = -1.0;
    };
    if (parameters.verbose)
      out << "      iter   |R|/scale     |du|/|du_inc|\n";
    for (unsigned int it = 0;; ++it)
      {
        const bool may_iterate = it < parameters.max_iterations;
        double     scale       = 0.0;
        if (refresh && may_iterate)
          scale = form_tangent();
        else
          scale = problem.residual(residual, false);
        double r          = residual.l2_norm() / std::max(scale, 1e-300);
        result.residual   = r;
        result.iterations = it;
        if (parameters.verbose)
          out << "      " << std::setw(4) << it << "   " << std::scientific << std::setprecision(3)
              << r << "   " << (it == 0 ? 0.0 : correction) << (refresh ? "" : "   (kept tangent)")
              << '\n'
              << std::defaultfloat;
        if (!std::isfinite(r))
          return result;
        if (problem.test)
          {
            const Verdict verdict = problem.test(it, residual, du);
            result.converged      = verdict == Verdict::converged;
            if (verdict != Verdict::iterate || !may_iterate)
              return result;
          }
        const bool residual_ok   = r <= parameters.residual_tolerance;
        const bool correction_ok = it > 0 && correction <= parameters.correction_tolerance;
        if (!problem.test && it >= problem.min_iterations &&
            ((residual_ok && (correction_ok || it == 0)) || r <= round_off_residual ||
             (it > 0 && correction <= round_off_correction &&
              r <= round_off_residual_factor * parameters.residual_tolerance) ||
             (it > 0 && correction <= machine_correction)))
          {
            result.converged = true;
            return result;
          }
        if (!may_iterate)
          return result;
        // Modified Newton: a kept tangent that no longer contracts the residual is renewed
        // here, at the current iterate. The first correction of an increment is allowed to
        // contract poorly (the predictor's error in rotating stiff bars is removed by the
        // second one); it must only not make things worse. Krylov-accelerated: renewed when
        // its extra iterations have cost a renewal, or when a correction did not contract.
        const double allowed    = it == 1 ? 1.0 : parameters.contraction_for_reuse;
        const bool   renew_cost = renewal != nullptr && renewal->due();
        const bool   renew_stall =
            renewal != nullptr ? it > 1 && r > previous : r > allowed * previous;
        if (problem.renew_kept_tangent && !fresh && it > 0 && (renew_cost || renew_stall))
          {
            scale = form_tangent();
            if (parameters.verbose)
              out << "           " << std::scientific << std::setprecision(3)
                  << residual.l2_norm() / std::max(scale, 1e-300) << "   (tangent renewed here)\n"
                  << std::defaultfloat;
          }
        previous = r;
        // GMRES where the correction must be accurate. Where its tolerance would be the loose
        // bound, the residual is already converged and only the correction must be small: the
        // kept factorization's own correction does that for one solve, without GMRES's
        // tangent product.
        const double forcing         = std::clamp(parameters.krylov_forcing *
                                              parameters.residual_tolerance / std::max(r, 1e-300),
                                          loosest_forcing * 1e-5,
                                          loosest_forcing);
        const bool krylov_correction = renewal != nullptr && !fresh && forcing < loosest_forcing &&
                                       !(it == 0 && problem.prescribed_first_correction);
        if (krylov_correction)
          {
            const auto k = KrylovCorrection<VectorType>::solve(
                problem.krylov, residual, du, forcing, parameters.krylov_max_iterations);
            result.krylov_iterations += k.iterations;
            if (parameters.verbose)
              out << "           GMRES: " << k.iterations << " iterations to " << forcing
                  << (k.converged ? "" : ", not reached: tangent renewed here") << '\n';
            if (k.converged)
              renewal->krylov_solve(k.iterations, k.seconds);
            else
              {
                renewal->forced();
                form_tangent();
                direct_correction();
              }
          }
        else
          direct_correction();
        fresh = false;
        problem.update(du);
        correction = du.l2_norm() / std::max(problem.increment_norm(), 1e-300);
        refresh    = parameters.full_newton;
      }
  }

  template NewtonSolver::Result
  NewtonSolver::solve(const Problem &, const dealii::Vector<double> &, bool) const;
  template NewtonSolver::Result
  NewtonSolver::solve(const FieldProblem &, const FieldVector &, bool) const;
} // namespace flexmbd
