#include <deal.II/numerics/data_out.h>
#include <deal.II/numerics/data_postprocessor.h>

#include <flexmbd/base/checkpoint.h>
#include <flexmbd/base/root_process.h>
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
            // A substructure's stress from its modes, in its frame, turned to the global axes.
            const Tensor<2, 3>          R     = model.orientation(cell->material_id());
            const SymmetricTensor<2, 3> sigma = symmetrize(
                R *
                Tensor<2, 3>(model.stress_kernel(cell->material_id()).cauchy_stress(mat, grad_u)) *
                transpose(R));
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
      , rank(is_root_process(model.communicator())
                 ? 0
                 : Utilities::MPI::this_mpi_process(model.communicator()))
      , n_ranks(is_distributed(model.communicator())
                    ? Utilities::MPI::n_mpi_processes(model.communicator())
                    : 1)
  {
    if (rank == 0)
      std::filesystem::create_directories(directory + "/" + base);
    if (n_ranks > 1)
      MPI_Barrier(model.communicator());
  }

  void
  VtuWriter::write(const double time, const FieldVector &u_owned, const FieldVector &v_owned)
  {
    // DataOut reads the DoFs of this rank's cells: ghosted copies.
    // A substructure's nodes at the motion of its coordinates.
    FieldVector u, v, u_stress;
    model.initialize_vector(u);
    model.initialize_vector(u_stress);
    const bool with_velocity = v_owned.size() == u_owned.size();
    if (with_velocity)
      model.initialize_vector(v);
    model.mesh_fields(u_owned, v_owned, u, v, &u_stress);
    u.update_ghost_values();
    u_stress.update_ghost_values();
    if (with_velocity)
      v.update_ghost_values();
    const std::vector<DataComponentInterpretation::DataComponentInterpretation> vector_kind(
        3, DataComponentInterpretation::component_is_part_of_vector);
    StressPostprocessor stresses(model);
    DataOut<3>          data_out;
    data_out.attach_dof_handler(model.dof_handler());
    data_out.add_data_vector(
        u, std::vector<std::string>(3, "displacement"), DataOut<3>::type_dof_data, vector_kind);
    if (with_velocity)
      data_out.add_data_vector(
          v, std::vector<std::string>(3, "velocity"), DataOut<3>::type_dof_data, vector_kind);
    data_out.add_data_vector(u_stress, stresses);
    const auto   &triangulation = model.dof_handler().get_triangulation();
    Vector<float> body(triangulation.n_active_cells()), owner(triangulation.n_active_cells());
    for (const auto &cell : model.dof_handler().active_cell_iterators())
      {
        body[cell->active_cell_index()]  = cell->material_id();
        owner[cell->active_cell_index()] = cell->subdomain_id();
      }
    data_out.add_data_vector(body, "body_id");
    if (n_ranks > 1)
      data_out.add_data_vector(owner, "rank");
    data_out.build_patches(model.reference_mapping(), model.degree());

    // Each file is written whole and renamed into place, and a frame enters the PVD record
    // only once its files are complete: solution.pvd never lists a partial file.
    const std::size_t index       = record.size();
    const auto        write_whole = [](const std::string &file, const auto &write) {
      {
        std::ofstream out(file + ".tmp");
        write(out);
      }
      std::filesystem::rename(file + ".tmp", file);
    };
    write_whole(directory + "/" + piece_name(index, rank),
                [&](std::ofstream &out) { data_out.write_vtu(out); });
    if (n_ranks > 1)
      {
        // The parallel record that lists every rank's piece, once all pieces are there.
        MPI_Barrier(model.communicator());
        if (rank == 0)
          {
            std::vector<std::string> pieces;
            for (unsigned int r = 0; r < n_ranks; ++r)
              pieces.push_back(std::filesystem::path(piece_name(index, r)).filename().string());
            write_whole(directory + "/" + frame_name(index),
                        [&](std::ofstream &out) { data_out.write_pvtu_record(out, pieces); });
          }
      }
    record.emplace_back(time, frame_name(index));
    write_pvd();
  }

  std::string
  VtuWriter::frame_name(const std::size_t index) const
  {
    std::ostringstream name;
    name << base << "/" << base << "_" << std::setw(5) << std::setfill('0') << index
         << (n_ranks > 1 ? ".pvtu" : ".vtu");
    return name.str();
  }

  std::string
  VtuWriter::piece_name(const std::size_t index, const unsigned int piece_rank) const
  {
    if (n_ranks == 1)
      return frame_name(index);
    std::ostringstream name;
    name << base << "/" << base << "_" << std::setw(5) << std::setfill('0') << index << ".rank"
         << std::setw(4) << piece_rank << ".vtu";
    return name.str();
  }

  void
  VtuWriter::write_pvd() const
  {
    if (rank != 0)
      return;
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
