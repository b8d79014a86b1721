#pragma once

#include <flexmbd/app/finite_element_model.h>
#include <flexmbd/app/model_components.h>
#include <flexmbd/app/model_input.h>
#include <flexmbd/body/solid_model.h>
#include <flexmbd/postprocessing/model_history.h>
#include <flexmbd/postprocessing/stress_station.h>

#include <string>
#include <vector>

namespace flexmbd
{
  /** The history layout and stations from the .prm's probes and stations, the same for the
   *  FE and the multibody analyses; @p file names the .prm in messages. */
  namespace history_input
  {
    /** Probes (with their chords and rotating frames) and stations from @p model's .prm, with
     *  the given joints and drivers: the columns of history.csv. A probe's Rotating frame
     *  takes its joint's Axis, Driven rotation x Driver amplitude and the reference point of
     *  its Face from the .prm and the mesh (the same for both analyses). */
    HistoryLayout
    layout(const std::string              &file,
           const FiniteElementModel       &model,
           const std::vector<std::string> &joints,
           const std::vector<std::string> &drivers);

    /** The stress stations the .prm names (Stations), located on the mesh. */
    std::vector<StressStation>
    build_stations(const std::string &file, const ModelComponents &parts, const SolidModel &solid);

    /** The `#` lines above history.csv's header: version, input, mesh, @p extra, units. */
    std::vector<std::string>
    provenance(const ModelInput               &input,
               const std::string              &mesh_file,
               const std::vector<std::string> &extra);
  } // namespace history_input
} // namespace flexmbd
