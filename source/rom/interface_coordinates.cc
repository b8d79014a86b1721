#include <flexmbd/rom/interface_coordinates.h>

namespace flexmbd
{
  InterfaceCoordinates::InterfaceCoordinates(const Attachment &attachment)
      : face(attachment)
  {
    const Tensor<1, 3> e = attachment.axis(), e_h = attachment.inplane_axis();
    const Tensor<1, 3> e_xi = dealii::cross_product_3d(e, e_h);
    for (const auto &w : attachment.weights())
      {
        const unsigned int c = w.component;
        rows[c].emplace_back(w.dof, w.translation);
        // d = e + sum axial u, d_h = e_h + sum inplane u (Attachment): small rotations.
        rows[3].emplace_back(w.dof, w.inplane * e_xi[c]);
        rows[4].emplace_back(w.dof, -w.axial * e_xi[c]);
        rows[5].emplace_back(w.dof, w.axial * e_h[c]);
      }
  }

  double
  InterfaceCoordinates::value(const unsigned int k, const dealii::Vector<double> &u) const
  {
    double s = 0.0;
    for (const auto &[dof, weight] : rows[k])
      s += weight * u[dof];
    return s;
  }

  std::string
  InterfaceCoordinates::label(const unsigned int k) const
  {
    static const char *suffix[] = {"_tx", "_ty", "_tz", "_re", "_rh", "_rxi"};
    return face.name() + suffix[k];
  }
} // namespace flexmbd
