#include <deal.II/lac/solver_control.h>
#include <deal.II/lac/solver_gmres.h>
#include <deal.II/lac/vector.h>

#include <flexmbd/base/field_vector.h>
#include <flexmbd/base/wall_clock.h>
#include <flexmbd/solvers/krylov_correction.h>

#include <cmath>
#include <limits>

namespace flexmbd
{
  namespace
  {
    /** J w by a one-sided difference of the residual at the iterate. */
    template <typename VectorType>
    struct DifferenceJacobian
    {
      const typename KrylovCorrection<VectorType>::Problem &problem;
      const VectorType                                     &residual;
      double                                                state_rms;
      mutable VectorType                                    offset;

      void
      vmult(VectorType &Jw, const VectorType &w) const
      {
        const double w_norm = w.l2_norm();
        if (w_norm == 0.0)
          {
            Jw = 0.0; // GMRES's first product, with its zero start
            return;
          }
        const double n = static_cast<double>(w.size());
        const double h = std::sqrt(std::numeric_limits<double>::epsilon()) * (1.0 + state_rms) /
                         (w_norm / std::sqrt(n));
        offset.equ(h, w);
        problem.trial_residual(offset, Jw);
        Jw -= residual;
        Jw *= 1.0 / h;
      }
    };

    template <typename VectorType>
    struct KeptFactorization
    {
      const typename KrylovCorrection<VectorType>::Problem &problem;

      void
      vmult(VectorType &z, const VectorType &v) const
      {
        problem.precondition(z, v);
      }
    };
  } // namespace

  template <typename VectorType>
  typename KrylovCorrection<VectorType>::Result
  KrylovCorrection<VectorType>::solve(const Problem     &problem,
                                      const VectorType  &residual,
                                      VectorType        &du,
                                      const double       tolerance,
                                      const unsigned int max_iterations)
  {
    const auto                     start = std::chrono::steady_clock::now();
    Result                         result;
    const double                   n = static_cast<double>(residual.size());
    DifferenceJacobian<VectorType> jacobian{
        problem, residual, problem.iterate_norm() / std::sqrt(n), VectorType(residual)};
    KeptFactorization<VectorType> preconditioner{problem};

    VectorType minus_r(residual);
    minus_r *= -1.0;
    du = 0.0;
    dealii::SolverControl control(max_iterations, tolerance * residual.l2_norm(), false, false);
    typename dealii::SolverGMRES<VectorType>::AdditionalData data;
    data.max_n_tmp_vectors     = max_iterations + 2; // one basis: no restart
    data.right_preconditioning = true;
    dealii::SolverGMRES<VectorType> gmres(control, data);
    try
      {
        gmres.solve(jacobian, du, minus_r, preconditioner);
        result.converged = true;
      }
    catch (const dealii::SolverControl::NoConvergence &)
      {
        result.converged = false;
      }
    result.iterations = control.last_step();
    result.seconds    = seconds_since(start);
    return result;
  }

  template class KrylovCorrection<dealii::Vector<double>>;
  template class KrylovCorrection<FieldVector>;
} // namespace flexmbd
