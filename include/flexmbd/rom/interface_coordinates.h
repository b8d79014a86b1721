#pragma once

#include <flexmbd/joints/attachment.h>

#include <array>
#include <string>
#include <utility>
#include <vector>

namespace flexmbd
{
  using dealii::Vector;

  /** A linear functional of u: sum over (dof, weight) of weight u_dof. */
  using SparseRow = std::vector<std::pair<unsigned int, double>>;

  /**
   * The six boundary coordinates of a Craig–Bampton interface (doc/theory.md Sec. 9, Eq. 30,
   * built on the face functionals of Sec. 6): the face's mean translation t (global x, y, z)
   * and its small mean rotation about the frame (e, e_h, e_xi = e x e_h) of the attachment,
   * from the face directors:
   *
   *   theta_e = d_h . e_xi,   theta_h = -d . e_xi,   theta_xi = d . e_h,
   *
   * the linearization of the very functionals the FE joints use, so reduced and full joints act
   * on the same thing. All six are linear in u and vanish in the reference configuration.
   */
  class InterfaceCoordinates
  {
  public:
    explicit InterfaceCoordinates(const Attachment &attachment);

    /** Row k of the six (k = 0..2: t_x, t_y, t_z; 3: theta_e; 4: theta_h; 5: theta_xi). */
    const SparseRow &
    row(unsigned int k) const
    {
      return rows[k];
    }
    /** c_k . u */
    double
    value(unsigned int k, const dealii::Vector<double> &u) const;
    /** Labels for files and tables: NAME_tx ... NAME_rxi. */
    std::string
    label(unsigned int k) const;
    const Attachment &
    attachment() const
    {
      return face;
    }

  private:
    const Attachment        &face;
    std::array<SparseRow, 6> rows;
  };
} // namespace flexmbd
