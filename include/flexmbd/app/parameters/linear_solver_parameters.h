#pragma once

#include <deal.II/base/parameter_handler.h>

#include <flexmbd/app/model_input.h>
#include <flexmbd/solvers/linear_solver.h>

#include <string>

namespace flexmbd
{
  /**
   * Subsection Linear solver: the solver of the implicit FE tangent.
   * Declared with its patterns, read once and checked (doc/parameters.md).
   */
  struct LinearSolverParameters
  {
    LinearSolver::Parameters solver; ///< what LinearSolver takes

    static void
    declare(dealii::ParameterHandler &prm);

    /** Read and check the entries; an InputError names the file and the entry. */
    void
    parse(const ModelInput &input);
  };
} // namespace flexmbd
