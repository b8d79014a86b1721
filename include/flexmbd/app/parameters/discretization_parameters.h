#pragma once

#include <deal.II/base/parameter_handler.h>

#include <flexmbd/app/model_input.h>
#include <flexmbd/body/solid_model.h>
#include <flexmbd/kinematics/kinematics_kernel.h>

#include <string>

namespace flexmbd
{
  /**
   * Subsections Discretization and Damping: the elements, the kinematics and Rayleigh damping of
   * the FE model. Declared with its patterns, read once and checked (doc/parameters.md).
   */
  struct DiscretizationParameters
  {
    unsigned int        degree      = 2;
    Formulation         formulation = Formulation::total_lagrangian;
    SolidModel::Damping damping;

    static void
    declare(dealii::ParameterHandler &prm);

    /** Read and check the entries; an InputError names the file and the entry. */
    void
    parse(const ModelInput &input);
  };
} // namespace flexmbd
