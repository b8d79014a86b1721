#include <flexmbd/base/checkpoint.h>
#include <flexmbd/base/input_error.h>
#include <flexmbd/multibody/multibody_checkpoint.h>
#include <flexmbd/multibody/multibody_hht.h>
#include <flexmbd/solvers/newton_solver.h>
#include <flexmbd/time_integration/state_guard.h>

#include <cmath>
#include <iostream>
#include <limits>
#include <sstream>

namespace flexmbd
{
  namespace
  {
    /** Solve [M B^T; B 0] [a; lambda] = [f; g]. */
    void
    solve_saddle(const FullMatrix<double> &M,
                 const FullMatrix<double> &B,
                 const Vector<double>     &f,
                 const Vector<double>     &g,
                 Vector<double>           &a,
                 Vector<double>           &lambda)
    {
      const unsigned int               n = M.m(), m = B.m();
      dealii::LAPACKFullMatrix<double> K(n + m, n + m);
      Vector<double>                   x(n + m);
      for (unsigned int i = 0; i < n; ++i)
        {
          for (unsigned int j = 0; j < n; ++j)
            K(i, j) = M(i, j);
          x[i] = f[i];
        }
      for (unsigned int r = 0; r < m; ++r)
        {
          for (unsigned int j = 0; j < n; ++j)
            K(n + r, j) = K(j, n + r) = B(r, j);
          x[n + r] = g[r];
        }
      try
        {
          K.compute_lu_factorization();
        }
      catch (const dealii::ExceptionBase &)
        {
          throw SolverError("Multibody: [M B^T; B 0] is singular at t = 0: the joint equations "
                            "are dependent (the redundancy tolerance is too small to drop them) "
                            "or a body has no mass",
                            SolverFailure::dependent_constraints);
        }
      K.solve(x);
      a.reinit(n);
      lambda.reinit(m);
      for (unsigned int i = 0; i < n; ++i)
        a[i] = x[i];
      for (unsigned int r = 0; r < m; ++r)
        lambda[r] = x[n + r];
    }
  } // namespace

  MultibodyHHT::MultibodyHHT(const MultibodySystem &system, const Parameters &parameters)
      : system(system)
      , p(parameters)
      , beta(0.25 * (1.0 - parameters.alpha) * (1.0 - parameters.alpha))
      , gamma(0.5 - parameters.alpha)
  {
  }

  double
  MultibodyHHT::initialize(MultibodyState &s) const
  {
    MultibodySystem::Evaluation e;
    system.evaluate(s.time, s.q, s.v, e);
    // Initial velocities that the joints do not allow (B v0 + phi_t != 0, phi_t the drivers'
    // rates, Eq. 39) are replaced by their M-orthogonal projection:
    // [M B^T; B 0] [v; mu] = [M v0; -phi_t].
    Vector<double> phi_t, c;
    system.rheonomic_terms(s.time, s.q, s.v, phi_t, c);
    Vector<double> Bv(system.n_constraints());
    e.B.vmult(Bv, s.v);
    Bv += phi_t;
    const double violation = Bv.size() ? Bv.linfty_norm() : 0.0;
    if (violation > 0.0)
      {
        Vector<double> Mv(s.v.size()), mu, minus_phi_t(phi_t);
        e.M.vmult(Mv, s.v);
        minus_phi_t *= -1.0;
        solve_saddle(e.M, e.B, Mv, minus_phi_t, s.v, mu);
        system.evaluate(s.time, s.q, s.v, e);
        system.rheonomic_terms(s.time, s.q, s.v, phi_t, c);
      }
    // The acceleration-level constraint B a = -(dB/dq v) v - 2 (dB/dt) v - phi_tt, the first
    // term by a difference along v, the others from rheonomic_terms().
    Vector<double> g(c);
    g *= -1.0;
    if (s.v.linfty_norm() > 0.0)
      {
        const double                eps = 1e-7 / std::max(1.0, s.v.linfty_norm());
        auto                        q1  = s.q;
        Vector<double>              dz(s.v);
        MultibodySystem::Evaluation e1;
        dz *= eps;
        system.advance(q1, dz);
        system.evaluate(s.time, q1, s.v, e1);
        Vector<double> B0v(g.size()), B1v(g.size());
        e.B.vmult(B0v, s.v);
        e1.B.vmult(B1v, s.v);
        for (unsigned int i = 0; i < g.size(); ++i)
          g[i] -= (B1v[i] - B0v[i]) / eps;
      }
    solve_saddle(e.M, e.B, e.Q, g, s.a, s.lambda);
    return violation;
  }

  void
  MultibodyHHT::residual(const MultibodyState  &s,
                         const double           h,
                         const Vector<double>  &a,
                         const Vector<double>  &lambda,
                         Vector<double>        &r,
                         std::vector<BodyPose> &q,
                         Vector<double>        &v)
  {
    const unsigned int n = system.n_velocities(), m = system.n_constraints();
    Vector<double>     dz(n);
    v.reinit(n);
    for (unsigned int i = 0; i < n; ++i)
      {
        dz[i] = h * s.v[i] + h * h * ((0.5 - beta) * s.a[i] + beta * a[i]);
        v[i]  = s.v[i] + h * ((1.0 - gamma) * s.a[i] + gamma * a[i]);
      }
    q = s.q;
    system.advance(q, dz);
    system.evaluate(s.time + h, q, v, eval, &lambda);
    r.reinit(n + m);
    Vector<double> Ma(n), Bl(n);
    eval.M.vmult(Ma, a);
    eval.B.Tvmult(Bl, lambda);
    for (unsigned int i = 0; i < n; ++i)
      r[i] = Ma[i] + (1.0 + p.alpha) * (Bl[i] - eval.Q[i]) - p.alpha * F_n[i];
    for (unsigned int j = 0; j < m; ++j)
      r[n + j] = eval.phi[j] / (beta * h * h);
  }

  void
  MultibodyHHT::build_matrix(const MultibodyState &s,
                             const double          h,
                             const Vector<double> &a,
                             const Vector<double> &lambda)
  {
    const unsigned int    n = system.n_velocities(), m = system.n_constraints();
    Vector<double>        r0, r1, v;
    std::vector<BodyPose> q;
    residual(s, h, a, lambda, r0, q, v);
    S.reinit(n + m, n + m);
    // The multiplier columns are exact: (1 + alpha) (B^T - dQ/dlambda), with dQ/dlambda the
    // geometric-stiffness forces' (linear in lambda; zero unless a body's stiffening acts as
    // forces, as in an attached frame: a mean-axis body's is part of B).
    FullMatrix<double> dQ_dlambda;
    system.geometric_force_gradient(s.time + h, q, dQ_dlambda);
    for (unsigned int i = 0; i < m; ++i)
      for (unsigned int j = 0; j < n; ++j)
        {
          S(n + i, j) = eval.B(i, j);
          S(j, n + i) = (1.0 + p.alpha) * (eval.B(i, j) - dQ_dlambda(j, i));
        }
    // So are the columns of the frames' translations: M, Q and B do not depend on R or R'
    // (MultibodySystem::evaluate), so a_R enters the dynamic residual through M a alone.
    std::vector<bool> translation(n, false);
    for (unsigned int b = 0; b < system.bodies().size(); ++b)
      for (unsigned int d = 0; d < 3; ++d)
        translation[system.offset(b) + d] = true;
    for (unsigned int j = 0; j < n; ++j)
      if (translation[j])
        for (unsigned int i = 0; i < n; ++i)
          S(i, j) = eval.M(i, j);
    // The other columns of a by forward differences of the residual.
    Vector<double> a1(a);
    for (unsigned int j = 0; j < n; ++j)
      if (!translation[j])
        {
          const double a0  = a1[j];
          const double eps = 1e-6 * std::max(1.0, std::abs(a0));
          a1[j]            = a0 + eps;
          residual(s, h, a1, lambda, r1, q, v);
          a1[j] = a0;
          for (unsigned int i = 0; i < n; ++i)
            S(i, j) = (r1[i] - r0[i]) / eps;
        }
    try
      {
        S.compute_lu_factorization();
      }
    catch (const dealii::ExceptionBase &)
      {
        std::ostringstream msg;
        msg << "Multibody HHT: singular iteration matrix at t = " << s.time + h
            << " s (dependent joint equations: the redundancy tolerance is too small to drop "
               "them)";
        throw SolverError(msg.str(), SolverFailure::dependent_constraints);
      }
    have_matrix = true;
    matrix_h    = h;
    ++factorizations;
  }

  void
  MultibodyHHT::start_step(const MultibodyState &s)
  {
    // [B^T lambda - Q] at the start of the step.
    system.evaluate(s.time, s.q, s.v, eval, &s.lambda);
    F_n.reinit(system.n_velocities());
    eval.B.Tvmult(F_n, s.lambda);
    F_n -= eval.Q;
  }

  std::string
  MultibodyHHT::non_finite_pose(const double                 t,
                                const std::vector<BodyPose> &q,
                                Vector<double>              &v,
                                Vector<double>              &a,
                                Vector<double>              &lambda) const
  {
    std::size_t size = 0;
    for (const auto &pose : q)
      size += 12 + pose.eta.size();
    Vector<double> poses(size);
    std::size_t    o = 0;
    for (const auto &pose : q)
      {
        for (unsigned int i = 0; i < 3; ++i)
          poses[o++] = pose.R[i];
        for (unsigned int i = 0; i < 9; ++i)
          poses[o++] = pose.A[i / 3][i % 3];
        for (unsigned int k = 0; k < pose.eta.size(); ++k)
          poses[o++] = pose.eta[k];
      }
    poison_for_test(t, v);
    return non_finite_state(
        {{"velocity", &v}, {"acceleration", &a}, {"multiplier", &lambda}, {"pose", &poses}});
  }

  void
  MultibodyHHT::save(Checkpoint &c, const MultibodyState &state) const
  {
    multibody_checkpoint::save(c, "state/", state);
    multibody_checkpoint::save(c, "hht/matrix/", matrix_state);
    c.put("hht/counters",
          std::vector<double>{have_matrix ? 1.0 : 0.0,
                              matrix_h,
                              static_cast<double>(last_iterations),
                              static_cast<double>(factorizations),
                              static_cast<double>(iterations)});
  }

  void
  MultibodyHHT::load(const Checkpoint &c, MultibodyState &state)
  {
    multibody_checkpoint::load(c, "state/", state);
    const auto &k = c.get("hht/counters");
    if (k.at(0) != 0.0)
      {
        // The kept iteration matrix, formed again where it was: the same matrix, bit for bit.
        matrix_state = state; // the model's bodies
        multibody_checkpoint::load(c, "hht/matrix/", matrix_state);
        start_step(matrix_state);
        build_matrix(matrix_state, k.at(1), matrix_state.a, matrix_state.lambda);
      }
    have_matrix     = k.at(0) != 0.0;
    matrix_h        = k.at(1);
    last_iterations = static_cast<unsigned int>(k.at(2));
    factorizations  = static_cast<unsigned int>(k.at(3));
    iterations      = static_cast<unsigned int>(k.at(4));
  }

  std::string
  MultibodyHHT::step(MultibodyState &s, const double h)
  {
    const unsigned int n = system.n_velocities(), m = system.n_constraints();
    // What the next step's choice of matrix depends on, as it was before this step: a step
    // that ends on a state that is not finite is not taken, and a restart from the last good
    // state must choose as the uninterrupted run did.
    const unsigned int iterations_before = last_iterations;
    start_step(s);

    NewtonSolver::Parameters np;
    np.max_iterations = p.max_iterations;
    np.full_newton    = false; // the iteration matrix is kept (modified Newton)
    const NewtonSolver    newton(np, std::cout);
    std::vector<BodyPose> q;
    Vector<double>        v;
    for (unsigned int attempt = 0; attempt < 2; ++attempt)
      {
        Vector<double> a(s.a), lambda(s.lambda);
        const bool     fresh = attempt == 1 || !have_matrix || std::abs(matrix_h - h) > 1e-12 * h ||
                           last_iterations > 3;
        if (fresh)
          {
            build_matrix(s, h, a, lambda);
            matrix_state = s;
          }
        // Converged when the estimated error of a, rho/(1 - rho) x the last correction (rho
        // its contraction; at least the correction itself), and the constraint violation at
        // the updated iterate are below the tolerance; failed when the corrections stop
        // contracting (a fresh matrix, or give up).
        double                correction = 0.0, previous = 0.0;
        double                estimate = std::numeric_limits<double>::infinity();
        NewtonSolver::Problem problem;
        problem.renew_kept_tangent = false;
        problem.residual           = [&](Vector<double> &r, bool) {
          residual(s, h, a, lambda, r, q, v);
          return 1.0;
        };
        problem.solve = [&](Vector<double> &x, const Vector<double> &r) {
          x = r;
          S.solve(x);
        };
        problem.update = [&](const Vector<double> &x) {
          double da = 0.0;
          for (unsigned int i = 0; i < n; ++i)
            {
              a[i] -= x[i];
              da = std::max(da, std::abs(x[i]));
            }
          for (unsigned int j = 0; j < m; ++j)
            lambda[j] -= x[n + j];
          ++iterations;
          correction = beta * h * h * da;
        };
        problem.increment_norm = []() { return 1.0; };
        problem.test = [&](const unsigned int it, const Vector<double> &, const Vector<double> &) {
          if (it > 0) // the correction of iteration it - 1
            {
              if (!std::isfinite(correction))
                return NewtonSolver::Verdict::failed;
              const double rho = it > 1 && previous > 0.0 ? correction / previous : 0.0;
              if (it > 2 && rho > 0.9)
                return NewtonSolver::Verdict::failed;
              estimate = correction * std::max(1.0, rho < 1.0 ? rho / (1.0 - rho) : 1e300);
              previous = correction;
            }
          const double violation = eval.phi.size() ? eval.phi.linfty_norm() : 0.0;
          if (estimate <= p.tolerance && violation <= p.tolerance)
            {
              last_iterations = it;
              return NewtonSolver::Verdict::converged;
            }
          return NewtonSolver::Verdict::iterate;
        };
        if (newton.solve(problem, Vector<double>(n + m), true).converged)
          {
            const std::string non_finite = non_finite_pose(s.time + h, q, v, a, lambda);
            if (!non_finite.empty())
              {
                last_iterations = iterations_before;
                return non_finite;
              }
            // The loads' and the drivers' power (the drivers' moments do work on the bodies).
            const double P0 = system.external_power(s.time, s.q, s.v) +
                              system.driver_power(s.time, s.q, s.v, s.lambda);
            const double D0 = system.damping_power(s.v);
            s.q             = q;
            s.v             = v;
            s.a             = a;
            s.lambda        = lambda;
            s.time += h;
            s.external_work += 0.5 * h *
                               (P0 + system.external_power(s.time, s.q, s.v) +
                                system.driver_power(s.time, s.q, s.v, s.lambda));
            s.damping_dissipation += 0.5 * h * (D0 + system.damping_power(s.v));
            return "";
          }
        if (fresh)
          break;
      }
    last_iterations = p.max_iterations;
    std::ostringstream msg;
    msg << "Multibody HHT: Newton did not converge at t = " << s.time + h << " s (step " << h
        << " s)";
    throw SolverError(msg.str());
  }
} // namespace flexmbd
