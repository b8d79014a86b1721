#pragma once

#include <deal.II/base/parameter_handler.h>

#include <flexmbd/app/model_input.h>
#include <flexmbd/solvers/newton_solver.h>

#include <string>

namespace flexmbd
{
  /**
   * Subsection Newton: the tolerances and the tangent update of the implicit FE schemes.
   * Declared with its patterns, read once and checked (doc/parameters.md).
   */
  struct NewtonParameters
  {
    NewtonSolver::Parameters solver; ///< what NewtonSolver takes
    /** Residual-only iterations by the matrix-free force sweep (SolidModel). */
    bool matrix_free_residual = false;

    static void
    declare(dealii::ParameterHandler &prm);

    /** Read and check the entries; an InputError names the file and the entry. */
    void
    parse(const ModelInput &input);
  };
} // namespace flexmbd
