#include <flexmbd/base/input_error.h>
#include <flexmbd/postprocessing/stress_station.h>

#include <algorithm>

namespace flexmbd
{
  using namespace dealii;

  StressStation::StressStation(const SolidModel   &model,
                               const std::string  &name,
                               const Point<3>     &center,
                               const Tensor<1, 3> &axis,
                               const Tensor<1, 3> &up,
                               const double        half_width,
                               const double        half_height,
                               const unsigned int  samples_per_side)
      : station_name(name)
  {
    const std::string what = "Station " + name;
    check_input(axis.norm() > 0.0 && up.norm() > 0.0, what + ": Axis and Up must be nonzero");
    check_input(samples_per_side >= 1, what + ": Samples per side must be >= 1");
    check_input(half_width >= 0.0 && half_height >= 0.0,
                what + ": Half width and Half height must be >= 0");
    const Tensor<1, 3> e_axis = axis / axis.norm();
    Tensor<1, 3>       e2     = up - (up * e_axis) * e_axis;
    check_input(e2.norm() > 1e-12 * up.norm(), what + ": Up must not be parallel to Axis");
    e2 /= e2.norm();
    const Tensor<1, 3> e1    = cross_product_3d(e2, e_axis);
    const double       inset = 1.0 - 1e-6; // a surface point may miss its cell by round-off
    for (unsigned int i = 0; i < samples_per_side; ++i)
      for (unsigned int j = 0; j < samples_per_side; ++j)
        {
          const double s1 = samples_per_side == 1 ? 0.0 : -1.0 + 2.0 * i / (samples_per_side - 1.0);
          const double s2 = samples_per_side == 1 ? 0.0 : -1.0 + 2.0 * j / (samples_per_side - 1.0);
          const Point<3> p = center + inset * (s1 * half_width * e1 + s2 * half_height * e2);
          samples.emplace_back(model, p, what);
        }
  }

  double
  StressStation::von_mises(const FieldVector &u) const
  {
    double vm = 0.0;
    // The samples this rank evaluates, then the largest over the ranks: one reduction.
    for (const auto &s : samples)
      if (s.is_local())
        vm = std::max(vm, von_mises_stress(s.local_cauchy_stress(u)));
    if (!samples.empty())
      vm = Utilities::MPI::max(vm, samples.front().communicator());
    return vm;
  }

  dealii::FullMatrix<double>
  StressStation::stress_shapes(const std::vector<dealii::Vector<double>> &fields,
                               const SymmetricTensor<4, 3>               &C0) const
  {
    // The reductions' fields are serial (one rank): each as a FieldVector of the same size.
    dealii::FullMatrix<double> shapes(fields.size(), 6 * samples.size());
    FieldVector                field;
    for (unsigned int k = 0; k < fields.size(); ++k)
      for (unsigned int p = 0; p < samples.size(); ++p)
        {
          if (p == 0)
            {
              field.reinit(fields[k].size());
              std::copy(fields[k].begin(), fields[k].end(), field.begin());
            }
          const SymmetricTensor<2, 3> sigma = C0 * symmetrize(samples[p].gradient(field));
          const double                c[6]  = {
                              sigma[0][0], sigma[1][1], sigma[2][2], sigma[0][1], sigma[0][2], sigma[1][2]};
          for (unsigned int i = 0; i < 6; ++i)
            shapes(k, 6 * p + i) = c[i];
        }
    return shapes;
  }
} // namespace flexmbd
