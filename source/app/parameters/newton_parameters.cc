#include <flexmbd/app/parameters/newton_parameters.h>
#include <flexmbd/base/input_error.h>
#include <flexmbd/base/text.h>

namespace flexmbd
{
  using dealii::ParameterHandler;
  namespace Patterns = dealii::Patterns;

  void
  NewtonParameters::declare(ParameterHandler &prm)
  {
    prm.enter_subsection("Newton");
    prm.declare_entry("Residual tolerance",
                      "1e-6",
                      Patterns::Double(0),
                      "Bound on |R| / force scale (largest of |M a|, |f_int|, |f_ext|, |f_d|).");
    prm.declare_entry(
        "Correction tolerance", "1e-6", Patterns::Double(0), "Bound on |du| / |u_{n+1} - u_n|.");
    prm.declare_entry("Maximum iterations",
                      "15",
                      Patterns::Integer(1),
                      "Iterations before the increment is cut back.");
    prm.declare_entry("Verbose", "false", Patterns::Bool(), "Print the iteration table.");
    prm.declare_entry("Tangent update",
                      "Every iteration",
                      Patterns::Selection("Every iteration|Adaptive"),
                      "Every iteration: full Newton-Raphson (quadratic). Adaptive: keep the "
                      "factorized tangent, also over increments of equal size, while each "
                      "iteration reduces the residual by at least the contraction factor; renew "
                      "it when not (modified Newton: same tolerances, fewer factorizations).");
    prm.declare_entry("Contraction factor",
                      "0.25",
                      Patterns::Double(0, 1),
                      "Adaptive: the residual reduction per iteration below which the kept "
                      "tangent is renewed.");
    prm.declare_entry("Residual evaluation",
                      "Assembled",
                      Patterns::Selection("Assembled|Matrix-free"),
                      "How the iterations that form no new tangent (Adaptive) evaluate the "
                      "internal forces. Assembled: the element loop that also forms tangents "
                      "(without the matrix). Matrix-free: the explicit solver's sum-factorized "
                      "sweep by its vectorized kernel (same quadrature, same forces to "
                      "round-off; 22 % off the default three-bar's wall time over 0.06 s, the "
                      "same iterations; also on the 1000x stiffer three-bar, where deal.II's "
                      "scalar sweep stalled). Not yet the default (doc/benchmarks.md).");
    prm.leave_subsection();
  }

  void
  NewtonParameters::parse(const ModelInput &input)
  {
    const std::string s          = "Newton/";
    solver.residual_tolerance    = input.get_double(s + "Residual tolerance");
    solver.correction_tolerance  = input.get_double(s + "Correction tolerance");
    solver.max_iterations        = input.get_integer(s + "Maximum iterations");
    solver.verbose               = input.get_bool(s + "Verbose");
    solver.full_newton           = input.get(s + "Tangent update") == "Every iteration";
    solver.contraction_for_reuse = input.get_double(s + "Contraction factor");
    matrix_free_residual         = input.get(s + "Residual evaluation") == "Matrix-free";
  }
} // namespace flexmbd
