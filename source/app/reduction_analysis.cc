#include <flexmbd/app/body_reduction.h>
#include <flexmbd/app/parameters/output_parameters.h>
#include <flexmbd/app/parameters/vector_pattern.h>
#include <flexmbd/app/reduction_analysis.h>
#include <flexmbd/base/input_error.h>
#include <flexmbd/base/text.h>
#include <flexmbd/base/wall_clock.h>
#include <flexmbd/postprocessing/run_info.h>
#include <flexmbd/postprocessing/vtu_writer.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iomanip>

namespace flexmbd
{
  using namespace dealii;

  void
  ReductionAnalysis::declare_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("Reduction");
    prm.declare_entry("Body", "", Patterns::Anything(), "Scheme = Reduction: the body to reduce.");
    prm.declare_entry("Interfaces",
                      "",
                      Patterns::Anything(),
                      "Its interface faces (surface physical groups of that body), comma "
                      "separated: six boundary coordinates each (mean translation and rotation).");
    prm.declare_entry("Interface axis",
                      "0, 0, 1",
                      vector_pattern(),
                      "The axis e of the interfaces' frames (the joint axis the body will be "
                      "hinged about).");
    prm.declare_entry("Number of normal modes",
                      "10",
                      Patterns::Integer(0),
                      "N fixed-interface normal modes kept besides the 6 x interfaces "
                      "constraint modes.");
    prm.declare_entry("Shift frequency",
                      "0",
                      Patterns::Double(0),
                      "f_s (Hz) of the fixed-interface eigensolver's shift -(2 pi f_s)^2; 0: "
                      "automatic, as in Frequency.");
    prm.declare_entry("Output file",
                      "",
                      Patterns::Anything(),
                      "The reduced-model file (HDF5, doc/formats.md); empty: BODY.rom.h5 in the "
                      "output directory.");
    prm.declare_entry("Modal damping",
                      "Adams",
                      Patterns::Anything(),
                      "Damping ratio of the flexible modes: Adams (Adams/Flex's default: 0.01 "
                      "below 100 Hz, 0.1 up to 1000 Hz, 1 above) or a number in [0, 1] for all; "
                      "rigid modes get 0.");
    prm.declare_entry("Mode shape VTU",
                      "true",
                      Patterns::Bool(),
                      "Write the orthonormalized modes' shapes to reduced_modes.pvd.");
    prm.leave_subsection();
  }

  ReductionAnalysis::ReductionAnalysis(const ModelInput &input, std::ostream &out)
      : input(input)
      , out(out)
      , model(input)
  {
    const std::string file = input.file();
    body                   = input.get("Reduction/Body");
    const auto &bodies     = model.body_ids();
    check_input(
        std::any_of(bodies.begin(), bodies.end(), [&](const auto &b) { return b.first == body; }),
        file + ": Reduction/Body: '" + body + "' is not one of the Bodies");
    const material_id  id   = model.body_id(body);
    const Tensor<1, 3> axis = text::parse_point(input.get("Reduction/Interface axis"),
                                                file + ": Reduction/Interface axis");
    check_input(axis.norm() > 0.0, file + ": Reduction/Interface axis has zero length");
    const auto names_list = input.get_list("Reduction/Interfaces");
    check_input(!names_list.empty(), file + ": Reduction/Interfaces: name at least one face");
    for (const auto &face : names_list)
      {
        const std::string ctx = file + ": Reduction/Interfaces";
        interfaces.push_back(model.solid().make_attachment(face, model.face_tag(face, ctx), axis));
        check_input(interfaces.back()->body() == id,
                    ctx + ": face '" + face + "' is not on body " + body);
      }
    BodyReduction::damping_ratio(input); // checked before the reduction
  }

  void
  ReductionAnalysis::print_summary(std::ostream &o) const
  {
    model.print_summary(o);
  }

  void
  ReductionAnalysis::run()
  {
    const std::string file = input.file();
    OutputParameters  output;
    output.parse(input);
    const std::string &dir   = output.directory;
    const auto         start = std::chrono::steady_clock::now();
    std::filesystem::create_directories(dir);
    input.write_effective(dir + "/parameters.prm");
    BodyReduction reduction(model,
                            body,
                            interfaces,
                            input.get_integer("Reduction/Number of normal modes"),
                            "Reduction/Number of normal modes");
    const auto   &rom      = reduction.rom;
    ReducedModel &r        = reduction.model;
    std::string   rom_file = input.get_path("Reduction/Output file");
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
    if (input.get_bool("Reduction/Mode shape VTU"))
      {
        VtuWriter vtu(model.solid(), dir, "reduced_modes");
        for (unsigned int k = 0; k < rom->size(); ++k)
          {
            Vector<double> shape = rom->modal_shape(k);
            shape /= shape.linfty_norm();
            vtu.write(k + 1, shape, Vector<double>());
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
