#pragma once

#include <flexmbd/loads/amplitude.h>
#include <flexmbd/multibody/floating_frame_body.h>
#include <flexmbd/multibody/interface_load.h>
#include <flexmbd/multibody/revolute_constraint.h>

#include <memory>
#include <string>
#include <vector>

namespace flexmbd
{
  /**
   * The multibody model: rigid and FFRF bodies, revolute joints as constraints with Lagrange
   * multipliers, and moment loads on interfaces (doc/theory.md Sec. 10). It gives the
   * integrators the index-3 DAE
   *
   *   M(q) v' + B(q)^T lambda = Q(q, v, t),    Phi(q) = 0,
   *
   * with v = (R', omega, eta') per body, B = dPhi/dq over the virtual displacements
   * (dR, dpi, deta), and the energies. The equations of a closed loop that are redundant
   * (three for a planar four-bar of rigid bodies) are found once, at the reference
   * configuration, by Gram–Schmidt on the rows of B in joint order, and dropped: their
   * multipliers are not determined, the other joints carry those reactions.
   */
  class MultibodySystem
  {
  public:
    struct MomentLoad
    {
      std::string                      name;
      unsigned int                     body = 0, face = 0;
      Tensor<1, 3>                     moment; ///< global axes
      std::shared_ptr<const Amplitude> amplitude;
    };

    /** M, Q at (q, v, t); Phi and B on the kept equations. */
    struct Evaluation
    {
      FullMatrix<double> M, B;
      Vector<double>     Q, phi;
    };

    unsigned int
    add_body(FloatingFrameBody body);
    void
    add_joint(RevoluteConstraint joint);
    void
    add_moment(MomentLoad load);

    /** Lay out the velocities and find the redundant equations (relative tolerance). */
    void
    setup(double redundancy_tolerance);

    unsigned int
    n_velocities() const
    {
      return n_v;
    }
    /** The kept constraint equations. */
    unsigned int
    n_constraints() const
    {
      return active.size();
    }
    /** Names of the dropped equations, "JOINT/equation". */
    const std::vector<std::string> &
    redundant_equations() const
    {
      return dropped;
    }
    const std::vector<FloatingFrameBody> &
    bodies() const
    {
      return body_list;
    }
    const std::vector<RevoluteConstraint> &
    joints() const
    {
      return joint_list;
    }
    unsigned int
    offset(unsigned int body) const
    {
      return offsets[body];
    }
    /** Row of equation @p r of joint @p j among the kept ones, or -1 where dropped (or
     *  where the joint has no such equation: r = 5 of a joint without a driver). */
    int
    kept_row(unsigned int j, unsigned int r) const
    {
      return r < joint_list[j].n_equations() ? row_of[first_row[j] + r] : -1;
    }

    /** Frames at the centres of mass, parallel to the global axes, eta = 0. */
    std::vector<BodyPose>
    reference_configuration() const;

    /** q <- q (+) dz: R += dR, A <- A exp(dpi~), eta += deta. */
    void
    advance(std::vector<BodyPose> &q, const Vector<double> &dz) const;

    /** M, Q, Phi, B at (q, v, t); the geometric-stiffness forces of the reduced bodies that
     *  stiffen (doc/theory.md Sec. 9.3) take their interface loads from @p lambda (none: no
     *  interface loads, only the centrifugal cases). Of the frames' positions R and their
     *  rates R', only Phi depends on R: M, Q and B do not (no force of the model acts at a
     *  point fixed in space), which MultibodyHHT's iteration matrix uses. */
    void
    evaluate(double                       t,
             const std::vector<BodyPose> &q,
             const Vector<double>        &v,
             Evaluation                  &result,
             const Vector<double>        *lambda = nullptr) const;

    /** Whether a body has geometric stiffness (its forces then depend on lambda). */
    bool
    stiffens() const;

    /**
     * dQ/dlambda at (q, t) (n_velocities() x n_constraints()): the derivative of the
     * geometric-stiffness forces in the multipliers, exact, since those forces are linear in
     * the interface loads (FloatingFrameBody::add_interface_geometric_forces), which are
     * linear in lambda at fixed q (interface_loads; the moment loads do not depend on it).
     * Zero unless a body's stiffening acts as forces (an attached frame; a mean-axis body's
     * faces carry theirs in B).
     */
    void
    geometric_force_gradient(double                       t,
                             const std::vector<BodyPose> &q,
                             FullMatrix<double>          &dQ_dlambda) const;

    /** All equations of every joint (5, or 6 with a driver) at (q, t). */
    void
    all_constraints(double                       t,
                    const std::vector<BodyPose> &q,
                    Vector<double>              &phi,
                    FullMatrix<double>          &B) const;

    /**
     * The explicit time dependence of the kept equations at (q, v, t) (doc/theory.md
     * Eq. 39): @p phi_t = dPhi/dt at fixed q, so that the velocity constraint is
     * B v + phi_t = 0, and @p c = 2 (dB/dt) v + phi_tt, so that the acceleration constraint is
     * B a + (dB/dq v) v + c = 0. Exact in q; theta_p' and theta_p'' by differences of the
     * amplitudes (RevoluteConstraint::driven_rates); zero on the scleronomic rows.
     */
    void
    rheonomic_terms(double                       t,
                    const std::vector<BodyPose> &q,
                    const Vector<double>        &v,
                    Vector<double>              &phi_t,
                    Vector<double>              &c) const;

    /** The driving moment of joint @p j (about its axis, on face a, the FE solver's sign:
     *  positive when it turns face a positively about the axis) from the multipliers; 0 for
     *  a joint without a driver. */
    double
    drive_moment(unsigned int j, const Vector<double> &lambda) const;
    /** Power of the drivers' moments, -sum lambda_k (B v)_k over the driver rows, at (q, v, t). */
    double
    driver_power(double                       t,
                 const std::vector<BodyPose> &q,
                 const Vector<double>        &v,
                 const Vector<double>        &lambda) const;

    /** The loads that the joints (multipliers lambda of the kept equations, in the sign
     *  convention of M v' + B^T lambda = Q) and the moment loads apply to every interface of
     *  every body at (q, t), in the body's frame axes: loads[body][interface]
     *  (doc/theory.md Eq. 40). */
    void
    interface_loads(double                                   t,
                    const std::vector<BodyPose>             &q,
                    const Vector<double>                    &lambda,
                    std::vector<std::vector<InterfaceLoad>> &loads) const;

    /** 1/2 v^T M(q) v */
    double
    kinetic_energy(const std::vector<BodyPose> &q, const Vector<double> &v) const;
    /** Power of the moment loads at (q, v, t). */
    double
    external_power(double t, const std::vector<BodyPose> &q, const Vector<double> &v) const;
    /** The modal strain energy; with @p v and @p lambda also the geometric part
     *  1/2 eta^T K_g(s) eta of the bodies whose stiffening acts as forces (attached frames;
     *  FloatingFrameBody::geometric_energy), in the stress of the current loads. */
    double
    strain_energy(const std::vector<BodyPose> &q,
                  double                       t      = 0.0,
                  const Vector<double>        *v      = nullptr,
                  const Vector<double>        *lambda = nullptr) const;
    double
    damping_power(const Vector<double> &v) const;

  private:
    /** Whether a body's stiffening takes forces from its interface loads (an attached frame):
     *  only then are they formed from the multipliers (evaluate, geometric_force_gradient,
     *  strain_energy). */
    bool
    interface_loads_stiffen() const;
    /**
     * Adds to @p on_face_a and @p on_face_b (null for the ground) the loads that joint @p j's
     * multipliers @p l (one per equation, 0 for a dropped one) put on its faces, in each
     * body's frame axes (doc/theory.md Eq. 40): the point equations push face a by -l_0..2
     * and face b by +l_0..2 (global axes), the axis and driver equations turn a face by
     * -l_r dphi_r/dtheta_face (@p on_a, @p on_b: the joint's rotation_gradients at q).
     */
    void
    add_joint_face_loads(unsigned int                     j,
                         const std::vector<BodyPose>     &q,
                         const double                    *l,
                         const std::vector<Tensor<1, 3>> &on_a,
                         const std::vector<Tensor<1, 3>> &on_b,
                         InterfaceLoad                   *on_face_a,
                         InterfaceLoad                   *on_face_b) const;
    /** @p loads sized to the bodies' interfaces, all zero. */
    void
    zero_interface_loads(std::vector<std::vector<InterfaceLoad>> &loads) const;
    /** The moment loads' generalized forces at (q, t), added to @p Q. */
    void
    add_moment_forces(double t, const std::vector<BodyPose> &q, Vector<double> &Q) const;

    std::vector<FloatingFrameBody>  body_list;
    std::vector<RevoluteConstraint> joint_list;
    std::vector<MomentLoad>         moments;
    std::vector<unsigned int>       offsets;
    unsigned int                    n_v = 0;
    std::vector<unsigned int>       first_row; ///< of each joint among all equations
    std::vector<unsigned int>       active;    ///< kept equations (first_row[j] + r)
    std::vector<int>                row_of;
    std::vector<std::string>        dropped;
    mutable FullMatrix<double>      B_all;
    mutable std::vector<std::vector<InterfaceLoad>> loads_scratch;
    mutable Vector<double>                          phi_all;
  };
} // namespace flexmbd
