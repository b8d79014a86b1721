#include <flexmbd/postprocessing/rotating_frame.h>

#include <cmath>

namespace flexmbd
{
  RotatingFrame::RotatingFrame(const Tensor<1, 3>           &centre,
                               const Tensor<1, 3>           &axis,
                               std::function<double(double)> angle)
      : c(centre)
      , e(axis / axis.norm())
      , theta(std::move(angle))
  {
  }

  Tensor<1, 3>
  RotatingFrame::rotate_back(const Tensor<1, 3> &v, const double phi) const
  {
    const double cs = std::cos(phi), sn = std::sin(phi);
    return cs * v - sn * dealii::cross_product_3d(e, v) + (1.0 - cs) * (e * v) * e;
  }

  Tensor<1, 3>
  RotatingFrame::displacement(const Tensor<1, 3> &x, const Tensor<1, 3> &X, const double t) const
  {
    return rotate_back(x - c, theta(t)) - (X - c);
  }
} // namespace flexmbd
