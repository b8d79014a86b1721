// LinearSolver's Type::automatic (ctest runs this on 2 ranks), on a distributed tridiagonal
// matrix (2 on the diagonal, -1 beside it, rows split evenly over the ranks):
//  - the rule: KLU below LinearSolver::automatic_mumps_rows (10000) rows, MUMPS from there;
//    the three-bar's default mesh (5265 rows) takes KLU, its 2 x 2 section (14625) MUMPS;
//  - 5265 rows on the ranks: KLU chosen (as the default three-bar on 2 ranks), named so by
//    type() and describe() ("Automatic: KLU (5265 rows, ..., 2 MPI ranks)");
//  - 14625 rows: MUMPS;
//  - a type that is set is kept (KLU at 14625 rows) and describe() is its bare name;
//  - each solves A x = b to 1e-9 of the exact x (x_i = sin(i), b = A x formed row by row).

#include <deal.II/base/index_set.h>
#include <deal.II/base/mpi.h>
#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/trilinos_sparse_matrix.h>

#include <flexmbd/solvers/linear_solver.h>

#include <cmath>
#include <string>

#include "check.h"

using namespace dealii;
using flexmbd::LinearSolver;

namespace
{
  const MPI_Comm comm = MPI_COMM_WORLD;

  bool
  on_root()
  {
    return Utilities::MPI::this_mpi_process(comm) == 0;
  }

  /** Solve with a tridiagonal matrix of @p n rows; the solver's type and the largest error. */
  LinearSolver::Type
  solve_tridiagonal(const unsigned int       n,
                    const LinearSolver::Type type,
                    std::string             &description,
                    double                  &error)
  {
    const unsigned int ranks = Utilities::MPI::n_mpi_processes(comm);
    const unsigned int rank  = Utilities::MPI::this_mpi_process(comm);
    IndexSet           owned(n);
    owned.add_range(n * rank / ranks, n * (rank + 1) / ranks);
    DynamicSparsityPattern dsp(n, n, owned);
    for (const auto i : owned)
      for (unsigned int j = (i > 0 ? i - 1 : 0); j <= std::min<unsigned int>(i + 1, n - 1); ++j)
        dsp.add(i, j);
    TrilinosWrappers::SparseMatrix A;
    A.reinit(owned, owned, dsp, comm);
    flexmbd::FieldVector x(owned, comm), b(owned, comm);
    const auto           exact = [](const unsigned int i) { return std::sin(double(i)); };
    for (const auto i : owned)
      {
        A.set(i, i, 2.0);
        double bi = 2.0 * exact(i);
        if (i > 0)
          {
            A.set(i, i - 1, -1.0);
            bi -= exact(i - 1);
          }
        if (i + 1 < n)
          {
            A.set(i, i + 1, -1.0);
            bi -= exact(i + 1);
          }
        b(i) = bi;
      }
    A.compress(VectorOperation::insert);

    LinearSolver::Parameters parameters;
    parameters.type = type;
    LinearSolver solver(parameters);
    solver.choose(A);
    description = solver.describe();
    solver.factorize(A);
    solver.solve(x, b);
    double largest = 0.0;
    for (const auto i : owned)
      largest = std::max(largest, std::abs(x(i) - exact(i)));
    error = Utilities::MPI::max(largest, comm);
    return solver.type();
  }

  void
  check_type(const std::string &what, const LinearSolver::Type type, LinearSolver::Type expected)
  {
    test::check_close(what + " (" + LinearSolver::name(type) + ", expected " +
                          LinearSolver::name(expected) + ")",
                      type == expected ? 1.0 : 0.0,
                      1.0,
                      0.0);
  }
} // namespace

int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  using Type               = LinearSolver::Type;
  const unsigned int ranks = Utilities::MPI::n_mpi_processes(comm);

  check_type("rule: 5265 rows", LinearSolver::automatic_choice(5265), Type::klu);
  check_type("rule: 9999 rows", LinearSolver::automatic_choice(9999), Type::klu);
  check_type("rule: 10000 rows", LinearSolver::automatic_choice(10000), Type::mumps);
  check_type("rule: 14625 rows", LinearSolver::automatic_choice(14625), Type::mumps);
  check_type("rule: 47385 rows", LinearSolver::automatic_choice(47385), Type::mumps);
  check_type("the default type", LinearSolver::Parameters().type, Type::automatic);

  std::string       description;
  double            error = 0.0;
  const auto        small = solve_tridiagonal(5265, Type::automatic, description, error);
  const std::string expected_start =
      "Automatic: KLU (5265 rows, 0.0158 M stored entries, " + std::to_string(ranks) + " MPI rank";
  if (on_root())
    std::cout << "  5265 rows, automatic: " << description << '\n';
  check_type("5265 rows, automatic", small, Type::klu);
  test::check_close("5265 rows: describe() names the choice and the matrix",
                    description.rfind(expected_start, 0) == 0 ? 1.0 : 0.0,
                    1.0,
                    0.0);
  test::check_below("5265 rows, KLU: max |x - exact|", error, 1e-9);

  const auto large = solve_tridiagonal(14625, Type::automatic, description, error);
  if (on_root())
    std::cout << "  14625 rows, automatic: " << description << '\n';
  check_type("14625 rows, automatic", large, Type::mumps);
  test::check_close("14625 rows: describe() names MUMPS",
                    description.rfind("Automatic: MUMPS (14625 rows", 0) == 0 ? 1.0 : 0.0,
                    1.0,
                    0.0);
  test::check_below("14625 rows, MUMPS: max |x - exact|", error, 1e-9);

  const auto kept = solve_tridiagonal(14625, Type::klu, description, error);
  check_type("14625 rows, KLU set", kept, Type::klu);
  test::check_close("KLU set: describe() is its name", description == "KLU" ? 1.0 : 0.0, 1.0, 0.0);
  test::check_below("14625 rows, KLU: max |x - exact|", error, 1e-9);

  test::failures = Utilities::MPI::broadcast(comm, test::failures, 0);
  if (on_root())
    return test::result();
  return test::failures == 0 ? 0 : 1;
}
