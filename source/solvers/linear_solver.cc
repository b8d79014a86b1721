#include <deal.II/lac/solver_cg.h>
#include <deal.II/lac/solver_control.h>
#include <deal.II/lac/trilinos_solver.h>

#include <flexmbd/base/input_error.h>
#include <flexmbd/solvers/linear_solver.h>

#include <algorithm>

namespace flexmbd
{
  LinearSolver::LinearSolver(const Parameters &parameters)
      : parameters(parameters)
  {
    check_input(parameters.type == "UMFPACK" || parameters.type == "KLU" ||
                    parameters.type == "MUMPS" || parameters.type == "CG+AMG",
                "Linear solver/Type: unknown '" + parameters.type +
                    "' (use KLU, MUMPS, UMFPACK or CG+AMG)");
  }

  void
  LinearSolver::factorize(const dealii::SparseMatrix<double> &A)
  {
    // A singular tangent (a mechanism, an inverted element) is the increment's failure, not
    // the run's: the integrator cuts back.
    try
      {
        factorize_matrix(A);
      }
    catch (const dealii::ExceptionBase &)
      {
        throw SolverError("Linear solver: the tangent could not be factorized (" + parameters.type +
                          ": singular?)");
      }
  }

  void
  LinearSolver::factorize_matrix(const dealii::SparseMatrix<double> &A)
  {
    matrix = &A;
    ++factorization_count;
    if (parameters.type == "UMFPACK")
      umfpack.factorize(A);
    else
      {
        // A new Trilinos matrix every time: reinit() into an existing one keeps its earlier
        // pattern, so the factors would depend on the matrices factorized before (and a run
        // restarted from a checkpoint would not continue bit for bit).
        // (The solvers of the old matrix go first: MUMPS's destructor still reads it.)
        amesos.reset();
        amg.reset();
        trilinos_matrix.clear();
        trilinos_matrix.reinit(A);
        if (parameters.type == "KLU" || parameters.type == "MUMPS")
          {
            // Both through Amesos: KLU (left-looking, no supernodes: fast for the thin bars'
            // small fill) or MUMPS (multifrontal, its own fill-reducing ordering).
            amesos = std::make_unique<dealii::TrilinosWrappers::SolverDirect>(
                direct_control,
                dealii::TrilinosWrappers::SolverDirect::AdditionalData(
                    false, parameters.type == "KLU" ? "Amesos_Klu" : "Amesos_Mumps"));
            amesos->initialize(trilinos_matrix);
            if (amesos_x.size() != A.m())
              {
                amesos_x.reinit(A.m());
                amesos_b.reinit(A.m());
              }
          }
        if (parameters.type == "CG+AMG")
          {
            amg = std::make_unique<dealii::TrilinosWrappers::PreconditionAMG>();
            dealii::TrilinosWrappers::PreconditionAMG::AdditionalData data;
            data.elliptic              = true;
            data.higher_order_elements = true;
            data.n_cycles              = 1;
            data.aggregation_threshold = 1e-3;
            amg->initialize(trilinos_matrix, data);
          }
      }
  }

  void
  LinearSolver::solve(dealii::Vector<double> &x, const dealii::Vector<double> &b)
  {
    iterations = 0;
    if (parameters.type == "UMFPACK")
      {
        x = b;
        umfpack.solve(x);
      }
    else if (amesos)
      {
        std::copy(b.begin(), b.end(), amesos_b.begin());
        amesos->solve(amesos_x, amesos_b);
        std::copy(amesos_x.begin(), amesos_x.end(), x.begin());
      }
    else
      {
        dealii::SolverControl                    control(parameters.max_iterations,
                                      parameters.relative_tolerance * b.l2_norm());
        dealii::SolverCG<dealii::Vector<double>> cg(control);
        x = 0.0;
        try
          {
            cg.solve(*matrix, x, b, *amg);
          }
        catch (const dealii::SolverControl::NoConvergence &e)
          {
            throw SolverError("Linear solver: CG+AMG did not converge in " +
                              std::to_string(e.last_step) + " iterations (residual " +
                              std::to_string(e.last_residual) +
                              "); raise Linear solver/Maximum iterations or use KLU");
          }
        iterations = control.last_step();
      }
  }
} // namespace flexmbd
