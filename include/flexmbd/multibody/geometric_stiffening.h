#pragma once

#include <deal.II/base/tensor.h>
#include <deal.II/lac/full_matrix.h>
#include <deal.II/lac/vector.h>

#include <flexmbd/multibody/interface_load.h>
#include <flexmbd/multibody/interface_marker.h>
#include <flexmbd/multibody/kept_coordinates.h>

#include <vector>

namespace flexmbd
{
  /**
   * The geometric stiffening of a reduced body (doc/theory.md Sec. 9.3): the geometric
   * stiffness K_g,c of its unit load cases over the flexible modes, one n x n matrix per case,
   * the six centrifugal cases (omega_i omega_j: xx, yy, zz, xy, xz, yz) then six per interface
   * in the body's order (force x, y, z; moment about e, e_h, e x e_h), and how they enter the
   * equations of motion.
   *
   * With second-order kinematics (a mean-axis frame) the stiffening comes from the
   * second-order displacement the cases stand for: the interface cases become the faces'
   * second-order coordinates (InterfaceMarker::set_second_order), so the loads on a face
   * stiffen the body through its kinematics, and the centrifugal cases enter the kinetic
   * energy as -1/2 omega^T H(eta) omega, omega^T H omega = eta^T K_g(omega) eta (the rotational
   * inertia a shortening body loses): the equations stay conservative. Otherwise (a frame
   * attached to an interface, whose face cannot shorten) every case is a force -K_g(s) eta with
   * s from the current motion and interface loads (first order, not conservative).
   *
   * The products K_g,c eta of the cases that act as forces are kept while eta stays the same.
   */
  class GeometricStiffening
  {
  public:
    /** No stiffening. */
    GeometricStiffening() = default;
    /** Stiffening by @p cases (6 + 6 x faces.size(), each n x n) of a body with the
     *  interfaces @p faces; with @p second_order_kinematics the faces get their cases as
     *  second-order coordinates, otherwise they move linearly in eta. */
    GeometricStiffening(std::vector<FullMatrix<double>> cases,
                        bool                            second_order_kinematics,
                        std::vector<InterfaceMarker>   &faces);

    /** Whether there are cases at all. */
    bool
    is_active() const
    {
      return !geometric.empty();
    }
    /** Whether the centrifugal cases are kinetic energy and the interface cases the faces'
     *  kinematics (a mean-axis frame). */
    bool
    has_second_order_kinematics() const
    {
      return second_order_inertia;
    }
    /** Whether the loads on an interface act through forces -K_g(s) eta (first order, on a
     *  body with interfaces): only then do the forces depend on the multipliers. */
    bool
    interface_loads_act_as_forces() const
    {
      return is_active() && !second_order_inertia && geometric.size() > 6;
    }

    /** The cases' load factors s: omega_i omega_j from the body-frame angular velocity in
     *  @p v (at @p offset), and the load components of @p loads, one per interface of
     *  @p faces (InterfaceMarker::load_components). */
    std::vector<double>
    load_factors(const Vector<double>               &v,
                 unsigned int                        offset,
                 const std::vector<InterfaceMarker> &faces,
                 const std::vector<InterfaceLoad>   &loads) const;

    /** Adds the kinetic energy's -H(@p eta) to the rotation block of @p M at @p offset (second
     *  order kinematics only). */
    void
    add_mass_matrix(const Vector<double> &eta, FullMatrix<double> &M, unsigned int offset) const;
    /** The rotational quadratic-velocity force of the kinetic energy's
     *  -1/2 omega^T H(eta) omega at (eta, v): d/dt(-H omega) + omega x (-H omega) moved to the
     *  right-hand side, H' omega + omega x (H omega) (second-order kinematics only). */
    Tensor<1, 3>
    rotation_forces(const Vector<double> &eta, const Vector<double> &v, unsigned int offset) const;

    /** Adds the geometric-stiffness forces -K_g(s) eta to the modal forces of @p Q (the cases
     *  that act as forces). */
    void
    add_forces(const Vector<double>               &eta,
               const Vector<double>               &v,
               const std::vector<InterfaceMarker> &faces,
               const std::vector<InterfaceLoad>   &loads,
               Vector<double>                     &Q,
               unsigned int                        offset) const;
    /** Adds to the modal forces of @p Q the part of -K_g(s) eta that @p load on interface
     *  @p f (@p face) alone gives: its six cases. */
    void
    add_interface_forces(const Vector<double>  &eta,
                         unsigned int           f,
                         const InterfaceMarker &face,
                         const InterfaceLoad   &load,
                         Vector<double>        &Q,
                         unsigned int           offset) const;
    /** 1/2 eta^T K_g(s) eta over the cases that act as forces alone (0 with second-order
     *  kinematics, where the centrifugal part is kinetic energy and the faces' part does no
     *  work). */
    double
    energy(const Vector<double>               &eta,
           const Vector<double>               &v,
           const std::vector<InterfaceMarker> &faces,
           const std::vector<InterfaceLoad>   &loads,
           unsigned int                        offset) const;

  private:
    /** Whether case @p c acts as a force (centrifugal, or an interface's without second-order
     *  kinematics) rather than through a face's kinematics. */
    bool
    acts_as_force(unsigned int c) const
    {
      return c < 6 || !second_order_inertia;
    }
    /** H(eta) with omega^T H omega = eta^T K_g(omega) eta (the centrifugal cases), and, with
     *  @p eta_dot, its rate. */
    Tensor<2, 3>
    centrifugal_inertia(const Vector<double> &eta, const double *eta_dot = nullptr) const;
    /** K_g,c eta for every case c that acts as a force (n per case, case-major; zero for the
     *  others), kept while eta is the same. */
    const std::vector<double> &
    geometric_products(const Vector<double> &eta) const;

    unsigned int                    n = 0;     ///< flexible modes
    std::vector<FullMatrix<double>> geometric; ///< K_g,c over the flexible modes
    bool second_order_inertia = false;         ///< centrifugal cases in the kinetic energy
    mutable std::vector<double> products;      ///< geometric_products() at products_at
    mutable KeptCoordinates     products_at;
  };
} // namespace flexmbd
