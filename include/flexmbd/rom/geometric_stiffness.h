#pragma once

#include <deal.II/lac/full_matrix.h>
#include <deal.II/lac/sparse_matrix.h>
#include <deal.II/lac/vector.h>

#include <flexmbd/body/solid_model.h>
#include <flexmbd/rom/interface_coordinates.h>

#include <string>
#include <vector>

namespace flexmbd
{
  using dealii::Vector;

  /**
   * The geometric (initial-stress) stiffness of a reduced body (doc/theory.md Sec. 9.3), after
   * Wallrapp & Schwertassek's first-order terms: the stress that a floating body carries is
   * linear in a few load factors s_k of its motion, and so is the stiffness that stress adds,
   *
   *   K_g(s) = sum_k s_k K_g,k,   (K_g,k)_ab = int sigma_k : (grad t_a^T grad t_b) dV,
   *
   * over the basis fields t_a, with sigma_k = C_0 : sym(grad u_k) the stress of unit load case k.
   * The cases, each computed once at reduction time by a static FE solve with inertia relief
   * (the load's resultant balanced by the rigid-body accelerations it would cause, so the free
   * body's static problem is well posed):
   *  - 6 centrifugal cases about the frame origin X0 (the centre of mass), the load
   *    rho (tr W I - W)(X - X0) for W = e_i e_j^T + e_j e_i^T (W = e_i e_i^T on the diagonal);
   *    s = omega_i omega_j, omega the body-frame angular velocity;
   *  - 6 per interface: the loads conjugate to its six coordinates (a unit force along x, y, z;
   *    a unit moment about e, e_h, e_xi), s = the force and moment components that the joints
   *    and moment loads apply there, in the body frame.
   * Uniform translational and angular accelerations need no cases: their loads are rigid-body
   * inertia fields, which inertia relief balances exactly; their stresses come in through the
   * interface forces that cause them.
   */
  class GeometricStiffness
  {
  public:
    /**
     * For body @p body of @p solid with stiffness @p K (excluded DoFs: other bodies,
     * prescribed ones), interfaces @p interfaces, the K_g,k projected on @p basis.
     */
    GeometricStiffness(const SolidModel                        &solid,
                       dealii::types::material_id               body,
                       const dealii::SparseMatrix<double>      &K,
                       const std::vector<bool>                 &excluded,
                       const std::vector<InterfaceCoordinates> &interfaces,
                       const std::vector<Vector<double>>       &basis);

    /** Names: w_xx, w_yy, w_zz, w_xy, w_xz, w_yz, then FACE_Fx, _Fy, _Fz, _Me, _Mh, _Mxi. */
    const std::vector<std::string> &
    case_names() const
    {
      return names;
    }
    /** K_g,k over the basis (size x size, symmetric). */
    const std::vector<dealii::FullMatrix<double>> &
    matrices() const
    {
      return K_g;
    }
    /** The relieved static displacement of case k (mass-orthogonal to the rigid motions). */
    const Vector<double> &
    displacement(unsigned int k) const
    {
      return u[k];
    }
    static constexpr unsigned int n_centrifugal = 6;

  private:
    std::vector<std::string>                names;
    std::vector<Vector<double>>             u;
    std::vector<dealii::FullMatrix<double>> K_g;
  };
} // namespace flexmbd
