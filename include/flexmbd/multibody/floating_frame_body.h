#pragma once

#include <deal.II/base/point.h>
#include <deal.II/base/tensor.h>
#include <deal.II/lac/full_matrix.h>
#include <deal.II/lac/sparse_matrix.h>
#include <deal.II/lac/vector.h>

#include <flexmbd/multibody/body_pose.h>
#include <flexmbd/multibody/interface_load.h>

#include <algorithm>
#include <string>
#include <vector>

namespace flexmbd
{
  using dealii::FullMatrix;
  using dealii::Tensor;
  using dealii::Vector;

  /**
   * One body of the multibody model in the floating frame of reference (FFRF; Shabana,
   * "Dynamics of Multibody Systems", Ch. 5; doc/theory.md Sec. 10). A material point at
   * X moves to r = R + A (u0(X) + Phi(X) eta), u0 = X - X0 its place in the frame (X0, the
   * frame origin: the body's centre of mass for a rigid body and a mean-axis frame, an
   * interface's reference point for an attached frame; the frame starts parallel to the global
   * axes).
   * Velocities are v = (R', omega, eta') with omega the body-frame angular velocity.
   *
   * The mass matrix and the quadratic-velocity forces follow from the inertia invariants
   * int rho f_i g_j dV of the fields f, g in {u0, Phi_1 .. Phi_n} (component i of f, j of g),
   * computed exactly from the FE consistent mass of the same mesh: every term of M(eta) and of
   * the quadratic-velocity vector is a contraction of these with eta and eta' (with geometric
   * stiffening in the mean axes also of the centrifugal cases' K_g,c: the kinetic energy's
   * -1/2 omega^T H(eta) omega, set_geometric_stiffness). A rigid body is the case n = 0, with
   * its mass and inertia from the mesh (RigidBodyProperties).
   *
   * The flexible modes are mass-orthonormal (int rho Phi_k . Phi_l = delta_kl) with stiffness
   * lambda_k = omega_k^2 and modal damping 2 zeta_k omega_k: the orthonormalized Craig–Bampton
   * modes without the six rigid ones, mass-orthogonal to the rigid motions (a linearized
   * mean-axis frame), or the modes of the body clamped at the interface its frame is attached
   * to (AttachedFrameModes; int rho Phi != 0). The invariants hold for any X0 and modes.
   */
  class FloatingFrameBody
  {
  public:
    /** An attachment face: its reference point in the frame and its modal kinematics. */
    struct Interface
    {
      std::string        name;
      Tensor<1, 3>       offset;            ///< reference point - X0 (frame axes)
      FullMatrix<double> translation_modes; ///< 3 x n: mean face translation per mode
      FullMatrix<double> rotation_modes;    ///< 3 x n: small face rotation per mode
      /** The axes of the face's rotation coordinates (frame axes): the joint axis e and the
       *  in-plane e_h of the reduction (zero for a rigid body's face). */
      Tensor<1, 3> e, e_h;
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
      bool
      has_second_order() const
      {
        return !second_order.empty();
      }

      /** Mean face translation Phi_t eta (+ its second-order part), frame axes. */
      const Tensor<1, 3> &
      translation(const Vector<double> &eta) const;
      /** Small face rotation Phi_r eta (+ its second-order part), frame axes. */
      const Tensor<1, 3> &
      rotation(const Vector<double> &eta) const;
      /** d translation / d eta at @p eta (3 x n). */
      const FullMatrix<double> &
      translation_jacobian(const Vector<double> &eta) const;
      /** d rotation / d eta at @p eta (3 x n). */
      const FullMatrix<double> &
      rotation_jacobian(const Vector<double> &eta) const;

    private:
      /** The four above at kept.eta, recomputed when @p eta differs (a joint asks for them
       *  several times per evaluation). */
      void
      update(const Vector<double> &eta) const;
      struct Kinematics
      {
        Vector<double>     eta;
        bool               valid = false;
        Tensor<1, 3>       translation, rotation;
        FullMatrix<double> translation_jacobian, rotation_jacobian;
        Vector<double>     K_eta; ///< scratch: K_c eta
      };
      std::vector<FullMatrix<double>> second_order;
      mutable Kinematics              kept;
    };

    /**
     * Interface @p f of a Craig–Bampton body from the coordinates Q of its flexible modes in T
     * (column k: mode k): the boundary coordinates of a field T c are c's first 6 x interfaces
     * entries, (t_x, t_y, t_z, theta_e, theta_h, theta_xi) per interface, so mode k moves the
     * face by Q(6 f + 0..2, k) and turns it by Q(6 f + 3..5, k) about (e, e_h, e x e_h).
     */
    static Interface
    reduced_interface(const std::string        &name,
                      const Tensor<1, 3>       &offset,
                      const FullMatrix<double> &Q,
                      unsigned int              f,
                      const Tensor<1, 3>       &e,
                      const Tensor<1, 3>       &e_h);

    /** A rigid body: mass @p m, centre @p X0, inertia @p J about it (global axes). */
    FloatingFrameBody(const std::string  &name,
                      double              m,
                      const Tensor<1, 3> &X0,
                      const Tensor<2, 3> &J);

    /**
     * A flexible body. @p mass is the FE consistent mass (block-diagonal in the components),
     * @p component the component of each DoF, @p x_dof the x DoF of the same node (the scalar
     * mass matrix is M's x block), @p on_body whether a DoF belongs to the body,
     * @p position the reference position of each DoF's node, @p modes the flexible mode
     * fields, @p eigenvalues their omega^2 and @p damping their damping ratios.
     */
    FloatingFrameBody(const std::string                   &name,
                      const Tensor<1, 3>                  &X0,
                      const dealii::SparseMatrix<double>  &mass,
                      const std::vector<unsigned int>     &component,
                      const std::vector<unsigned int>     &x_dof,
                      const std::vector<bool>             &on_body,
                      const std::vector<dealii::Point<3>> &position,
                      const std::vector<Vector<double>>   &modes,
                      const std::vector<double>           &eigenvalues,
                      const std::vector<double>           &damping);

    void
    add_interface(Interface face);

    const std::string &
    name() const
    {
      return body_name;
    }
    unsigned int
    n_modes() const
    {
      return n;
    }
    /** 6 + n. */
    unsigned int
    n_velocities() const
    {
      return 6 + n;
    }
    double
    mass() const
    {
      return m;
    }
    const Tensor<1, 3> &
    origin() const
    {
      return X0;
    }
    const std::vector<Interface> &
    interfaces() const
    {
      return faces;
    }
    /** Index of the interface @p face, or -1. */
    int
    find_interface(const std::string &face) const;

    /** The body's mass matrix at @p pose, written into @p M at (offset, offset). */
    void
    add_mass_matrix(const BodyPose &pose, FullMatrix<double> &M, unsigned int offset) const;

    /**
     * Adds to @p Q at @p offset the body's internal generalized forces at (pose, v): the
     * quadratic-velocity forces (centrifugal, Coriolis, gyroscopic), the modal elastic forces
     * -lambda eta and the modal damping -2 zeta omega eta'.
     */
    void
    add_forces(const BodyPose       &pose,
               const Vector<double> &v,
               Vector<double>       &Q,
               unsigned int          offset) const;

    /**
     * The geometric stiffness of a reduced body (doc/theory.md Sec. 9.3): one n x n matrix over
     * the flexible modes per unit load case, the six centrifugal cases (omega_i omega_j: xx, yy,
     * zz, xy, xz, yz) then six per interface in the order of interfaces() (force x, y, z;
     * moment about e, e_h, e x e_h). With @p second_order_kinematics (a mean-axis frame) the
     * stiffening comes from the second-order displacement the cases stand for: the interface
     * cases become the faces' second-order coordinates (Interface::set_second_order), so the
     * loads on a face stiffen the body through its kinematics, and the centrifugal cases
     * enter the kinetic energy as -1/2 eta^T K_g(omega) eta (the rotational inertia a
     * shortening body loses; add_mass_matrix, add_forces): the equations stay conservative.
     * Otherwise (a frame attached to an interface, whose face cannot shorten) every case is a
     * force -K_g(s) eta with s from the current motion and interface loads (first order, not
     * conservative).
     */
    void
    set_geometric_stiffness(std::vector<FullMatrix<double>> cases, bool second_order_kinematics);
    bool
    stiffens() const
    {
      return !geometric.empty();
    }
    /** Whether the loads on an interface act through forces -K_g(s) eta (a face without
     *  second-order coordinates on a stiffening body): only then do the forces depend on the
     *  multipliers. */
    bool
    interface_loads_act_as_forces() const
    {
      return stiffens() && std::any_of(faces.begin(), faces.end(), [](const Interface &f) {
               return !f.has_second_order();
             });
    }
    /** The cases' load factors: omega_i omega_j from the body-frame angular velocity in @p v
     *  (at @p offset), and the components of @p loads, one per interface. */
    std::vector<double>
    load_factors(const Vector<double>             &v,
                 unsigned int                      offset,
                 const std::vector<InterfaceLoad> &loads) const;
    /** Adds the geometric-stiffness forces -K_g(s) eta to the modal forces of @p Q (the cases
     *  that are not carried by the faces' second-order coordinates). */
    void
    add_geometric_forces(const BodyPose                   &pose,
                         const Vector<double>             &v,
                         const std::vector<InterfaceLoad> &loads,
                         Vector<double>                   &Q,
                         unsigned int                      offset) const;
    /**
     * Adds to the modal forces of @p Q the part of -K_g(s) eta that @p load on interface
     * @p face alone gives (its six load cases): the geometric-stiffness forces are linear in
     * each interface load, so this is their exact derivative along that load.
     */
    void
    add_interface_geometric_forces(const BodyPose      &pose,
                                   unsigned int         face,
                                   const InterfaceLoad &load,
                                   Vector<double>      &Q,
                                   unsigned int         offset) const;
    /** 1/2 eta^T K_g(s) eta over the cases that act as forces alone (none with second-order
     *  kinematics, where the centrifugal part is kinetic energy and the faces' part does no
     *  work): the strain energy of the modes in the stress of the loads. */
    double
    geometric_energy(const BodyPose                   &pose,
                     const Vector<double>             &v,
                     const std::vector<InterfaceLoad> &loads,
                     unsigned int                      offset) const;

    /** 1/2 eta^T Lambda eta. */
    double
    strain_energy(const BodyPose &pose) const;
    /** eta'^T D eta' (the power the modal damping takes out). */
    double
    damping_power(const Vector<double> &v, unsigned int offset) const;

  private:
    /** Whether case @p c acts as a force (centrifugal, or an interface's without second-order
     *  coordinates) rather than through a face's kinematics. */
    bool
    acts_as_force(unsigned int c) const
    {
      return c < 6 || !faces[(c - 6) / 6].has_second_order();
    }
    /** H(eta) with omega^T H omega = eta^T K_g(omega) eta (the centrifugal cases), and, with
     *  @p eta_dot, its rate: the kinetic energy's -1/2 omega^T H omega. */
    Tensor<2, 3>
    centrifugal_inertia(const Vector<double> &eta, const double *eta_dot = nullptr) const;
    /** Gram tensors of the fields (index 0: u0, k = 1..n: Phi_k). */
    double &
    gram(unsigned int a, unsigned int i, unsigned int b, unsigned int j)
    {
      return G[((a * 3 + i) * (n + 1) + b) * 3 + j];
    }
    double
    gram(unsigned int a, unsigned int i, unsigned int b, unsigned int j) const
    {
      return G[((a * 3 + i) * (n + 1) + b) * 3 + j];
    }
    /** U_ij = int rho u_i u_j and Y_ijk = int rho u_i Phi_kj at eta (u = u0 + Phi eta), into
     *  U_scratch and Y_scratch; kept while eta is the same (add_mass_matrix and add_forces
     *  share them, and the differences of an iteration matrix move one body at a time). */
    void
    deformed_moments(const Vector<double> &eta) const;
    /** K_g,c eta for every case c (n per case, case-major), kept while eta is the same. */
    const std::vector<double> &
    geometric_products(const Vector<double> &eta) const;

    std::string                     body_name;
    unsigned int                    n = 0;
    double                          m = 0.0;
    Tensor<1, 3>                    X0;
    std::vector<double>             G; ///< int rho f_a,i f_b,j, (n+1)^2 x 9
    std::vector<double>             S; ///< int rho f_a,i, (n+1) x 3 (S_0 = 0 when X0 is the centre)
    std::vector<double>             stiffness, damping_coefficient;
    std::vector<Interface>          faces;
    std::vector<FullMatrix<double>> geometric; ///< K_g,k over the flexible modes
    bool second_order_inertia = false;         ///< centrifugal cases in the kinetic energy
    /** K_g(s) for the loads at (v, loads). */
    FullMatrix<double>
                                geometric_stiffness(const Vector<double>             &v,
                                                    unsigned int                      offset,
                                                    const std::vector<InterfaceLoad> &loads) const;
    mutable Tensor<2, 3>        U_scratch;
    mutable std::vector<double> Y_scratch;
    mutable Vector<double>      moments_eta; ///< the eta of U_scratch, Y_scratch
    mutable bool                moments_valid = false;
    mutable std::vector<double> products; ///< geometric_products() at products_eta
    mutable Vector<double>      products_eta;
    mutable bool                products_valid = false;
  };
} // namespace flexmbd
