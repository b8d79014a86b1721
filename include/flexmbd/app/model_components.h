#pragma once

#include <flexmbd/app/model_input.h>
#include <flexmbd/app/parameters/amplitude_parameters.h>
#include <flexmbd/app/parameters/body_parameters.h>
#include <flexmbd/app/parameters/boundary_condition_parameters.h>
#include <flexmbd/app/parameters/joint_parameters.h>
#include <flexmbd/app/parameters/load_parameters.h>
#include <flexmbd/app/parameters/probe_parameters.h>
#include <flexmbd/app/parameters/station_parameters.h>

#include <vector>

namespace flexmbd
{
  /**
   * The named parts of a model, in the order the .prm lists them (Bodies, Amplitudes,
   * Boundary conditions, Loads, Probes, Stations, Joints), each read and checked once from its
   * `subsection KIND NAME`. Names are resolved against the mesh by the FiniteElementModel.
   */
  struct ModelComponents
  {
    std::vector<BodyParameters>              bodies;
    std::vector<AmplitudeParameters>         amplitudes;
    std::vector<BoundaryConditionParameters> boundary_conditions;
    std::vector<LoadParameters>              loads;
    std::vector<ProbeParameters>             probes;
    std::vector<StationParameters>           stations;
    std::vector<JointParameters>             joints;

    /** Declare the entries of every named subsection @p names lists, per kind in the order
     *  of ModelInput::named_sections(). */
    static void
    declare(dealii::ParameterHandler &prm, const std::vector<std::vector<std::string>> &names);

    void
    parse(const ModelInput &input);

    /** The names of the probes (the order of their history columns). */
    std::vector<std::string>
    probe_names() const;
  };
} // namespace flexmbd
