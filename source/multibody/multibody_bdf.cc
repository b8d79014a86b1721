#include <deal.II/base/index_set.h>
#include <deal.II/lac/lapack_full_matrix.h>
#include <deal.II/sundials/ida.h>

#include <flexmbd/base/input_error.h>
#include <flexmbd/multibody/multibody_bdf.h>
#include <flexmbd/multibody/rotation.h>

#include <cmath>
#include <sstream>

namespace flexmbd
{
  namespace
  {
    /** Where each part of y lies. */
    struct Layout
    {
      std::vector<unsigned int> q; ///< per body: R (3), p (4), eta (n)
      unsigned int              v = 0, lambda = 0, mu = 0, nu = 0, work = 0, size = 0;

      Layout(const MultibodySystem &s)
      {
        unsigned int o = 0;
        for (const auto &b : s.bodies())
          {
            q.push_back(o);
            o += 7 + b.n_modes();
          }
        v      = o;
        lambda = v + s.n_velocities();
        mu     = lambda + s.n_constraints();
        nu     = mu + s.n_constraints();
        work   = nu + s.bodies().size();
        size   = work + 2;
      }
    };

    std::array<double, 4>
    euler_parameters(const Vector<double> &y, const unsigned int o)
    {
      return {{y[o + 3], y[o + 4], y[o + 5], y[o + 6]}};
    }
  } // namespace

  MultibodyBDF::MultibodyBDF(const MultibodySystem &system, const Parameters &parameters)
      : system(system)
      , p(parameters)
  {
  }

  unsigned int
  MultibodyBDF::run(MultibodyState                                    &state,
                    const double                                       end_time,
                    const std::function<void(const MultibodyState &)> &output)
  {
    const Layout       L(system);
    const auto        &bodies = system.bodies();
    const unsigned int n_v = system.n_velocities(), n_c = system.n_constraints();

    // y0, y0' from the consistent state (the orientations as Euler parameters of A).
    Vector<double> y(L.size), yp(L.size);
    for (unsigned int b = 0; b < bodies.size(); ++b)
      {
        const auto        &A = state.q[b].A;
        const unsigned int o = L.q[b];
        // Shepperd's method is not needed: the frames start near the identity, e0 > 0.
        const double e0    = 0.5 * std::sqrt(std::max(1.0 + A[0][0] + A[1][1] + A[2][2], 1e-300));
        const double ep[4] = {e0,
                              (A[2][1] - A[1][2]) / (4 * e0),
                              (A[0][2] - A[2][0]) / (4 * e0),
                              (A[1][0] - A[0][1]) / (4 * e0)};
        for (unsigned int i = 0; i < 3; ++i)
          y[o + i] = state.q[b].R[i];
        for (unsigned int i = 0; i < 4; ++i)
          y[o + 3 + i] = ep[i];
        for (unsigned int k = 0; k < bodies[b].n_modes(); ++k)
          y[o + 7 + k] = state.q[b].eta[k];
        const unsigned int ov = system.offset(b);
        const auto         G  = rotation::euler_parameter_G({{ep[0], ep[1], ep[2], ep[3]}});
        for (unsigned int i = 0; i < 3; ++i)
          yp[o + i] = state.v[ov + i];
        for (unsigned int j = 0; j < 4; ++j)
          for (unsigned int i = 0; i < 3; ++i)
            yp[o + 3 + j] += 0.5 * G[i][j] * state.v[ov + 3 + i];
        for (unsigned int k = 0; k < bodies[b].n_modes(); ++k)
          yp[o + 7 + k] = state.v[ov + 6 + k];
      }
    for (unsigned int i = 0; i < n_v; ++i)
      {
        y[L.v + i]  = state.v[i];
        yp[L.v + i] = state.a[i];
      }
    for (unsigned int j = 0; j < n_c; ++j)
      y[L.lambda + j] = state.lambda[j];
    y[L.work]      = state.external_work;
    y[L.work + 1]  = state.damping_dissipation;
    yp[L.work]     = system.external_power(state.time, state.q, state.v);
    yp[L.work + 1] = system.damping_power(state.v);

    MultibodySystem::Evaluation eval;
    std::vector<BodyPose>       q = state.q;
    Vector<double>              v(n_v), Bt_mu(n_v), Bt_lambda(n_v), Bv(n_c), Ma(n_v), a(n_v);
    const auto                  unpack = [&](const Vector<double> &Y) {
      for (unsigned int b = 0; b < bodies.size(); ++b)
        {
          const unsigned int o = L.q[b];
          for (unsigned int i = 0; i < 3; ++i)
            q[b].R[i] = Y[o + i];
          q[b].A = rotation::from_euler_parameters(euler_parameters(Y, o));
          for (unsigned int k = 0; k < bodies[b].n_modes(); ++k)
            q[b].eta[k] = Y[o + 7 + k];
        }
      for (unsigned int i = 0; i < n_v; ++i)
        v[i] = Y[L.v + i];
    };

    unsigned int steps    = 0;
    double       last_t   = state.time;
    const auto   residual = [&](const double          t,
                              const Vector<double> &Y,
                              const Vector<double> &Yp,
                              Vector<double>       &F) -> int {
      for (unsigned int i = 0; i < Y.size(); ++i)
        if (!std::isfinite(Y[i]) || !std::isfinite(Yp[i]))
          return 1; // recoverable: IDA cuts the step
      unpack(Y);
      system.evaluate(t, q, v, eval);
      Vector<double> mu(n_c), lambda(n_c);
      for (unsigned int j = 0; j < n_c; ++j)
        {
          mu[j]     = Y[L.mu + j];
          lambda[j] = Y[L.lambda + j];
        }
      eval.B.Tvmult(Bt_mu, mu);
      eval.B.Tvmult(Bt_lambda, lambda);
      for (unsigned int b = 0; b < bodies.size(); ++b)
        {
          const unsigned int o = L.q[b], ov = system.offset(b);
          const auto         e = euler_parameters(Y, o);
          const auto         G = rotation::euler_parameter_G(e);
          for (unsigned int i = 0; i < 3; ++i)
            F[o + i] = Yp[o + i] - v[ov + i] - Bt_mu[ov + i];
          // p' = G^T omega / 2 + 2 G^T (B_pi^T mu) + 2 p nu: Phi_p = B_pi dpi/dp = 2 B_pi G.
          for (unsigned int j = 0; j < 4; ++j)
            {
              double r = Yp[o + 3 + j] - 2.0 * e[j] * Y[L.nu + b];
              for (unsigned int i = 0; i < 3; ++i)
                r -= G[i][j] * (0.5 * v[ov + 3 + i] + 2.0 * Bt_mu[ov + 3 + i]);
              F[o + 3 + j] = r;
            }
          for (unsigned int k = 0; k < bodies[b].n_modes(); ++k)
            F[o + 7 + k] = Yp[o + 7 + k] - v[ov + 6 + k] - Bt_mu[ov + 6 + k];
          F[L.nu + b] = e[0] * e[0] + e[1] * e[1] + e[2] * e[2] + e[3] * e[3] - 1.0;
        }
      for (unsigned int i = 0; i < n_v; ++i)
        a[i] = Yp[L.v + i];
      eval.M.vmult(Ma, a);
      for (unsigned int i = 0; i < n_v; ++i)
        F[L.v + i] = Ma[i] - eval.Q[i] + Bt_lambda[i];
      eval.B.vmult(Bv, v);
      for (unsigned int j = 0; j < n_c; ++j)
        {
          F[L.lambda + j] = Bv[j];
          F[L.mu + j]     = eval.phi[j];
        }
      F[L.work]     = Yp[L.work] - system.external_power(t, q, v);
      F[L.work + 1] = Yp[L.work + 1] - system.damping_power(v);
      return 0;
    };

    // deal.II 9.4 leaves IDA's limit of 500 steps per call in place and calls IDA once per
    // output period: the period is cut into chunks of at most 1 ms, and only every
    // chunks_per_output-th result is passed on.
    const unsigned int chunks_per_output =
        std::max(1u, static_cast<unsigned int>(std::ceil(p.output_interval / 1e-3 - 1e-9)));
    const double chunk = p.output_interval / chunks_per_output;
    using IDA          = dealii::SUNDIALS::IDA<Vector<double>>;
    typename IDA::AdditionalData data(state.time,
                                      end_time,
                                      p.initial_step,
                                      chunk,
                                      1e-14, // minimum step
                                      p.maximum_order,
                                      5, // nonlinear iterations per step
                                      0.0,
                                      p.absolute_tolerance,
                                      p.relative_tolerance,
                                      true,
                                      IDA::AdditionalData::none,
                                      IDA::AdditionalData::none);
    IDA                          ida(data);

    Vector<double> tolerances(L.size);
    for (unsigned int i = 0; i < L.size; ++i)
      tolerances[i] = p.absolute_tolerance;
    for (unsigned int i = L.v; i < L.lambda; ++i)
      tolerances[i] = 1e3 * p.absolute_tolerance; // velocities: about a length per ms
    for (unsigned int i = L.lambda; i < L.work; ++i)
      tolerances[i] = 1e6; // multipliers: out of the error test, loose in Newton's
    dealii::IndexSet differential(L.size);
    differential.add_range(0, L.lambda);
    differential.add_range(L.work, L.size);

    dealii::LAPACKFullMatrix<double> J;
    ida.reinit_vector = [&](Vector<double> &x) { x.reinit(L.size); };
    // IDA's own counters are out of the wrapper's reach: a residual at a new time is a new
    // step (or a retry after a failed one).
    ida.residual =
        [&](const double t, const Vector<double> &Y, const Vector<double> &Yp, Vector<double> &F) {
          if (t != last_t)
            ++steps;
          last_t = t;
          return residual(t, Y, Yp, F);
        };
    ida.differential_components = [&]() { return differential; };
    ida.get_local_tolerances    = [&]() -> Vector<double>    &{ return tolerances; };
    ida.setup_jacobian          = [&](const double          t,
                             const Vector<double> &Y,
                             const Vector<double> &Yp,
                             const double          alpha) -> int {
      Vector<double> F0(L.size), F1(L.size), Y1(Y), Yp1(Yp);
      if (residual(t, Y, Yp, F0) != 0)
        return 1;
      int status = 0;
      J.reinit(L.size, L.size);
      for (unsigned int j = 0; j < L.size; ++j)
        {
          const double eps = 1e-8 * std::max(1.0, std::abs(Y[j]));
          Y1[j] += eps;
          Yp1[j] += alpha * eps;
          status = std::max(status, residual(t, Y1, Yp1, F1));
          Y1[j]  = Y[j];
          Yp1[j] = Yp[j];
          for (unsigned int i = 0; i < L.size; ++i)
            J(i, j) = (F1[i] - F0[i]) / eps;
        }
      if (status != 0)
        return 1;
      try
        {
          J.compute_lu_factorization();
        }
      catch (const dealii::ExceptionBase &)
        {
          return 1; // singular: recoverable, IDA cuts the step (and fails if it keeps on)
        }
      ++jacobians;
      return 0;
    };
    ida.solve_with_jacobian = [&](const Vector<double> &rhs, Vector<double> &dst, const double) {
      dst = rhs;
      J.solve(dst);
      return 0;
    };

    double       expected = state.time;
    unsigned int n_chunks = 0;
    ida.output_step =
        [&](const double t, const Vector<double> &Y, const Vector<double> &Yp, const unsigned int) {
          // deal.II 9.4 only Asserts on IDA's return codes: a failed step shows as a time that
          // falls behind the output times.
          if (std::abs(t - expected) > 1e-6 * chunk + 1e-14)
            {
              std::ostringstream msg;
              msg << "Multibody BDF: IDA failed between t = " << t << " and " << expected
                  << " s (a convergence or error-test failure at the smallest step, or more "
                     "than 500 steps in "
                  << chunk << " s); check the model, or loosen Multibody/Relative tolerance";
              throw SolverError(msg.str());
            }
          expected = t + chunk;
          if (n_chunks++ % chunks_per_output != 0)
            return;
          unpack(Y);
          state.time = t;
          state.q    = q;
          state.v    = v;
          for (unsigned int i = 0; i < n_v; ++i)
            state.a[i] = Yp[L.v + i];
          for (unsigned int j = 0; j < n_c; ++j)
            state.lambda[j] = Y[L.lambda + j];
          state.external_work       = Y[L.work];
          state.damping_dissipation = Y[L.work + 1];
          output(state);
        };
    ida.solve_dae(y, yp);
    return steps;
  }
} // namespace flexmbd
