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
                      "KLU",
                      Patterns::Selection("KLU|MUMPS|UMFPACK|CG+AMG"),
                      "KLU: sparse direct (Trilinos Amesos KLU), factors kept for repeated "
                      "solves (fastest on a bar one element thick). MUMPS: multifrontal sparse "
                      "direct (Amesos MUMPS, its own fill-reducing ordering), for meshes refined "
                      "across the section (doc/benchmarks.md). UMFPACK: sparse direct through "
                      "deal.II. All keep their factors while the tangent is constant or kept "
                      "(modified Newton). CG+AMG: conjugate gradients with Trilinos ML.");
    prm.declare_entry("Relative tolerance", "1e-10", Patterns::Double(0), "CG+AMG only.");
    prm.declare_entry("Maximum iterations", "5000", Patterns::Integer(1), "CG+AMG only.");
    prm.leave_subsection();
  }

  void
  LinearSolverParameters::parse(const ModelInput &input)
  {
    const std::string s       = "Linear solver/";
    solver.type               = input.get(s + "Type");
    solver.relative_tolerance = input.get_double(s + "Relative tolerance");
    solver.max_iterations     = input.get_integer(s + "Maximum iterations");
  }
} // namespace flexmbd
