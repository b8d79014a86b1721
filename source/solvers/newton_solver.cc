#include <flexmbd/solvers/newton_solver.h>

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
    if (parameters.verbose)
      out << "      iter   |R|/scale     |du|/|du_inc|\n";
    for (unsigned int it = 0;; ++it)
      {
        const bool may_iterate = it < parameters.max_iterations;
        double     scale       = problem.residual(residual, refresh && may_iterate);
        result.tangents += (refresh && may_iterate) ? 1 : 0;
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
        // second one); it must only not make things worse.
        const double allowed = it == 1 ? 1.0 : parameters.contraction_for_reuse;
        if (problem.renew_kept_tangent && !refresh && it > 0 && r > allowed * previous)
          {
            scale = problem.residual(residual, true);
            ++result.tangents;
            if (parameters.verbose)
              out << "           " << std::scientific << std::setprecision(3)
                  << residual.l2_norm() / std::max(scale, 1e-300) << "   (tangent renewed here)\n"
                  << std::defaultfloat;
          }
        previous = r;
        problem.solve(du, residual);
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
