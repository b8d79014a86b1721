#include <flexmbd/app/parameters/linear_solver_parameters.h>
#include <flexmbd/base/input_error.h>
#include <flexmbd/base/text.h>

namespace flexmbd
{
  using dealii::ParameterHandler;
  namespace Patterns = dealii::Patterns;

  void
  LinearSolverParameters::declare(ParameterHandler &prm)
  {
    prm.enter_subsection("Linear solver");
    prm.declare_entry("Type",
                      "Automatic",
                      Patterns::Selection("Automatic|KLU|MUMPS|UMFPACK|CG+AMG|GMRES+AMG"),
                      "Automatic: KLU or MUMPS, chosen from the tangent when it is set up: "
                      "MUMPS from 10000 rows, KLU below (the crossover measured on the "
                      "three-bar on 1 and 2 MPI ranks, doc/benchmarks.md); the log and "
                      "run_info.json (linear_solver, linear_solver_choice) name the choice. "
                      "KLU: sparse direct (Trilinos Amesos KLU), factors kept for repeated "
                      "solves, ordering computed once per mesh (fastest on a bar one or two "
                      "elements thick). MUMPS: multifrontal sparse direct (Amesos MUMPS, its own "
                      "fill-reducing ordering), for meshes refined across the section "
                      "(doc/benchmarks.md). UMFPACK: sparse direct through deal.II. All keep "
                      "their factors while the tangent is constant or kept (modified Newton). "
                      "CG+AMG: conjugate gradients preconditioned by Trilinos ML smoothed "
                      "aggregation with the six rigid-body modes (symmetric tangents: penalty "
                      "joints). GMRES+AMG: the same preconditioner under GMRES, for tangents "
                      "that are not symmetric (Nitsche joints).");
    prm.declare_entry("Relative tolerance",
                      "1e-10",
                      Patterns::Double(0),
                      "CG+AMG, GMRES+AMG: |r| / |b| at which the Krylov solver stops.");
    prm.declare_entry("Maximum iterations",
                      "5000",
                      Patterns::Integer(1),
                      "CG+AMG, GMRES+AMG: iterations before the solve fails (the increment "
                      "is cut back).");
    prm.declare_entry("AMG aggregation threshold",
                      "1e-4",
                      Patterns::Double(0, 1),
                      "CG+AMG, GMRES+AMG: ML's drop tolerance when it builds the aggregates "
                      "(larger: fewer strong connections, cheaper levels).");
    prm.declare_entry("AMG smoother sweeps",
                      "2",
                      Patterns::Integer(1, 20),
                      "CG+AMG, GMRES+AMG: degree of ML's Chebyshev smoother on each level.");
    prm.leave_subsection();
  }

  void
  LinearSolverParameters::parse(const ModelInput &input)
  {
    const std::string s          = "Linear solver/";
    solver.type                  = LinearSolver::parse_type(input.get(s + "Type"));
    solver.relative_tolerance    = input.get_double(s + "Relative tolerance");
    solver.max_iterations        = input.get_integer(s + "Maximum iterations");
    solver.aggregation_threshold = input.get_double(s + "AMG aggregation threshold");
    solver.smoother_sweeps       = input.get_integer(s + "AMG smoother sweeps");
  }
} // namespace flexmbd
