// Craig–Bampton reduction of a free 10 x 10 x 400 mm bar (16 Q2, 1 x 1) with its two end faces
// as interfaces (the six face coordinates each) and 10 fixed-interface modes:
//  - the reduced free-interface frequencies against the full FE free-free bar, every mode below
//    0.6 of the cut-off (the highest fixed-interface frequency kept) within 1 %; six rigid
//    modes (near the cut-off the reduced model misses modes, as any truncated basis does);
//  - statics are exact: a moment on face B with face A held (in the mean) gives the full FE
//    displacement field to round-off, and beam theory's tip rotation and deflection to 1 %;
//  - the orthonormalized modes are M^-orthonormal.

#include <deal.II/base/hdf5.h>
#include <deal.II/base/mpi.h>
#include <deal.II/grid/grid_generator.h>

#include <flexmbd/base/input_error.h>
#include <flexmbd/body/solid_model.h>
#include <flexmbd/materials/st_venant_kirchhoff.h>
#include <flexmbd/postprocessing/stress_station.h>
#include <flexmbd/rom/craig_bampton.h>
#include <flexmbd/rom/geometric_stiffness.h>
#include <flexmbd/rom/modal_analysis.h>
#include <flexmbd/rom/reduced_model.h>
#include <flexmbd/rom/saddle_point_solver.h>

#include <fstream>

#include "check.h"
#include "free_bar.h"
#include <hdf5.h>

using namespace dealii;
using namespace flexmbd;

int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  const test::FreeBar              bar;
  const double                     E = bar.E, nu = bar.nu, rho = bar.rho, a = bar.a, L = bar.L;
  const SolidModel                &model  = *bar.model;
  const auto                      &face_A = bar.face_A, &face_B = bar.face_B;
  const unsigned int               n = model.n_dofs();
  const SparseMatrix<double>      &K = *bar.K;
  const SparseMatrix<double>      &M = model.serial_mass();
  const std::vector<bool>          none(n, false);

  const std::vector<InterfaceCoordinates> interfaces = {InterfaceCoordinates(*face_A),
                                                        InterfaceCoordinates(*face_B)};
  CraigBampton::Parameters                cp;
  cp.n_normal_modes = 10;
  const CraigBampton rom(K, M, none, interfaces, cp);
  const double       cut_off = rom.fixed_interface_frequencies().back();
  std::cout << "reduced size " << rom.size() << " (12 boundary + " << rom.n_normal()
            << " fixed-interface modes up to " << cut_off << " Hz)\n";

  ModalAnalysis::Parameters mp;
  mp.n_modes = 20;
  const ModalAnalysis full(K, M, none, mp);
  double              first_elastic = full.frequency(6);
  for (unsigned int k = 0; k < 6; ++k)
    test::check_below("reduced rigid mode " + std::to_string(k + 1) + ": f / first elastic",
                      rom.modal_frequency(k) / first_elastic,
                      1e-4);
  unsigned int compared = 0;
  for (unsigned int k = 6; k < rom.size() && k < full.n_modes(); ++k)
    if (full.frequency(k) < 0.6 * cut_off)
      {
        test::check_close("mode " + std::to_string(k + 1) + " reduced vs full (Hz)",
                          rom.modal_frequency(k),
                          full.frequency(k),
                          0.01);
        ++compared;
      }
  test::check_below("modes compared below 0.6 cut-off (at least 6): -count", -double(compared), -6);

  // Orthonormality Q^T M^ Q = I.
  const auto        &Q = rom.modal_transformation();
  FullMatrix<double> MQ(rom.size(), rom.size()), QMQ(rom.size(), rom.size());
  rom.reduced_mass().mmult(MQ, Q);
  Q.Tmmult(QMQ, MQ);
  double worst = 0.0;
  for (unsigned int i = 0; i < rom.size(); ++i)
    for (unsigned int j = 0; j < rom.size(); ++j)
      worst = std::max(worst, std::abs(QMQ(i, j) - (i == j ? 1.0 : 0.0)));
  test::check_below("max |Q^T M^ Q - I|", worst, 1e-9);

  // Statics: face A held in the mean (its six coordinates zero), moment M0 about z on face B.
  const double           M0 = 1000.0;
  std::vector<SparseRow> hold;
  for (unsigned int k = 0; k < 6; ++k)
    hold.push_back(interfaces[0].row(k));
  Vector<double> f(n), u_full;
  for (const auto &[dof, w] : interfaces[1].row(3))
    f[dof] += M0 * w; // virtual work M0 delta(theta_e)
  SaddlePointSolver(K, hold, none).solve(f, Vector<double>(6), u_full);
  // Reduced: only the B coordinates are free; their generalized force is M0 on theta_e.
  FullMatrix<double> K_BB(6, 6);
  for (unsigned int i = 0; i < 6; ++i)
    for (unsigned int j = 0; j < 6; ++j)
      K_BB(i, j) = rom.reduced_stiffness()(6 + i, 6 + j);
  K_BB.gauss_jordan();
  Vector<double> load(6), q(6);
  load[3] = M0;
  K_BB.vmult(q, load);
  Vector<double> u_reduced(n);
  for (unsigned int j = 0; j < 6; ++j)
    u_reduced.add(q[j], rom.basis_vector(6 + j));
  Vector<double> diff(u_reduced);
  diff -= u_full;
  test::check_below("static field: max |reduced - full| / max |full|",
                    diff.linfty_norm() / u_full.linfty_norm(),
                    1e-8);
  const double EI = E * std::pow(a, 4) / 12;
  test::check_close(
      "tip rotation theta_e(B) vs M L / EI", interfaces[1].value(3, u_full), M0 * L / EI, 0.01);
  test::check_close("tip deflection t_y(B) vs M L^2 / (2 EI)",
                    interfaces[1].value(1, u_full),
                    M0 * L * L / (2 * EI),
                    0.01);

  // The reduced-model file: written once, read back bit for bit; bad files are input errors.
  ReducedModel file_model;
  file_model.body             = "BAR";
  file_model.mesh             = "generated 16 x 1 x 1";
  file_model.youngs_modulus   = E;
  file_model.poissons_ratio   = nu;
  file_model.density          = rho;
  file_model.n_dofs           = n;
  file_model.n_normal         = rom.n_normal();
  file_model.interface_names  = {"A", "B"};
  file_model.reference_points = {face_A->reference_point(), face_B->reference_point()};
  file_model.axes             = {Point<3>(face_A->axis()), Point<3>(face_B->axis())};
  file_model.inplane_axes = {Point<3>(face_A->inplane_axis()), Point<3>(face_B->inplane_axis())};
  file_model.reduced_mass = rom.reduced_mass();
  file_model.reduced_stiffness           = rom.reduced_stiffness();
  file_model.modal_transformation        = rom.modal_transformation();
  file_model.modal_eigenvalues           = rom.modal_eigenvalues();
  file_model.fixed_interface_frequencies = rom.fixed_interface_frequencies();
  for (unsigned int k = 0; k < rom.size(); ++k)
    file_model.basis.push_back(rom.basis_vector(k));
  file_model.modal_damping.assign(rom.size(), 0.01);
  // A stress station at mid-span: the small-strain stress shapes of the basis; the static
  // solution above recovered from them must give beam theory's bending stress 6 M / a^3.
  const StressStation         mid(model,
                          "MID",
                          Point<3>(L / 2, 0, 0),
                          Tensor<1, 3>({1, 0, 0}),
                          Tensor<1, 3>({0, 1, 0}),
                          a / 2,
                          a / 2,
                          5);
  const auto                 &samples = mid.sample_points();
  FullMatrix<double>          shapes(rom.size(), 6 * samples.size());
  const SymmetricTensor<4, 3> C0 = bar.material->linear_elasticity_tensor();
  for (unsigned int k = 0; k < rom.size(); ++k)
    for (unsigned int p = 0; p < samples.size(); ++p)
      {
        const SymmetricTensor<2, 3> sigma =
            C0 * symmetrize(samples[p].gradient(serial_field(rom.basis_vector(k))));
        const double c[6] = {
            sigma[0][0], sigma[1][1], sigma[2][2], sigma[0][1], sigma[0][2], sigma[1][2]};
        for (unsigned int i = 0; i < 6; ++i)
          shapes(k, 6 * p + i) = c[i];
      }
  file_model.station_names    = {"MID"};
  file_model.station_stresses = {shapes};
  double largest_vm           = 0.0;
  for (unsigned int p = 0; p < samples.size(); ++p)
    {
      SymmetricTensor<2, 3> sigma;
      for (unsigned int j = 0; j < 6; ++j)
        {
          const unsigned int k = 6 + j; // the B coordinates' constraint modes
          sigma[0][0] += q[j] * shapes(k, 6 * p + 0);
          sigma[1][1] += q[j] * shapes(k, 6 * p + 1);
          sigma[2][2] += q[j] * shapes(k, 6 * p + 2);
          sigma[0][1] += q[j] * shapes(k, 6 * p + 3);
          sigma[0][2] += q[j] * shapes(k, 6 * p + 4);
          sigma[1][2] += q[j] * shapes(k, 6 * p + 5);
        }
      largest_vm = std::max(largest_vm, von_mises_stress(sigma));
    }
  test::check_close("modal stress recovery at mid-span: max von Mises vs 6 M / a^3 (MPa)",
                    largest_vm,
                    6 * M0 / std::pow(a, 3),
                    0.01);
  {
    std::vector<Vector<double>> basis;
    for (unsigned int k = 0; k < rom.size(); ++k)
      basis.push_back(rom.basis_vector(k));
    const GeometricStiffness stiffening(model, 1, K, none, interfaces, basis);
    file_model.geometric_load_cases = stiffening.case_names();
    file_model.geometric_stiffness  = stiffening.matrices();
  }
  file_model.save("bar.rom.h5");
  const ReducedModel back    = ReducedModel::load("bar.rom.h5");
  double             largest = 0.0;
  for (unsigned int i = 0; i < rom.size(); ++i)
    for (unsigned int j = 0; j < rom.size(); ++j)
      largest = std::max({largest,
                          std::abs(back.reduced_mass(i, j) - rom.reduced_mass()(i, j)),
                          std::abs(back.modal_transformation(i, j) - Q(i, j))});
  for (unsigned int k = 0; k < rom.size(); ++k)
    {
      Vector<double> d(back.basis[k]);
      d -= rom.basis_vector(k);
      largest = std::max(largest, d.linfty_norm());
    }
  test::check_below("file round trip: largest difference", largest, 0.0);
  test::check_below("file round trip: interfaces -count", -double(back.interface_names.size()), -2);
  double stress_difference = 0.0;
  for (unsigned int i = 0; i < shapes.m(); ++i)
    for (unsigned int j = 0; j < shapes.n(); ++j)
      stress_difference =
          std::max(stress_difference, std::abs(back.station_stresses[0](i, j) - shapes(i, j)));
  test::check_below("file round trip: station stress shapes", stress_difference, 0.0);
  double geometric_difference =
      back.geometric_load_cases == file_model.geometric_load_cases ? 0 : 1;
  for (unsigned int c = 0; c < file_model.geometric_stiffness.size(); ++c)
    for (unsigned int i = 0; i < rom.size(); ++i)
      for (unsigned int j = 0; j < rom.size(); ++j)
        geometric_difference = std::max(
            geometric_difference,
            std::abs(back.geometric_stiffness[c](i, j) - file_model.geometric_stiffness[c](i, j)));
  test::check_below("file round trip: 18 load cases' names and K_g,k (format 2)",
                    geometric_difference + std::abs(back.geometric_stiffness.size() - 18.0),
                    0.0);
  {
    // A file of format 1 (written before the geometric stiffness existed) reads as a body
    // without it.
    {
      // Overwrite the attribute in place (the HDF5 C library; deal.II only creates them).
      const hid_t file      = H5Fopen("bar.rom.h5", H5F_ACC_RDWR, H5P_DEFAULT);
      const hid_t attribute = H5Aopen(file, "format_version", H5P_DEFAULT);
      const int   one       = 1;
      H5Awrite(attribute, H5T_NATIVE_INT, &one);
      H5Aclose(attribute);
      H5Fclose(file);
    }
    const ReducedModel v1 = ReducedModel::load("bar.rom.h5");
    test::check_below("format 1 file: read, version 1, no K_g,k (0 = yes)",
                      (v1.file_format_version == 1 ? 0 : 1) + double(v1.geometric_stiffness.size()),
                      0.0);
  }
  const auto expect_input_error = [](const std::string &what, const std::string &file) {
    bool caught = false;
    try
      {
        ReducedModel::load(file);
      }
    catch (const InputError &e)
      {
        caught = std::string(e.what()).find(file) != std::string::npos;
        std::cout << "  " << what << ": " << e.what() << '\n';
      }
    test::check_below(what + " is an input error naming the file (0 = yes)", caught ? 0 : 1, 0);
  };
  expect_input_error("missing file", "no_such.rom.h5");
  {
    std::ofstream corrupt("corrupt.rom.h5");
    corrupt << "this is not HDF5\n";
  }
  expect_input_error("corrupt file", "corrupt.rom.h5");
  {
    HDF5::File partial("truncated.rom.h5", HDF5::File::FileAccessMode::create);
    partial.set_attribute("format", std::string("flexmbd reduced model"));
    partial.set_attribute("format_version", 1);
  }
  expect_input_error("HDF5 file without the data", "truncated.rom.h5");
  return test::result();
}
