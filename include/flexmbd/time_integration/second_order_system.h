#pragma once

#include <deal.II/base/exceptions.h>

#include <flexmbd/base/field_vector.h>

namespace flexmbd
{
  /** The force vectors of a semi-discrete system M a + f_d(u, v) + f_int(u) = f_ext(t, u). */
  struct SystemForces
  {
    FieldVector internal;            ///< f_int(u), elastic
    FieldVector damping;             ///< f_d(u, v), Rayleigh (mass and stiffness parts)
    FieldVector external;            ///< f_ext(t, u)
    FieldVector bulk_viscosity;      ///< f_bv(u, v), explicit only (empty otherwise)
    double      strain_energy = 0.0; ///< E_int
    double      joint_energy  = 0.0; ///< E_joint, stored in joint penalties

    /** Zeroed, with the layout of @p like. */
    void
    reinit(const FieldVector &like)
    {
      internal.reinit(like);
      damping.reinit(like);
      external.reinit(like);
    }
  };

  /**
   * What bounds an explicit increment: estimates of omega_max^2, the largest eigenvalue of
   * M_L^-1 K (1/s^2), and of c_max, the largest of M_L^-1 C (1/s) for the damping operator
   * C, so that with xi = c_max / (2 omega_max)
   * dt_crit = (2 / omega_max) (sqrt(1 + xi^2) - xi) (doc/theory.md, Eq. 27).
   */
  struct FrequencyEstimate
  {
    double element   = 0.0; ///< the largest over the elements (and couplings) on their own
    double global    = 0.0; ///< the assembled operator's (Lanczos, largest Ritz value)
    double couplings = 0.0; ///< joint and driver penalties on their own
    double damping   = 0.0; ///< c_max (1/s)
  };

  /** Coefficients of the tangent c_M M + c_C C + c_K K an integrator asks for. */
  struct TangentCoefficients
  {
    double mass      = 0.0;
    double damping   = 0.0;
    double stiffness = 1.0;
    bool   couplings = true; ///< false: the bodies' own tangent, without joints and loads
  };

  /**
   * What a time integrator sees of a model: an abstract second-order system (ExaDG's operator
   * interface, Chrono's ChIntegrableIIorder). No physics headers behind it.
   *
   * Prescribed (Dirichlet) degrees of freedom are part of the state: the system writes their
   * values into u, and zeroes their rows of residuals so corrections leave them alone.
   */
  class SecondOrderSystem
  {
  public:
    virtual ~SecondOrderSystem() = default;

    virtual unsigned int
    n_dofs() const = 0;

    /** Size @p v for the system's fields (its parallel layout), zeroed. */
    virtual void
    initialize_vector(FieldVector &v) const = 0;

    /** Write the prescribed values at time @p t into @p u (other entries untouched). */
    virtual void
    set_prescribed_values(double t, FieldVector &u) const = 0;

    /** Zero the entries of @p r that belong to prescribed degrees of freedom. */
    virtual void
    zero_prescribed_entries(FieldVector &r) const = 0;

    /** Whether entry @p i (a global index this rank owns) is prescribed (for reaction work). */
    virtual bool
    is_prescribed(unsigned int i) const = 0;

    /** out = M in (consistent mass). */
    virtual void
    mass_vmult(FieldVector &out, const FieldVector &in) const = 0;

    /**
     * Evaluate the forces at (t, u, v); with @p tangent given, also assemble
     * c_M M + c_C C + c_K K there, ready for solve_tangent().
     */
    virtual void
    evaluate(double                     t,
             const FieldVector         &u,
             const FieldVector         &v,
             SystemForces              &forces,
             const TangentCoefficients *tangent) = 0;

    /**
     * Solve A x = b at the free DoFs with the tangent A of the last evaluate() that assembled
     * one. On entry the prescribed entries of @p x hold the prescribed correction (the jump of
     * a prescribed motion over the first iteration of an increment, otherwise zero); they are
     * kept, and their coupling to the free DoFs is moved to the right-hand side.
     */
    virtual void
    solve_tangent(FieldVector &x, const FieldVector &b) = 0;

    /** The diagonal (lumped) mass, for explicit integration. */
    virtual const FieldVector &
    lumped_mass() const
    {
      AssertThrow(false, dealii::ExcMessage("this system has no lumped mass"));
      static const FieldVector none;
      return none;
    }

    /** The forces of an explicit step at (t, u, v), bulk viscosity included; no tangent. */
    virtual void
    evaluate_explicit(double t, const FieldVector &u, const FieldVector &v, SystemForces &forces)
    {
      evaluate(t, u, v, forces, nullptr);
    }

    /** The largest frequency at (t, u); @p global false: the element estimate only (cheap). */
    virtual FrequencyEstimate
    estimate_frequencies(double /*t*/, const FieldVector & /*u*/, bool /*global*/)
    {
      AssertThrow(false, dealii::ExcMessage("this system has no frequency estimate"));
      return {};
    }

    /**
     * Prepare solve_turned_tangent() at iterate @p u for the last factorized tangent, formed
     * at @p u_tangent: the tangent turned with the bodies from there to here (doc/theory.md,
     * Sec. 4.4). Collective. Returns false where the system cannot turn its tangent (the
     * default); solve_turned_tangent() is then solve_tangent().
     */
    virtual bool
    turn_tangent(const FieldVector & /*u_tangent*/, const FieldVector & /*u*/)
    {
      return false;
    }

    /** z = (the turned tangent)^-1 r, zero at prescribed DoFs (after turn_tangent()). */
    virtual void
    solve_turned_tangent(FieldVector &z, const FieldVector &r)
    {
      z = 0.0;
      solve_tangent(z, r);
    }

    /** True when the tangent depends on the coefficients only (a linear model). */
    virtual bool
    has_constant_tangent() const
    {
      return false;
    }
  };
} // namespace flexmbd
