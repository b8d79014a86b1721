#pragma once

#include <deal.II/base/tensor.h>
#include <deal.II/lac/full_matrix.h>
#include <deal.II/lac/vector.h>

#include <flexmbd/multibody/body_pose.h>
#include <flexmbd/multibody/interface_load.h>
#include <flexmbd/multibody/kept_coordinates.h>

#include <array>
#include <string>
#include <vector>

namespace flexmbd
{
  using dealii::FullMatrix;

  /**
   * Where joints and loads attach to a body of the multibody model (a marker, as Exudyn's
   * markers are what its joints and loads attach to): one interface of the body, a face of the
   * mesh, with its reference point in the body frame and its kinematics in the modal
   * coordinates eta (doc/theory.md Sec. 10). The face's mean point moves to
   * x = R + A (offset + t(eta)) and a vector c it carries to w(c) = A (c + theta(eta) x c),
   * with t and theta its translation and small rotation coordinates (frame axes): Phi_t eta and
   * Phi_r eta, the same face functionals the FE joints and the Craig–Bampton boundary
   * coordinates use, and with second-order kinematics (set_second_order) -1/2 eta^T K_c eta more
   * along each coordinate's axis. These and their Jacobians are kept while eta stays the same,
   * bit for bit (a joint asks for them several times per evaluation). A face built without
   * modes (a rigid body's) moves with the frame.
   */
  class InterfaceMarker
  {
  public:
    /** A face that moves with the frame: set name and offset. */
    InterfaceMarker() = default;

    /**
     * Interface @p f of a Craig–Bampton body from the coordinates Q of its flexible modes in T
     * (column k: mode k): the boundary coordinates of a field T c are c's first 6 x interfaces
     * entries, (t_x, t_y, t_z, theta_e, theta_h, theta_xi) per interface, so mode k moves the
     * face by Q(6 f + 0..2, k) and turns it by Q(6 f + 3..5, k) about (e, e_h, e x e_h), the
     * joint axis @p e and the in-plane axis @p e_h of the reduction (frame axes).
     */
    InterfaceMarker(const std::string        &name,
                    const Tensor<1, 3>       &offset,
                    const FullMatrix<double> &Q,
                    unsigned int              f,
                    const Tensor<1, 3>       &e,
                    const Tensor<1, 3>       &e_h);

    std::string  name;   ///< the interface's name (a physical group of the mesh)
    Tensor<1, 3> offset; ///< reference point - X0 (frame axes, mm)

    /** The number of modal coordinates the face moves with. */
    unsigned int
    n_modes() const
    {
      return translation_modes.n();
    }
    /** Fit the face to a body with @p n flexible modes: a face built without modes moves with
     *  the frame (zero mode columns); one with modes must have @p n. */
    void
    fit_to_modes(unsigned int n);

    /**
     * Give the face's coordinates a second-order part (doc/theory.md Sec. 9.3): coordinate c
     * of (t_x, t_y, t_z, theta_e, theta_h, theta_xi) gains -1/2 eta^T K_c eta, K_c (@p cases,
     * six, over the flexible modes) the geometric stiffness of its unit load case: the face's
     * shortening conjugate to that load (a pulled bar's chord shortens as it bends). A
     * joint's reaction then stiffens the body through B^T lambda, and does no work. None
     * (empty): the face moves linearly in eta.
     */
    void
    set_second_order(std::vector<FullMatrix<double>> cases);
    /** Whether the face's coordinates have a second-order part. */
    bool
    has_second_order() const
    {
      return !second_order.empty();
    }

    /** Mean face translation t(eta) = Phi_t eta (+ its second-order part), frame axes. */
    const Tensor<1, 3> &
    translation(const Vector<double> &eta) const;
    /** Small face rotation theta(eta) = Phi_r eta (+ its second-order part), frame axes. */
    const Tensor<1, 3> &
    rotation(const Vector<double> &eta) const;
    /** d translation / d eta at @p eta (3 x n). */
    const FullMatrix<double> &
    translation_jacobian(const Vector<double> &eta) const;
    /** d rotation / d eta at @p eta (3 x n). */
    const FullMatrix<double> &
    rotation_jacobian(const Vector<double> &eta) const;

    /** The face's mean point x = R + A (offset + t(eta)) at @p pose (global, mm). */
    Tensor<1, 3>
    point(const BodyPose &pose) const;
    /** The vector w(c) = A (c + theta(eta) x c) the face carries for @p c (frame axes) at
     *  @p pose (global axes). */
    Tensor<1, 3>
    carried_vector(const BodyPose &pose, const Tensor<1, 3> &c) const;
    /** @p sign times d x / d(dR, dpi, deta) at @p pose, component d into row @p row + d of
     *  @p B, from column @p column (the body's first velocity). */
    void
    add_point_jacobian(const BodyPose     &pose,
                       double              sign,
                       FullMatrix<double> &B,
                       unsigned int        row,
                       unsigned int        column) const;
    /** @p weight^T d w(c) / d(dpi, deta) at @p pose added to row @p row of @p B, from column
     *  @p column + 3 (the body's rotation and modal velocities). */
    void
    add_carried_vector_jacobian(const BodyPose     &pose,
                                const Tensor<1, 3> &c,
                                const Tensor<1, 3> &weight,
                                FullMatrix<double> &B,
                                unsigned int        row,
                                unsigned int        column) const;
    /** Adds to @p Q (from @p column, the body's first velocity) the generalized forces of a
     *  couple @p moment (frame axes, N mm) on the face: its virtual work
     *  moment . (dpi + (dtheta/deta) deta). */
    void
    add_moment_forces(const BodyPose     &pose,
                      const Tensor<1, 3> &moment,
                      Vector<double>     &Q,
                      unsigned int        column) const;
    /** The factors of the face's six unit load cases for @p load (frame axes): the force's
     *  components and the moment about e, e_h, e x e_h (doc/theory.md Sec. 9.3). */
    std::array<double, 6>
    load_components(const InterfaceLoad &load) const;

  private:
    /** The four kinematic quantities at @p eta, recomputed unless they are kept for it. */
    void
    update(const Vector<double> &eta) const;

    FullMatrix<double> translation_modes; ///< 3 x n: mean face translation per mode
    FullMatrix<double> rotation_modes;    ///< 3 x n: small face rotation per mode
    /** The axes of the face's rotation coordinates (frame axes): the joint axis e and the
     *  in-plane e_h of the reduction (zero for a rigid body's face). */
    Tensor<1, 3>                    e, e_h;
    std::vector<FullMatrix<double>> second_order;

    mutable KeptCoordinates    kept_at;
    mutable Tensor<1, 3>       kept_translation, kept_rotation;
    mutable FullMatrix<double> kept_translation_jacobian, kept_rotation_jacobian;
    mutable Vector<double>     K_eta; ///< scratch: K_c eta
  };
} // namespace flexmbd
