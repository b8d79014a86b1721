#pragma once

#include <deal.II/grid/tria.h>

#include <flexmbd/app/model_input.h>
#include <flexmbd/body/solid_model.h>
#include <flexmbd/loads/amplitude.h>
#include <flexmbd/mesh/physical_names.h>
#include <flexmbd/time_integration/implicit_integrator.h>

#include <map>
#include <memory>
#include <ostream>
#include <string>

namespace flexmbd
{
  /**
   * One run of a model from its .prm: mesh (gmsh when needed), bodies and materials, loads
   * and prescribed motions by name, the integrator, and the outputs of design.md Sec. 6.
   * Every name the .prm uses is checked against the mesh and the other sections before any
   * output is written.
   */
  class Simulation
  {
  public:
    Simulation(const ModelInput &input, std::ostream &out);

    /** Parse, mesh, check and count DoFs; print the summary (--dry-run). */
    void
    print_summary() const;

    /** Integrate to the end time, writing the outputs. */
    void
    run();

    const SolidModel &
    model() const
    {
      return *solid;
    }

  private:
    void
    build_mesh();
    void
    build_amplitudes();
    void
    build_model();
    void
    build_joints_and_face_loads();
    std::shared_ptr<const Amplitude>
    amplitude(const std::string &name, const std::string &context) const;

    const ModelInput                                       &input;
    std::ostream                                           &out;
    std::string                                             mesh_file;
    dealii::Triangulation<3>                                triangulation;
    std::unique_ptr<PhysicalNames>                          names;
    std::map<std::string, std::shared_ptr<const Amplitude>> amplitudes;
    std::map<std::string, material_id>                      body_ids;
    std::unique_ptr<SolidModel>                             solid;
    std::vector<std::shared_ptr<const RevoluteJoint>>       joints;
    std::vector<std::shared_ptr<const RotationDriver>>      drivers;
  };
} // namespace flexmbd
