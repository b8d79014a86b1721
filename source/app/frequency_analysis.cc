#include <flexmbd/app/frequency_analysis.h>
#include <flexmbd/app/restart.h>
#include <flexmbd/base/input_error.h>
#include <flexmbd/base/wall_clock.h>
#include <flexmbd/postprocessing/run_info.h>
#include <flexmbd/postprocessing/vtu_writer.h>

#include <array>
#include <chrono>
#include <cmath>
#include <fstream>
#include <iomanip>

namespace flexmbd
{
  using namespace dealii;

  void
  FrequencyAnalysis::declare_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("Frequency");
    prm.declare_entry("Number of modes",
                      "10",
                      Patterns::Integer(1),
                      "Analysis = Frequency: how many modes, the nearest to the shift (rigid-body "
                      "and mechanism modes included, at about 0 Hz).");
    prm.declare_entry("Shift frequency",
                      "0",
                      Patterns::Double(0),
                      "f_s (Hz) of the shift sigma = -(2 pi f_s)^2 of the shift-invert "
                      "eigensolver: the modes nearest 0 Hz are found; a negative sigma keeps "
                      "K - sigma M definite for free bodies. 0: automatic (a first solve at 1 Hz, "
                      "then one at a tenth of the highest frequency found).");
    prm.declare_entry("Mode shape VTU",
                      "true",
                      Patterns::Bool(),
                      "Write each mode shape (scaled to a largest displacement of 1 length unit) "
                      "to modes/modes_NNNNN.vtu, listed in modes.pvd with the mode number as "
                      "time.");
    prm.leave_subsection();
  }

  FrequencyAnalysis::FrequencyAnalysis(const ModelInput &input, std::ostream &out)
      : input(input)
      , out(out)
      , model(input)
  {
    model.add_couplings();
    check_input(!model.has_nitsche_joints(),
                input.file() + ": Analysis = Frequency needs penalty joints (Nitsche's tangent "
                               "is not symmetric); set Enforcement = Penalty");
    parameters.n_modes         = input.get_integer("Frequency/Number of modes");
    parameters.shift_frequency = input.get_double("Frequency/Shift frequency");
    mode_shape_vtu             = input.get_bool("Frequency/Mode shape VTU");
  }

  void
  FrequencyAnalysis::run(const RunOptions &options)
  {
    restart::refuse(options, input.file(), "Frequency");
    const std::string              file  = input.file();
    const std::string             &dir   = model.open_output_directory();
    const auto                     start = std::chrono::steady_clock::now();
    SolidModel                    &solid = model.solid();
    const SparseMatrix<double>    &K     = model.reference_stiffness(true);
    std::unique_ptr<ModalAnalysis> modes;
    try
      {
        modes = std::make_unique<ModalAnalysis>(
            K, solid.serial_mass(), solid.prescribed_dofs(), parameters);
      }
    catch (const InputError &e)
      {
        throw InputError(file + ": Frequency/Number of modes: " + e.what());
      }

    // The table: frequencies and effective masses (phi^T M r_d)^2 for rigid translations r_d.
    std::array<Vector<double>, 3> translation;
    for (unsigned int d = 0; d < 3; ++d)
      {
        Tensor<1, 3> unit;
        unit[d] = 1.0;
        FieldVector rigid;
        solid.interpolate_rigid_velocity(unit, Tensor<1, 3>(), Tensor<1, 3>(), rigid);
        const Vector<double> r = serial_vector(rigid);
        translation[d].reinit(r.size());
        solid.serial_mass().vmult(translation[d], r);
      }
    std::ofstream table(dir + "/frequencies.csv");
    table << "# flexmbd " << FLEXMBD_VERSION << "\n# input: " << file
          << "\n# mesh: " << model.mesh_file()
          << "\n# modes of K phi = omega^2 M phi at t = 0, mass-normalized; effective masses in "
             "the model's mass unit; largest relative residual "
          << modes->residual() << "\n";
    table << "mode,frequency_Hz,omega_squared,effective_mass_x,effective_mass_y,effective_mass_z\n";
    table << std::setprecision(10);
    std::unique_ptr<VtuWriter> vtu;
    if (mode_shape_vtu)
      vtu = std::make_unique<VtuWriter>(solid, dir, "modes");
    out << "  largest relative eigen-residual " << modes->residual()
        << "\n  mode   frequency (Hz)\n";
    for (unsigned int k = 0; k < modes->n_modes(); ++k)
      {
        const Vector<double> &phi = modes->mode(k);
        table << k + 1 << ',' << modes->frequency(k) << ',' << modes->eigenvalue(k);
        for (unsigned int d = 0; d < 3; ++d)
          table << ',' << std::pow(phi * translation[d], 2);
        table << '\n';
        out << "  " << std::setw(4) << k + 1 << "   " << std::setprecision(8) << modes->frequency(k)
            << '\n';
        if (vtu)
          {
            FieldVector shape = serial_field(phi);
            shape /= shape.linfty_norm();
            vtu->write(k + 1, shape, FieldVector());
          }
      }
    const double wall = seconds_since(start);
    RunInfo      info(dir + "/run_info.json");
    info.set("model", file);
    info.set("analysis", "frequency");
    info.set("dofs", solid.n_dofs());
    info.set("modes", modes->n_modes());
    info.set("wall_seconds", wall);
    info.write("completed");
    out << "  done: " << modes->n_modes() << " modes, " << std::setprecision(4) << wall
        << " s wall\n";
  }
} // namespace flexmbd
