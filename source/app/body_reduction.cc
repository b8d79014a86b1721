#include <flexmbd/app/body_reduction.h>
#include <flexmbd/app/history_input.h>
#include <flexmbd/base/input_error.h>
#include <flexmbd/base/text.h>
#include <flexmbd/rom/geometric_stiffness.h>
#include <flexmbd/rom/interface_coordinates.h>
#include <flexmbd/rom/modal_damping.h>

namespace flexmbd
{
  using namespace dealii;

  BodyReduction::BodyReduction(FiniteElementModel                             &fe_model,
                               const std::string                              &body,
                               const std::vector<std::shared_ptr<Attachment>> &faces,
                               const unsigned int                              n_normal_modes,
                               const std::string                              &modes_entry,
                               const ReductionParameters                      &settings)
  {
    const ModelInput                 &input = fe_model.input();
    const SolidModel                 &solid = fe_model.solid();
    const material_id                 id    = fe_model.body_id(body);
    std::vector<InterfaceCoordinates> interfaces;
    for (const auto &face : faces)
      interfaces.emplace_back(*face);

    const SparseMatrix<double> &K        = fe_model.reference_stiffness(false);
    std::vector<bool>           excluded = solid.dofs_outside(id);
    for (unsigned int i = 0; i < excluded.size(); ++i)
      excluded[i] = excluded[i] || solid.is_prescribed(i);
    CraigBampton::Parameters cp;
    cp.n_normal_modes  = n_normal_modes;
    cp.shift_frequency = settings.shift_frequency;
    try
      {
        rom = std::make_unique<CraigBampton>(K, solid.serial_mass(), excluded, interfaces, cp);
      }
    catch (const InputError &e)
      {
        // The reduction's input errors are about the number of modes.
        throw InputError(input.file() + ": " + modes_entry + ": " + e.what());
      }
    ReducedModel &r   = model;
    const auto   &mat = solid.material(id);
    r.body            = body;
    r.mesh            = fe_model.mesh_file();
    r.youngs_modulus  = mat.youngs_modulus();
    r.poissons_ratio  = mat.poissons_ratio();
    r.density         = mat.density();
    r.degree          = solid.degree();
    r.n_dofs          = solid.n_dofs();
    r.n_normal        = rom->n_normal();
    for (const auto &f : faces)
      {
        r.interface_names.push_back(f->name());
        r.reference_points.push_back(f->reference_point());
        r.axes.emplace_back(f->axis());
        r.inplane_axes.emplace_back(f->inplane_axis());
      }
    r.reduced_mass                = rom->reduced_mass();
    r.reduced_stiffness           = rom->reduced_stiffness();
    r.modal_transformation        = rom->modal_transformation();
    r.modal_eigenvalues           = rom->modal_eigenvalues();
    r.fixed_interface_frequencies = rom->fixed_interface_frequencies();
    for (unsigned int k = 0; k < rom->size(); ++k)
      r.basis.push_back(rom->basis_vector(k));
    // The unit load cases' geometric stiffness (used when Reduction/Geometric stiffening).
    const GeometricStiffness stiffening(solid, id, K, excluded, interfaces, r.basis);
    r.geometric_load_cases = stiffening.case_names();
    r.geometric_stiffness  = stiffening.matrices();
    std::vector<double> frequencies;
    for (unsigned int k = 0; k < rom->size(); ++k)
      frequencies.push_back(rom->modal_frequency(k));
    r.modal_damping = modal_damping_ratios(frequencies, 6, settings.modal_damping);

    // Small-strain stress shapes of the basis at the stations on this body (modal stress
    // recovery: the body-frame stress is sum_k q_k sigma_k).
    const SymmetricTensor<4, 3> C0 = mat.linear_elasticity_tensor();
    for (const auto &station :
         history_input::build_stations(input.file(), fe_model.components(), solid))
      {
        const auto &samples = station.sample_points();
        if (samples.empty() || samples[0].body() != id)
          continue;
        r.station_names.push_back(station.name());
        r.station_stresses.push_back(station.stress_shapes(r.basis, C0));
      }
  }
} // namespace flexmbd
