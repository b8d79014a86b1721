// Krylov-accelerated modified Newton (doc/theory.md, Sec. 4.3) on a small nonlinear system
// whose Jacobian is known in closed form, R_i(u) = sum_j K_ij u_j + c u_i^3 - f_i:
//  - KrylovCorrection: with the exact Jacobian's inverse as preconditioner GMRES converges in
//    one iteration, and its correction equals the exact Newton step to the difference
//    product's accuracy; with the Jacobian of another point (a kept factorization) it takes
//    more iterations and still reaches its tolerance.
//  - TangentRenewal: renewal once the iterations beyond one per correction add up to the
//    given cost; the measured cost is rank 0's seconds of a renewal over those of one
//    iteration, fixed once measured.
//  - NewtonSolver with Krylov: the solution of full Newton, with fewer tangents than
//    corrections, over a sequence of loads (the factorization kept across solves).

#include <deal.II/lac/full_matrix.h>
#include <deal.II/lac/vector.h>

#include <flexmbd/solvers/krylov_correction.h>
#include <flexmbd/solvers/newton_solver.h>
#include <flexmbd/solvers/tangent_renewal.h>

#include <cmath>
#include <iostream>
#include <sstream>

#include "check.h"

using namespace flexmbd;
using dealii::FullMatrix;
using dealii::Vector;

namespace
{
  constexpr unsigned int n = 12;
  constexpr double       c = 40.0; // cubic stiffening

  // A stiffness of springs in a chain, fixed at one end.
  FullMatrix<double>
  chain()
  {
    FullMatrix<double> K(n, n);
    for (unsigned int i = 0; i < n; ++i)
      {
        K(i, i) = i + 1 < n ? 2.0 : 1.0;
        if (i + 1 < n)
          K(i, i + 1) = K(i + 1, i) = -1.0;
      }
    return K;
  }

  void
  residual_at(const FullMatrix<double> &K,
              const Vector<double>     &f,
              const Vector<double>     &u,
              Vector<double>           &r)
  {
    K.vmult(r, u);
    for (unsigned int i = 0; i < n; ++i)
      r(i) += c * u(i) * u(i) * u(i) - f(i);
  }

  FullMatrix<double>
  jacobian_at(const FullMatrix<double> &K, const Vector<double> &u)
  {
    FullMatrix<double> J(K);
    for (unsigned int i = 0; i < n; ++i)
      J(i, i) += 3.0 * c * u(i) * u(i);
    return J;
  }
} // namespace

int
main(int argc, char **argv)
{
  MPI_Init(&argc, &argv);
  const FullMatrix<double> K = chain();
  Vector<double>           f(n), u(n), r(n);
  for (unsigned int i = 0; i < n; ++i)
    {
      f(i) = 0.01 * (i + 1);
      u(i) = 0.1 * std::sin(0.3 * i);
    }
  residual_at(K, f, u, r);

  // --- KrylovCorrection
  FullMatrix<double>                        kept_inverse;
  KrylovCorrection<Vector<double>>::Problem krylov;
  krylov.trial_residual = [&](const Vector<double> &offset, Vector<double> &residual) {
    Vector<double> trial(u);
    trial += offset;
    residual_at(K, f, trial, residual);
  };
  krylov.precondition = [&](Vector<double> &z, const Vector<double> &v) {
    kept_inverse.vmult(z, v);
  };
  krylov.iterate_norm = [&]() { return u.l2_norm(); };

  FullMatrix<double> J = jacobian_at(K, u);
  Vector<double>     exact(n), minus_r(r);
  minus_r *= -1.0;
  {
    FullMatrix<double> J_inverse(n, n);
    J_inverse.invert(J);
    J_inverse.vmult(exact, minus_r);
    kept_inverse = J_inverse;
  }
  Vector<double> du(n);
  auto           k = KrylovCorrection<Vector<double>>::solve(krylov, r, du, 1e-6, 20);
  test::check_below("exact preconditioner: converged", k.converged ? 0.0 : 1.0, 0.0);
  test::check_close("exact preconditioner: GMRES iterations", k.iterations, 1.0, 0.0);
  Vector<double> error(du);
  error -= exact;
  test::check_below("exact preconditioner: |du - Newton step| / |Newton step|",
                    error.l2_norm() / exact.l2_norm(),
                    1e-6);

  // The Jacobian of another point: more iterations, the tolerance still met (checked on the
  // exact Jacobian, not on GMRES's own estimate).
  Vector<double> elsewhere(u);
  elsewhere *= 2.5;
  kept_inverse.invert(jacobian_at(K, elsewhere));
  k = KrylovCorrection<Vector<double>>::solve(krylov, r, du, 1e-6, 20);
  Vector<double> linear_residual(n);
  J.vmult(linear_residual, du);
  linear_residual += r;
  std::cout << "  kept factorization of another point: " << k.iterations << " iterations\n";
  test::check_below("kept preconditioner: converged", k.converged ? 0.0 : 1.0, 0.0);
  test::check_below("kept preconditioner: more than one iteration", 2.0 - k.iterations, 0.0);
  test::check_below("kept preconditioner: |J du + R| / |R| (asked 1e-6, difference error ~1e-8)",
                    linear_residual.l2_norm() / r.l2_norm(),
                    2e-6);
  k = KrylovCorrection<Vector<double>>::solve(krylov, r, du, 1e-12, 1);
  test::check_below(
      "one iteration allowed, 1e-12 asked: not converged", k.converged ? 1.0 : 0.0, 0.0);

  // --- TangentRenewal
  {
    TangentRenewal given(5.0, MPI_COMM_WORLD);
    given.renewed(1.0);
    given.krylov_solve(3, 0.1); // 2 beyond one
    given.krylov_solve(1, 0.1); // 0
    test::check_below(
        "given cost 5: not due after 2 extra iterations", given.due() ? 1.0 : 0.0, 0.0);
    given.krylov_solve(4, 0.1); // 3 more: 5
    test::check_below("given cost 5: due after 5 extra iterations", given.due() ? 0.0 : 1.0, 0.0);
    given.renewed(1.0);
    test::check_below("renewal resets the price", given.due() ? 1.0 : 0.0, 0.0);
    test::check_close("given cost kept", given.cost_ratio(), 5.0, 0.0);

    TangentRenewal measured(0.0, MPI_COMM_WORLD);
    measured.renewed(0.30);
    for (int i = 0; i < 4; ++i)
      measured.krylov_solve(3, 0.03); // 3 iterations of 0.01 s
    test::check_close(
        "measured: 0.30 s renewal / 0.01 s iteration", measured.cost_ratio(), 30.0, 1e-12);
    measured.renewed(3.0); // a slow renewal later no longer moves it
    test::check_close("measured ratio fixed once measured", measured.cost_ratio(), 30.0, 1e-12);
  }

  // --- NewtonSolver, Krylov against full Newton, over a sequence of loads
  NewtonSolver::Parameters full;
  full.residual_tolerance              = 1e-10;
  full.correction_tolerance            = 1e-10;
  full.verbose                         = true;
  full.max_iterations                  = 25;
  NewtonSolver::Parameters accelerated = full;
  accelerated.full_newton              = false;
  accelerated.krylov                   = true;
  accelerated.krylov_renewal_cost      = 3.0;

  std::ostringstream log;
  const auto         solve_sequence = [&](const NewtonSolver::Parameters &p,
                                  unsigned int                   &tangents,
                                  unsigned int                   &krylov_iterations,
                                  unsigned int                   &iterations) {
    TangentRenewal renewal(p.krylov_renewal_cost, MPI_COMM_WORLD);
    NewtonSolver   newton(p, log);
    u = 0.0;
    FullMatrix<double> factorized(n, n);
    bool               have_tangent = false;
    tangents = krylov_iterations = iterations = 0;
    for (unsigned int step = 1; step <= 6; ++step)
      {
        for (unsigned int i = 0; i < n; ++i)
          f(i) = 0.0005 * step * (i + 1);
        Vector<double>        u_start(u);
        NewtonSolver::Problem problem;
        problem.residual = [&](Vector<double> &residual, const bool assemble) {
          residual_at(K, f, u, residual);
          if (assemble)
            factorized.invert(jacobian_at(K, u));
          return f.l2_norm();
        };
        problem.solve = [&](Vector<double> &d, const Vector<double> &residual) {
          factorized.vmult(d, residual);
          d *= -1.0;
        };
        problem.update         = [&](const Vector<double> &d) { u += d; };
        problem.increment_norm = [&]() {
          Vector<double> d(u);
          d -= u_start;
          return d.l2_norm();
        };
        problem.renewal             = &renewal;
        problem.krylov              = krylov;
        problem.krylov.precondition = [&](Vector<double> &z, const Vector<double> &v) {
          factorized.vmult(z, v);
        };
        const auto result = newton.solve(problem, u, have_tangent);
        have_tangent      = true;
        if (!result.converged)
          return Vector<double>();
        tangents += result.tangents;
        krylov_iterations += result.krylov_iterations;
        iterations += result.iterations;
      }
    return u;
  };
  unsigned int         t_full, k_full, i_full, t_krylov, k_krylov, i_krylov;
  const Vector<double> u_full   = solve_sequence(full, t_full, k_full, i_full);
  const Vector<double> u_krylov = solve_sequence(accelerated, t_krylov, k_krylov, i_krylov);
  std::cout << "  full Newton: " << i_full << " iterations, " << t_full
            << " tangents; Krylov: " << i_krylov << " iterations, " << t_krylov << " tangents, "
            << k_krylov << " GMRES iterations\n";
  test::check_below(
      "both converged", (u_full.size() == n && u_krylov.size() == n) ? 0.0 : 1.0, 0.0);
  if (u_full.size() == n && u_krylov.size() == n)
    {
      Vector<double> d(u_krylov);
      d -= u_full;
      test::check_below(
          "Krylov solution = full Newton's (relative)", d.l2_norm() / u_full.l2_norm(), 1e-8);
    }
  test::check_below(
      "Krylov: fewer tangents than full Newton", double(t_krylov) + 1.0, double(t_full));
  test::check_below("Krylov: GMRES iterations used", 1.0 - k_krylov, 0.0);
  if (test::failures > 0)
    std::cout << log.str();
  const int failed = test::result();
  MPI_Finalize();
  return failed;
}
