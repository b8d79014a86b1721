#include <flexmbd/app/parameters/newton_parameters.h>
#include <flexmbd/base/input_error.h>
#include <flexmbd/base/text.h>

#include <cmath>
#include <exception>
#include <string>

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
                      Patterns::Selection("Every iteration|Adaptive|Krylov"),
                      "Every iteration: full Newton-Raphson (quadratic). Adaptive: keep the "
                      "factorized tangent, also over increments of equal size, while each "
                      "iteration reduces the residual by at least the contraction factor; renew "
                      "it when not (modified Newton: same tolerances, fewer factorizations). "
                      "Krylov: keep it as the preconditioner of GMRES on the current tangent, "
                      "applied matrix-free (the residual's directional derivative), and renew "
                      "it when the extra GMRES iterations have cost as much as a renewal, both "
                      "measured in the run (Krylov-accelerated modified Newton; doc/theory.md "
                      "Sec. 4.3).");
    prm.declare_entry("Contraction factor",
                      "0.25",
                      Patterns::Double(0, 1),
                      "Adaptive: the residual reduction per iteration below which the kept "
                      "tangent is renewed.");
    prm.declare_entry("Krylov forcing",
                      "0.5",
                      Patterns::Double(0),
                      "Krylov: GMRES's relative tolerance is this times Residual tolerance over "
                      "the current |R|/scale, within [1e-6, 0.1].");
    prm.declare_entry("Maximum Krylov iterations",
                      "20",
                      Patterns::Integer(1, 500),
                      "Krylov: GMRES iterations of one correction; beyond, the tangent is "
                      "renewed at the iterate and the correction solved with it.");
    prm.declare_entry("Renewal cost",
                      "Measured",
                      Patterns::Anything(),
                      "Krylov: the cost of a renewal (forming and factorizing the tangent) in "
                      "GMRES iterations. Measured: timed in the run's first increments and then "
                      "kept (the same on every rank and over a restart); a positive number: "
                      "that, for runs whose renewals must not depend on the machine.");
    prm.declare_entry("Krylov preconditioner",
                      "Corotated",
                      Patterns::Selection("Corotated|Kept tangent"),
                      "Krylov: how the kept factorization K_0 preconditions GMRES. Corotated: "
                      "each body's nodal vectors turned by the rotation the body has made since "
                      "K_0 was formed (the best rigid fit of its nodes), z = Q K_0^-1 Q^T r, so "
                      "that a body that has only turned finds its own tangent again "
                      "(doc/theory.md Sec. 4.4). Kept tangent: z = K_0^-1 r.");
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
    const std::string update     = input.get(s + "Tangent update");
    solver.full_newton           = update == "Every iteration";
    solver.krylov                = update == "Krylov";
    solver.krylov_forcing        = input.get_double(s + "Krylov forcing");
    solver.krylov_max_iterations = input.get_integer(s + "Maximum Krylov iterations");
    const std::string cost       = text::trim(input.get(s + "Renewal cost"));
    if (cost != "Measured")
      {
        std::size_t end   = 0;
        double      ratio = 0.0;
        try
          {
            ratio = std::stod(cost, &end);
          }
        catch (const std::exception &)
          {
            end = 0;
          }
        check_input(end > 0 && end == cost.size() && ratio > 0.0 && std::isfinite(ratio),
                    input.file() + ": Newton/Renewal cost: '" + cost +
                        "' is neither Measured nor a positive number (GMRES iterations)");
        solver.krylov_renewal_cost = ratio;
      }
    solver.contraction_for_reuse = input.get_double(s + "Contraction factor");
    solver.krylov_corotated      = input.get(s + "Krylov preconditioner") == "Corotated";
    matrix_free_residual         = input.get(s + "Residual evaluation") == "Matrix-free";
  }
} // namespace flexmbd
