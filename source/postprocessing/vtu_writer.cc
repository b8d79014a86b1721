#include <deal.II/numerics/data_out.h>
#include <deal.II/numerics/data_postprocessor.h>

#include <flexmbd/base/checkpoint.h>
#include <flexmbd/postprocessing/vtu_writer.h>

#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>

namespace flexmbd
{
  using namespace dealii;

  namespace
  {
    /** Cauchy stress (9 components) and von Mises from the displacement gradient. */
    class StressPostprocessor : public DataPostprocessor<3>
    {
    public:
      explicit StressPostprocessor(const SolidModel &model)
          : model(model)
      {
      }

      void
      evaluate_vector_field(const DataPostprocessorInputs::Vector<3> &inputs,
                            std::vector<Vector<double>>              &computed) const override
      {
        const auto      cell = inputs.template get_cell<3>();
        const Material &mat  = model.material(cell->material_id());
        for (unsigned int q = 0; q < inputs.solution_gradients.size(); ++q)
          {
            Tensor<2, 3> grad_u;
            for (unsigned int c = 0; c < 3; ++c)
              grad_u[c] = inputs.solution_gradients[q][c];
            const SymmetricTensor<2, 3> sigma = model.kernel().cauchy_stress(mat, grad_u);
            for (unsigned int i = 0; i < 3; ++i)
              for (unsigned int j = 0; j < 3; ++j)
                computed[q][3 * i + j] = sigma[i][j];
            computed[q][9] = von_mises_stress(sigma);
          }
      }

      std::vector<std::string>
      get_names() const override
      {
        std::vector<std::string> names(9, "cauchy_stress");
        names.push_back("von_mises");
        return names;
      }

      std::vector<DataComponentInterpretation::DataComponentInterpretation>
      get_data_component_interpretation() const override
      {
        std::vector<DataComponentInterpretation::DataComponentInterpretation> kinds(
            9, DataComponentInterpretation::component_is_part_of_tensor);
        kinds.push_back(DataComponentInterpretation::component_is_scalar);
        return kinds;
      }

      UpdateFlags
      get_needed_update_flags() const override
      {
        return update_gradients;
      }

    private:
      const SolidModel &model;
    };
  } // namespace

  VtuWriter::VtuWriter(const SolidModel  &model,
                       const std::string &output_directory,
                       const std::string &base_name)
      : model(model)
      , directory(output_directory)
      , base(base_name)
  {
    std::filesystem::create_directories(directory + "/" + base);
  }

  void
  VtuWriter::write(const double time, const Vector<double> &u, const Vector<double> &v)
  {
    const std::vector<DataComponentInterpretation::DataComponentInterpretation> vector_kind(
        3, DataComponentInterpretation::component_is_part_of_vector);
    StressPostprocessor stresses(model);
    DataOut<3>          data_out;
    data_out.attach_dof_handler(model.dof_handler());
    data_out.add_data_vector(
        u, std::vector<std::string>(3, "displacement"), DataOut<3>::type_dof_data, vector_kind);
    if (v.size() == u.size())
      data_out.add_data_vector(
          v, std::vector<std::string>(3, "velocity"), DataOut<3>::type_dof_data, vector_kind);
    data_out.add_data_vector(u, stresses);
    Vector<float> body(model.dof_handler().get_triangulation().n_active_cells());
    for (const auto &cell : model.dof_handler().active_cell_iterators())
      body[cell->active_cell_index()] = cell->material_id();
    data_out.add_data_vector(body, "body_id");
    data_out.build_patches(model.reference_mapping(), model.degree());

    const std::string name = frame_name(record.size());
    // Each file is written whole and renamed into place, and a frame enters the PVD record
    // only once its file is complete: solution.pvd never lists a partial VTU file.
    const std::string vtu_file = directory + "/" + name;
    {
      std::ofstream vtu(vtu_file + ".tmp");
      data_out.write_vtu(vtu);
    }
    std::filesystem::rename(vtu_file + ".tmp", vtu_file);
    record.emplace_back(time, name);
    write_pvd();
  }

  std::string
  VtuWriter::frame_name(const std::size_t index) const
  {
    std::ostringstream name;
    name << base << "/" << base << "_" << std::setw(5) << std::setfill('0') << index << ".vtu";
    return name.str();
  }

  void
  VtuWriter::write_pvd() const
  {
    const std::string pvd_file = directory + "/" + base + ".pvd";
    {
      std::ofstream pvd(pvd_file + ".tmp");
      DataOutBase::write_pvd_record(pvd, record);
    }
    std::filesystem::rename(pvd_file + ".tmp", pvd_file);
  }

  void
  VtuWriter::save(Checkpoint &c) const
  {
    std::vector<double> times;
    for (const auto &frame : record)
      times.push_back(frame.first);
    c.put("vtu/" + base + "/times", times);
  }

  void
  VtuWriter::load(const Checkpoint &c)
  {
    record.clear();
    for (const double t : c.get("vtu/" + base + "/times"))
      record.emplace_back(t, frame_name(record.size()));
    write_pvd(); // frames written after the checkpoint are no longer listed
  }
} // namespace flexmbd
