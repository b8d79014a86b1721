#pragma once

#include <deal.II/lac/lapack_full_matrix.h>

#include <flexmbd/multibody/multibody_state.h>
#include <flexmbd/multibody/multibody_system.h>

#include <string>

namespace flexmbd
{
  class Checkpoint;

  /**
   * HHT-alpha for the index-3 multibody DAE, as Adams' HHT integrator does it (Negrut et al.,
   * J. Comput. Nonlinear Dynam. 2 (2007) 73-85), with the rotations updated on SO(3) (Arnold &
   * Bruls, Multibody Syst. Dyn. 18 (2007) 185-202), doc/theory.md Sec. 10:
   *
   *   dz = h v_n + h^2 ((1/2 - beta) a_n + beta a),    q = q_n (+) dz,
   *   v  = v_n + h ((1 - gamma) a_n + gamma a),
   *   M(q) a + (1 + alpha) [B^T lambda - Q](q, v, t) - alpha [B^T lambda - Q]_n = 0,
   *   Phi(q, t_n+1) / (beta h^2) = 0,
   *
   * beta = (1 - alpha)^2 / 4, gamma = 1/2 - alpha, alpha in [-1/3, 0]. Newton on (a, lambda)
   * with the iteration matrix [S (1+alpha) (B^T - dQ/dlambda); B 0], S by finite differences
   * of the dynamic residual in a (one residual per column; the frames' translations' columns
   * are M's), dQ/dlambda the geometric-stiffness forces' exact derivative, factorized by
   * LAPACK and kept over iterations and steps while it converges (modified Newton).
   */
  class MultibodyHHT
  {
  public:
    struct Parameters
    {
      double       alpha          = -0.05;
      double       tolerance      = 1e-9; ///< on beta h^2 |da| and |Phi| (length, rad)
      unsigned int max_iterations = 10;
    };

    MultibodyHHT(const MultibodySystem &system, const Parameters &parameters);

    /**
     * A consistent start: v0 projected onto the joints' velocity constraints B v + phi_t = 0
     * (M-orthogonally; phi_t from the drivers), then a and lambda from [M B^T; B 0] at
     * (q0, v0) with the acceleration constraint of doc/theory.md Eq. 39. Returns
     * |B v0 + phi_t| before the projection (0 when the given velocities fit the joints).
     */
    double
    initialize(MultibodyState &state) const;

    /**
     * Advance by @p h; throws SolverError (state unchanged) when Newton fails. Returns "" or,
     * when the converged state is not finite, what is not (the state is then unchanged).
     */
    std::string
    step(MultibodyState &state, double h);

    /** @p state and what the next steps depend on: the state at which the kept iteration
     *  matrix was formed, its step, the counters. */
    void
    save(Checkpoint &checkpoint, const MultibodyState &state) const;
    /** After initialize(): take them back, and form the kept matrix again where it was. */
    void
    load(const Checkpoint &checkpoint, MultibodyState &state);

    unsigned int
    n_factorizations() const
    {
      return factorizations;
    }
    unsigned int
    n_iterations() const
    {
      return iterations;
    }

  private:
    /** F_n = [B^T lambda - Q] at the start of a step from @p s. */
    void
    start_step(const MultibodyState &s);
    /** The NaN/Inf guard on a converged step's state. */
    std::string
    non_finite_pose(double                       t,
                    const std::vector<BodyPose> &q,
                    Vector<double>              &v,
                    Vector<double>              &a,
                    Vector<double>              &lambda) const;
    /** The residual at (a, lambda) of a step from @p s; fills the trial q and v. */
    void
    residual(const MultibodyState  &s,
             double                 h,
             const Vector<double>  &a,
             const Vector<double>  &lambda,
             Vector<double>        &r,
             std::vector<BodyPose> &q,
             Vector<double>        &v);
    void
    build_matrix(const MultibodyState &s,
                 double                h,
                 const Vector<double> &a,
                 const Vector<double> &lambda);

    const MultibodySystem           &system;
    Parameters                       p;
    double                           beta, gamma;
    dealii::LAPACKFullMatrix<double> S;
    bool                             have_matrix     = false;
    double                           matrix_h        = 0.0;
    unsigned int                     last_iterations = 0;
    unsigned int                     factorizations = 0, iterations = 0;
    Vector<double>                   F_n;          ///< [B^T lambda - Q] at the last accepted state
    MultibodyState                   matrix_state; ///< the start of the step that formed S
    MultibodySystem::Evaluation      eval;
  };
} // namespace flexmbd
