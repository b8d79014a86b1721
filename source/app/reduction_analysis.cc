#include <flexmbd/app/body_reduction.h>
#include <flexmbd/app/parameters/vector_pattern.h>
#include <flexmbd/app/reduction_analysis.h>
#include <flexmbd/app/restart.h>
#include <flexmbd/base/input_error.h>
#include <flexmbd/base/text.h>
#include <flexmbd/base/wall_clock.h>
#include <flexmbd/postprocessing/run_info.h>
#include <flexmbd/postprocessing/vtu_writer.h>

#include <algorithm>
#include <chrono>
#include <fstream>
#include <iomanip>

namespace flexmbd
{
  using namespace dealii;

  void
  ReductionAnalysis::declare_parameters(ParameterHandler &prm)
  {
    ReductionParameters::declare(prm);
  }

  ReductionAnalysis::ReductionAnalysis(const ModelInput &input, std::ostream &out)
      : input(input)
      , out(out)
      , model(input)
  {
    const std::string file = input.file();
    reduction.parse(input);
    const std::string &body   = reduction.body;
    const auto        &bodies = model.body_ids();
    check_input(
        std::any_of(bodies.begin(), bodies.end(), [&](const auto &b) { return b.first == body; }),
        file + ": Reduction/Body: '" + body + "' is not one of the Bodies");
    const material_id id = model.body_id(body);
    check_input(!reduction.interfaces.empty(),
                file + ": Reduction/Interfaces: name at least one face");
    for (const auto &face : reduction.interfaces)
      {
        const std::string ctx = file + ": Reduction/Interfaces";
        interfaces.push_back(model.solid().make_attachment(
            face, model.face_tag(face, ctx), reduction.interface_axis));
        check_input(interfaces.back()->body() == id,
                    ctx + ": face '" + face + "' is not on body " + body);
      }
  }

  void
  ReductionAnalysis::run(const RunOptions &options)
  {
    restart::refuse(options, input.file(), "Reduction");
    const std::string  file  = input.file();
    const std::string &dir   = model.open_output_directory();
    const auto         start = std::chrono::steady_clock::now();
    const std::string &body  = reduction.body;
    BodyReduction      result(model,
                         body,
                         interfaces,
                         reduction.n_normal_modes,
                         "Reduction/Number of normal modes",
                         reduction);
    const auto        &rom      = result.rom;
    ReducedModel      &r        = result.model;
    std::string        rom_file = reduction.output_file;
    if (rom_file.empty())
      rom_file = dir + "/" + body + ".rom.h5";
    r.save(rom_file);

    std::ofstream table(dir + "/reduced_frequencies.csv");
    table << "# flexmbd " << FLEXMBD_VERSION << "\n# input: " << file << "\n# body " << body << ": "
          << rom->n_boundary() << " constraint modes + " << rom->n_normal()
          << " fixed-interface modes, orthonormalized (free interfaces)\n";
    table << "mode,frequency_Hz,omega_squared,fixed_interface_frequency_Hz\n"
          << std::setprecision(10);
    for (unsigned int k = 0; k < rom->size(); ++k)
      {
        table << k + 1 << ',' << rom->modal_frequency(k) << ',' << rom->modal_eigenvalues()[k]
              << ',';
        if (k < rom->n_normal())
          table << rom->fixed_interface_frequencies()[k];
        table << '\n';
      }
    if (reduction.mode_shape_vtu)
      {
        VtuWriter vtu(model.solid(), dir, "reduced_modes");
        for (unsigned int k = 0; k < rom->size(); ++k)
          {
            FieldVector shape = serial_field(rom->modal_shape(k));
            shape /= shape.linfty_norm();
            vtu.write(k + 1, shape, FieldVector());
          }
      }
    out << "  reduced " << body << ": " << rom->n_boundary() << " constraint + " << rom->n_normal()
        << " fixed-interface modes (up to "
        << (rom->n_normal() ? rom->fixed_interface_frequencies().back() : 0.0) << " Hz), "
        << r.station_names.size() << " stress stations (" << r.station_stresses.size()
        << " stress-shape tables) -> " << rom_file << '\n';
    for (unsigned int k = 6; k < std::min(rom->size(), 12u); ++k)
      out << "  mode " << std::setw(3) << k + 1 << "  " << std::setprecision(8)
          << rom->modal_frequency(k) << " Hz\n";
    const double wall = seconds_since(start);
    RunInfo      info(dir + "/run_info.json");
    info.set("model", file);
    info.set("analysis", "reduction");
    info.set("body", body);
    info.set("reduced_size", rom->size());
    info.set("wall_seconds", wall);
    info.write("completed");
    out << "  done: " << std::setprecision(4) << wall << " s wall\n";
  }
} // namespace flexmbd
