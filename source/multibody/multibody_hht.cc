#include <flexmbd/base/input_error.h>
#include <flexmbd/multibody/multibody_hht.h>

#include <cmath>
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
      K.compute_lu_factorization();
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

  void
  MultibodyHHT::initialize(MultibodyState &s) const
  {
    MultibodySystem::Evaluation e;
    system.evaluate(s.time, s.q, s.v, e);
    // The acceleration-level constraint B a = -B' v, B' v by a difference along v.
    Vector<double> g(system.n_constraints());
    if (s.v.linfty_norm() > 0.0)
      {
        const double                eps = 1e-7 / std::max(1.0, s.v.linfty_norm());
        auto                        q1  = s.q;
        Vector<double>              dz(s.v);
        MultibodySystem::Evaluation e1;
        dz *= eps;
        system.advance(q1, dz);
        system.evaluate(s.time, q1, s.v, e1);
        Vector<double> Bv(g.size()), B1v(g.size());
        e.B.vmult(Bv, s.v);
        e1.B.vmult(B1v, s.v);
        for (unsigned int i = 0; i < g.size(); ++i)
          g[i] = -(B1v[i] - Bv[i]) / eps;
      }
    solve_saddle(e.M, e.B, e.Q, g, s.a, s.lambda);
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
    system.evaluate(s.time + h, q, v, eval);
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
    for (unsigned int i = 0; i < m; ++i)
      for (unsigned int j = 0; j < n; ++j)
        {
          S(n + i, j) = eval.B(i, j);
          S(j, n + i) = (1.0 + p.alpha) * eval.B(i, j);
        }
    Vector<double> a1(a);
    for (unsigned int j = 0; j < n; ++j)
      {
        const double eps = 1e-6 * std::max(1.0, std::abs(a[j]));
        a1[j]            = a[j] + eps;
        residual(s, h, a1, lambda, r1, q, v);
        a1[j] = a[j];
        for (unsigned int i = 0; i < n; ++i)
          S(i, j) = (r1[i] - r0[i]) / eps;
      }
    S.compute_lu_factorization();
    have_matrix = true;
    matrix_h    = h;
    ++factorizations;
  }

  void
  MultibodyHHT::step(MultibodyState &s, const double h)
  {
    const unsigned int n = system.n_velocities(), m = system.n_constraints();
    // [B^T lambda - Q] at the start of the step.
    system.evaluate(s.time, s.q, s.v, eval);
    F_n.reinit(n);
    eval.B.Tvmult(F_n, s.lambda);
    F_n -= eval.Q;

    Vector<double>        r, x(n + m), v;
    std::vector<BodyPose> q;
    for (unsigned int attempt = 0; attempt < 2; ++attempt)
      {
        Vector<double> a(s.a), lambda(s.lambda);
        const bool     fresh = attempt == 1 || !have_matrix || std::abs(matrix_h - h) > 1e-12 * h ||
                           last_iterations > 3;
        if (fresh)
          build_matrix(s, h, a, lambda);
        double previous = 0.0;
        bool   ok       = false;
        for (unsigned int it = 0; it < p.max_iterations; ++it)
          {
            residual(s, h, a, lambda, r, q, v);
            x = r;
            S.solve(x);
            double da = 0.0;
            for (unsigned int i = 0; i < n; ++i)
              {
                a[i] -= x[i];
                da = std::max(da, std::abs(x[i]));
              }
            for (unsigned int j = 0; j < m; ++j)
              lambda[j] -= x[n + j];
            ++iterations;
            const double correction = beta * h * h * da;
            const double violation  = eval.phi.size() ? eval.phi.linfty_norm() : 0.0;
            if (!std::isfinite(correction))
              break;
            if (correction <= p.tolerance && violation <= 10.0 * p.tolerance)
              {
                last_iterations = it + 1;
                ok              = true;
                break;
              }
            if (it > 1 && correction > 0.9 * previous)
              break; // not contracting: a fresh matrix, or give up
            previous = correction;
          }
        if (ok)
          {
            residual(s, h, a, lambda, r, q, v);
            const double P0 = system.external_power(s.time, s.q, s.v);
            const double D0 = system.damping_power(s.v);
            s.q             = q;
            s.v             = v;
            s.a             = a;
            s.lambda        = lambda;
            s.time += h;
            s.external_work += 0.5 * h * (P0 + system.external_power(s.time, s.q, s.v));
            s.damping_dissipation += 0.5 * h * (D0 + system.damping_power(s.v));
            return;
          }
        if (fresh)
          break;
      }
    last_iterations = p.max_iterations;
    std::ostringstream msg;
    msg << "Multibody HHT: Newton did not converge at t = " << s.time + h << " s (step " << h
        << " s); try a smaller Time step size";
    throw SolverError(msg.str());
  }
} // namespace flexmbd
