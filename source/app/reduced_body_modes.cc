#include <flexmbd/app/reduced_body_modes.h>
#include <flexmbd/base/input_error.h>
#include <flexmbd/rom/attached_frame_modes.h>
#include <flexmbd/rom/modal_damping.h>

namespace flexmbd
{
  using namespace dealii;

  ReducedBodyModes::ReducedBodyModes(const ReducedModel &rom,
                                     const Tensor<1, 3> &center_of_mass,
                                     const std::string  &frame_interface,
                                     const double        modal_damping,
                                     const std::string  &context)
      : rom(rom)
      , origin(center_of_mass)
  {
    const unsigned int size = rom.size();
    if (!frame_interface.empty())
      {
        const int f = rom.find_interface(frame_interface);
        check_input(f >= 0,
                    context + "/Frame interface: " + frame_interface +
                        " is not an interface of the reduced model (" + rom.interface_list() + ")");
        const AttachedFrameModes attached(rom.reduced_mass, rom.reduced_stiffness, f);
        Qf     = attached.transformation();
        lambda = attached.eigenvalues();
        zeta   = modal_damping_ratios(attached.frequencies(), 0, modal_damping);
        origin = Tensor<1, 3>(rom.reference_points[f]);
        return;
      }
    const auto &Q = rom.modal_transformation;
    Qf.reinit(size, size - 6);
    for (unsigned int k = 6; k < size; ++k)
      {
        for (unsigned int j = 0; j < size; ++j)
          Qf(j, k - 6) = Q(j, k);
        lambda.push_back(rom.modal_eigenvalues[k]);
        zeta.push_back(rom.modal_damping[k]);
      }
  }

  std::vector<Vector<double>>
  ReducedBodyModes::fields() const
  {
    std::vector<Vector<double>> modes;
    for (unsigned int k = 0; k < Qf.n(); ++k)
      {
        Vector<double> phi(rom.basis.front().size());
        for (unsigned int j = 0; j < Qf.m(); ++j)
          phi.add(Qf(j, k), rom.basis[j]);
        modes.push_back(std::move(phi));
      }
    return modes;
  }

  std::vector<FullMatrix<double>>
  ReducedBodyModes::geometric_stiffness() const
  {
    const unsigned int              m = Qf.m(), n = Qf.n();
    FullMatrix<double>              KQ(m, n);
    std::vector<FullMatrix<double>> cases;
    for (const auto &Kg : rom.geometric_stiffness)
      {
        FullMatrix<double> Kf(n, n);
        Kg.mmult(KQ, Qf);
        Qf.Tmmult(Kf, KQ);
        cases.push_back(std::move(Kf));
      }
    return cases;
  }
} // namespace flexmbd
