// The geometric stiffness of a reduced body (GeometricStiffness) on the free 10 x 10 x 400 mm
// bar (16 Q2), reduced by Craig–Bampton with its end faces A (x = 0) and B (x = L) as
// interfaces and 10 fixed-interface modes, and held at A in the mean (A's six coordinates
// zero). The reference is the full FE model's tangent at the linear static state of the same
// load: the FE model's own initial-stress stiffness (of its nonlinear strain measure), not
// this class's formula.
//  - axial tip force +-P at B (reaction at A): the first bending frequencies of the reduced
//    model K^ + K^_g(s) against the FE model's within 0.5 %, for tension and compression,
//    and the shift against the FE shift within 2 %;
//  - spin Omega about z through A: centrifugal case w_zz with s = Omega^2 and the hinge force
//    at A; the first bending frequencies against the FE model within 0.5 %, and their rise
//    against Euler-Bernoulli theory (Southwell's coefficient 1.193 for small Omega) within
//    0.5 %, at Omega = 0.1 and 1 x the non-rotating frequency;
//  - the K_g,k are symmetric; the relieved static displacements carry no rigid-body part.

#include <deal.II/base/mpi.h>
#include <deal.II/lac/lapack_full_matrix.h>

#include <flexmbd/rom/craig_bampton.h>
#include <flexmbd/rom/geometric_stiffness.h>
#include <flexmbd/rom/modal_analysis.h>
#include <flexmbd/rom/saddle_point_solver.h>

#include <algorithm>

#include "check.h"
#include "free_bar.h"

using namespace dealii;
using namespace flexmbd;

namespace
{
  /** Lowest @p count eigenvalues of (K, M) over the coordinates 6.. (A's six held). */
  std::vector<double>
  held_eigenvalues(const FullMatrix<double> &K, const FullMatrix<double> &M, unsigned int count)
  {
    const unsigned int       m = K.m() - 6;
    LAPACKFullMatrix<double> A(m, m), B(m, m);
    for (unsigned int i = 0; i < m; ++i)
      for (unsigned int j = 0; j < m; ++j)
        {
          A(i, j) = K(6 + i, 6 + j);
          B(i, j) = M(6 + i, 6 + j);
        }
    std::vector<Vector<double>> vectors(m, Vector<double>(m));
    A.compute_generalized_eigenvalues_symmetric(B, vectors);
    std::vector<double> lambda;
    for (unsigned int i = 0; i < m; ++i)
      lambda.push_back(A.eigenvalue(i).real());
    std::sort(lambda.begin(), lambda.end());
    lambda.resize(count);
    return lambda;
  }
} // namespace

int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  test::FreeBar                    bar;
  const double                     E = bar.E, a = bar.a, L = bar.L, rho = bar.rho;
  SolidModel                      &model = *bar.model;
  const unsigned int               n     = model.n_dofs();
  const SparseMatrix<double>      &M     = model.serial_mass();
  const std::vector<bool>          none(n, false);
  SparseMatrix<double>             K0(bar.K->get_sparsity_pattern()); // last_tangent() changes
  K0.copy_from(*bar.K);

  const std::vector<InterfaceCoordinates> interfaces = {InterfaceCoordinates(*bar.face_A),
                                                        InterfaceCoordinates(*bar.face_B)};
  CraigBampton::Parameters                cp;
  cp.n_normal_modes = 10;
  const CraigBampton          rom(K0, M, none, interfaces, cp);
  std::vector<Vector<double>> basis;
  for (unsigned int k = 0; k < rom.size(); ++k)
    basis.push_back(rom.basis_vector(k));
  const GeometricStiffness stiffening(model, 1, K0, none, interfaces, basis);
  const auto              &names = stiffening.case_names();
  test::check_close("load cases (6 centrifugal + 6 per interface)", names.size(), 18, 0);
  const auto case_of = [&](const std::string &name) {
    return std::find(names.begin(), names.end(), name) - names.begin();
  };

  // Symmetry, and no rigid part in the static responses.
  double asymmetry = 0.0, largest = 0.0;
  for (const auto &Kk : stiffening.matrices())
    for (unsigned int i = 0; i < Kk.m(); ++i)
      for (unsigned int j = 0; j < Kk.n(); ++j)
        {
          asymmetry = std::max(asymmetry, std::abs(Kk(i, j) - Kk(j, i)));
          largest   = std::max(largest, std::abs(Kk(i, j)));
        }
  test::check_below("K_g,k asymmetry / largest entry", asymmetry / largest, 1e-12);
  {
    Vector<double> Mu(n);
    const auto     layout = model.nodal_layout();
    double         worst  = 0.0;
    for (unsigned int k = 0; k < names.size(); ++k)
      {
        M.vmult(Mu, stiffening.displacement(k));
        double s = 0.0, norm = 0.0;
        for (unsigned int d = 0; d < n; ++d)
          norm += std::abs(Mu[d]);
        // the x translation's share: the sum of (M u) over the x DoFs
        for (unsigned int d = 0; d < n; ++d)
          if (layout.component[d] == 0)
            s += Mu[d];
        worst = std::max(worst, std::abs(s) / norm);
      }
    test::check_below("relieved responses: x momentum / |M u|", worst, 1e-10);
  }

  const auto frequencies_fe = [&](const Vector<double> &f, const double scale) {
    // The FE static state of load f held at A, then the tangent there: K + the FE model's
    // initial-stress stiffness of that state.
    std::vector<SparseRow> held;
    for (unsigned int k = 0; k < 6; ++k)
      held.push_back(interfaces[0].row(k));
    Vector<double> u(n), v(n), load(f);
    load *= scale;
    if (scale != 0.0)
      SaddlePointSolver(K0, held, none).solve(load, Vector<double>(6), u);
    SystemForces        forces;
    TangentCoefficients stiffness_only{0.0, 0.0, 1.0};
    model.evaluate(0.0, serial_field(u), serial_field(v), forces, &stiffness_only);
    ModalAnalysis::Parameters mp;
    mp.n_modes = 4;
    const SerialMatrix  K(model.last_tangent());
    const ModalAnalysis modes(K.matrix(), M, none, mp, held);
    return std::vector<double>{modes.eigenvalue(0), modes.eigenvalue(1)};
  };
  const auto frequencies_rom = [&](const std::vector<double> &s) {
    FullMatrix<double> K = rom.reduced_stiffness();
    for (unsigned int c = 0; c < s.size(); ++c)
      K.add(s[c], stiffening.matrices()[c]); // K^ + sum_c s_c K^_g,c
    return held_eigenvalues(K, rom.reduced_mass(), 2);
  };

  // 1. Axial tip force: the conjugate load of B's t_x, P = +-0.5 of the Euler load of the
  //    cantilever, pi^2 EI / (4 L^2).
  const double   I       = a * a * a * a / 12.0;
  const double   P_euler = M_PI * M_PI * E * I / (4 * L * L);
  Vector<double> tip_load(n);
  for (const auto &[dof, w] : interfaces[1].row(0))
    tip_load[dof] += w;
  const auto fe0  = frequencies_fe(tip_load, 0.0);
  const auto rom0 = frequencies_rom(std::vector<double>(names.size(), 0.0));
  test::check_close("unloaded first bending omega^2: reduced vs FE", rom0[0], fe0[0], 2e-3);
  for (const double sign : {1.0, -1.0})
    {
      const double        P = 0.5 * sign * P_euler;
      std::vector<double> s(names.size(), 0.0);
      s[case_of("B_Fx")]    = P;
      s[case_of("A_Fx")]    = -P;
      const auto        fe  = frequencies_fe(tip_load, P);
      const auto        red = frequencies_rom(s);
      const std::string tag = sign > 0 ? "tension" : "compression";
      for (unsigned int k = 0; k < 2; ++k)
        {
          test::check_close(tag + " 0.5 P_Euler, bending " + std::to_string(k + 1) +
                                ": omega reduced vs FE",
                            std::sqrt(red[k]),
                            std::sqrt(fe[k]),
                            5e-3);
          test::check_close(tag + " shift of omega^2, bending " + std::to_string(k + 1) +
                                ": reduced vs FE",
                            red[k] - rom0[k],
                            fe[k] - fe0[k],
                            2e-2);
        }
    }

  // 2. Spin Omega about z through A (flapwise bending along z is a cantilever's, no
  //    centrifugal softening): s_zz = Omega^2, and the hinge's centripetal force at A.
  const double   omega_0 = std::sqrt(fe0[0]);
  const double   m_bar   = rho * a * a * L;
  Vector<double> centrifugal(n); // rho (x, y, 0): the load of Omega = 1
  {
    Vector<double> field(n);
    const auto     layout = model.nodal_layout();
    for (unsigned int d = 0; d < n; ++d)
      if (layout.component[d] < 2)
        field[d] = layout.position[d][layout.component[d]];
    M.vmult(centrifugal, field);
  }
  // Euler-Bernoulli's (omega^2 - omega_0^2) / Omega^2 of the uniform cantilever, from a 1D
  // Hermite beam model (40 elements, converged to 1e-5): Southwell's coefficient 1.1934 as
  // Omega -> 0, 1.1802 at Omega = omega_0 (the mode stiffens less than Rayleigh's quotient).
  for (const auto &[ratio, southwell] : {std::pair{0.1, 1.1934}, std::pair{1.0, 1.1802}})
    {
      const double        Omega = ratio * omega_0;
      std::vector<double> s(names.size(), 0.0);
      s[case_of("w_zz")]    = Omega * Omega;
      s[case_of("A_Fx")]    = -m_bar * Omega * Omega * L / 2;
      const auto        red = frequencies_rom(s);
      const auto        fe  = frequencies_fe(centrifugal, Omega * Omega);
      const std::string tag = "spin Omega = " + std::to_string(ratio) + " omega_0";
      // The two lowest are the y and z bending modes, stiffened alike (softening, which only
      // the y mode has, is a term of the multibody equations, not of K_g).
      for (unsigned int k = 0; k < 2; ++k)
        test::check_close(tag + ", bending " + std::to_string(k + 1) + ": omega reduced vs FE",
                          std::sqrt(red[k]),
                          std::sqrt(fe[k]),
                          5e-3);
      test::check_close(tag + ": (omega^2 - omega_0^2) / Omega^2, reduced vs beam theory",
                        (red[0] - rom0[0]) / (Omega * Omega),
                        southwell,
                        5e-3);
      test::check_close(tag + ": the same, FE vs beam theory",
                        (fe[0] - fe0[0]) / (Omega * Omega),
                        southwell,
                        5e-3);
    }
  return test::result();
}
