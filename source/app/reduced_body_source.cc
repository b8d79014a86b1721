#include <flexmbd/app/body_reduction.h>
#include <flexmbd/app/reduced_body_source.h>
#include <flexmbd/base/input_error.h>
#include <flexmbd/multibody/rigid_body_properties.h>

namespace flexmbd
{
  using namespace dealii;

  namespace reduced_body_source
  {
    std::unique_ptr<ReducedModel>
    read(const std::string               &file,
         const BodyParameters            &body,
         const FiniteElementModel        &model,
         const std::vector<InterfaceUse> &uses)
    {
      const std::string &name     = body.name;
      const std::string  ctx      = file + ": Body " + name;
      const std::string &rom_file = body.reduced_model_file;
      const material_id  id       = model.body_id(name);
      auto               rom      = std::make_unique<ReducedModel>();
      try
        {
          *rom = ReducedModel::load(rom_file);
        }
      catch (const InputError &e)
        {
          throw InputError(ctx + "/Reduced model file: " + e.what());
        }
      const std::string where = ctx + "/Reduced model file: " + rom_file;
      const auto       &mat   = model.solid().material(id);
      try
        {
          rom->check_matches(name,
                             model.solid().n_dofs(),
                             model.solid().degree(),
                             mat.youngs_modulus(),
                             mat.poissons_ratio(),
                             mat.density());
        }
      catch (const InputError &e)
        {
          throw InputError(where + " " + e.what());
        }
      const RigidBodyProperties props(model.triangulation(), id, mat);
      const Tensor<1, 3>        X0 = props.center_of_mass();
      for (const auto &f : uses)
        {
          const int i = rom->find_interface(f.face);
          check_input(i >= 0,
                      f.context + ": face " + f.face + " is not an interface of the reduced body " +
                          name + " (" + rom_file + " has " + rom->interface_list() + ")");
          check_input(
              (Tensor<1, 3>(rom->reference_points[i]) - f.attachment->reference_point()).norm() <=
                  1e-6 * (1.0 + X0.norm()),
              where + ": interface " + f.face + " lies elsewhere on this mesh (another geometry)");
        }
      check_input(rom->size() > 6, ctx + ": the reduced model has no flexible modes");
      return rom;
    }

    std::unique_ptr<ReducedModel>
    reduce(const std::string               &file,
           const BodyParameters            &body,
           FiniteElementModel              &model,
           const std::vector<InterfaceUse> &uses,
           const ReductionParameters       &reduction)
    {
      const std::string                       &name = body.name;
      std::vector<std::shared_ptr<Attachment>> attachments;
      for (const auto &f : uses)
        attachments.push_back(f.attachment);
      auto rom =
          std::make_unique<ReducedModel>(BodyReduction(model,
                                                       name,
                                                       attachments,
                                                       body.n_normal_modes,
                                                       "Body " + name + "/Number of normal modes",
                                                       reduction)
                                             .model);
      check_input(rom->size() > 6,
                  file + ": Body " + name + ": the reduced model has no flexible modes");
      return rom;
    }
  } // namespace reduced_body_source
} // namespace flexmbd
