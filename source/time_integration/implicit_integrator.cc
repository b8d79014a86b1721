#include <flexmbd/base/checkpoint.h>
#include <flexmbd/base/input_error.h>
#include <flexmbd/time_integration/implicit_integrator.h>
#include <flexmbd/time_integration/state_checkpoint.h>
#include <flexmbd/time_integration/state_guard.h>

#include <algorithm>
#include <cmath>
#include <sstream>

namespace flexmbd
{
  ImplicitIntegrator::ImplicitIntegrator(const Parameters               &p,
                                         const NewtonSolver::Parameters &newton_parameters,
                                         SecondOrderSystem              &system,
                                         std::ostream                   &out)
      : system(system)
      , newton(newton_parameters, out)
      , out(out)
      , static_analysis(p.scheme == Scheme::static_loading)
  {
    if (!newton_parameters.full_newton && newton_parameters.krylov)
      {
        krylov_renewal_cost      = newton_parameters.krylov_renewal_cost;
        corotated_preconditioner = newton_parameters.krylov_corotated;
      }
    if (p.scheme == Scheme::hht)
      {
        alpha_hht = p.alpha;
        if (p.spectral_radius >= 0.0)
          {
            check_input(p.spectral_radius >= 0.5 && p.spectral_radius <= 1.0,
                        "the spectral radius must lie in [0.5, 1] (got " +
                            std::to_string(p.spectral_radius) + ")");
            alpha_hht = (p.spectral_radius - 1.0) / (p.spectral_radius + 1.0);
          }
        check_input(alpha_hht >= -1.0 / 3.0 - 1e-12 && alpha_hht <= 0.0,
                    "HHT's alpha must lie in [-1/3, 0] (got " + std::to_string(alpha_hht) + ")");
        beta_nm  = 0.25 * (1.0 - alpha_hht) * (1.0 - alpha_hht);
        gamma_nm = 0.5 - alpha_hht;
      }
    else if (p.scheme == Scheme::newmark)
      {
        beta_nm  = p.beta;
        gamma_nm = p.gamma;
        check_input(gamma_nm >= 0.5 &&
                        beta_nm >= 0.25 * (0.5 + gamma_nm) * (0.5 + gamma_nm) - 1e-14,
                    "Newmark needs gamma >= 1/2 and beta >= (1/2 + gamma)^2/4 "
                    "for unconditional stability (got beta = " +
                        std::to_string(beta_nm) + ", gamma = " + std::to_string(gamma_nm) + ")");
      }
  }

  std::string
  ImplicitIntegrator::describe() const
  {
    std::ostringstream s;
    if (static_analysis)
      s << "static load stepping";
    else
      s << (alpha_hht != 0.0 ? "HHT" : "Newmark") << ": alpha = " << alpha_hht
        << ", beta = " << beta_nm << ", gamma = " << gamma_nm;
    return s.str();
  }

  double
  ImplicitIntegrator::kinetic_energy(const FieldVector &v) const
  {
    FieldVector Mv(v);
    system.mass_vmult(Mv, v);
    return 0.5 * (v * Mv);
  }

  void
  ImplicitIntegrator::reactions(const FieldVector &a, const SystemForces &f, FieldVector &r) const
  {
    r.reinit(a);
    if (!static_analysis)
      system.mass_vmult(r, a);
    r += f.internal;
    r += f.damping;
    r -= f.external;
    const auto first = r.get_partitioner()->local_range().first;
    for (unsigned int i = 0; i < r.locally_owned_size(); ++i)
      if (!system.is_prescribed(first + i))
        r.local_element(i) = 0.0;
  }

  void
  ImplicitIntegrator::initialize(State &state)
  {
    for (FieldVector *w : {&state.u, &state.v})
      if (w->size() != system.n_dofs())
        system.initialize_vector(*w);
    forces_old.reinit(state.u);
    if (krylov_renewal_cost >= 0.0)
      {
        renewal =
            std::make_unique<TangentRenewal>(krylov_renewal_cost, state.u.get_mpi_communicator());
        for (FieldVector *w : {&trial.u, &trial.v, &trial.a, &trial.mass_term})
          w->reinit(state.u);
        trial.forces.reinit(state.u);
      }
    system.set_prescribed_values(state.time, state.u);
    state.a.reinit(state.u);
    if (static_analysis)
      system.evaluate(state.time, state.u, state.v, forces_old, nullptr);
    else
      {
        // M a_0 = f_ext - f_int - f_d at the prescribed initial state.
        const TangentCoefficients mass_only{1.0, 0.0, 0.0};
        system.evaluate(state.time, state.u, state.v, forces_old, &mass_only);
        last_coefficients = mass_only;
        tangent_point     = {state.time, state.u, state.v};
        FieldVector rhs(forces_old.external);
        rhs -= forces_old.internal;
        rhs -= forces_old.damping;
        system.zero_prescribed_entries(rhs);
        state.a = 0.0; // prescribed DoFs start without acceleration
        system.solve_tangent(state.a, rhs);
      }
    reactions(state.a, forces_old, reactions_old);
    energy          = Energies();
    energy.kinetic  = static_analysis ? 0.0 : kinetic_energy(state.v);
    energy.internal = forces_old.strain_energy;
    energy.joint    = forces_old.joint_energy;
    remember_accepted();
  }

  void
  ImplicitIntegrator::remember_accepted()
  {
    accepted_tangent_point = tangent_point;
    accepted_coefficients  = last_coefficients;
    if (renewal)
      {
        if (!accepted_renewal)
          accepted_renewal = std::make_unique<TangentRenewal>(*renewal);
        else
          *accepted_renewal = *renewal;
      }
  }

  TangentCoefficients
  ImplicitIntegrator::tangent_coefficients(const double dt) const
  {
    if (static_analysis)
      return {0.0, 0.0, 1.0};
    const double beta = beta_nm, gamma = gamma_nm, alpha = alpha_hht;
    return {1.0 / (beta * dt * dt), (1.0 + alpha) * gamma / (beta * dt), 1.0 + alpha};
  }

  bool
  ImplicitIntegrator::keeps_tangent(const TangentCoefficients &coefficients) const
  {
    // The kept tangent serves while the increment is the same. An increment cut to end on
    // an output time differs from the nominal one in its last bits only; that does not
    // make another tangent (the residual, which decides convergence, uses the exact one).
    const auto same_coefficient = [](const double a, const double b) {
      return std::abs(a - b) <= 1e-10 * std::max(std::abs(a), std::abs(b));
    };
    return same_coefficient(coefficients.mass, last_coefficients.mass) &&
           same_coefficient(coefficients.damping, last_coefficients.damping) &&
           same_coefficient(coefficients.stiffness, last_coefficients.stiffness);
  }

  void
  ImplicitIntegrator::accept(State              &state,
                             const double        t_new,
                             const FieldVector  &u,
                             const FieldVector  &v,
                             const FieldVector  &a,
                             const SystemForces &forces)
  {
    // Energy account over the increment, trapezoidal rule (theory Eq. 20).
    FieldVector du(u);
    du -= state.u;
    FieldVector reactions_new;
    reactions(a, forces, reactions_new);
    FieldVector work_force(forces.external);
    work_force += forces_old.external;
    work_force += reactions_new;
    work_force += reactions_old;
    energy.external_work += 0.5 * (work_force * du);
    FieldVector damping_force(forces.damping);
    damping_force += forces_old.damping;
    energy.damping_dissipation += 0.5 * (damping_force * du);
    energy.internal = forces.strain_energy;
    energy.joint    = forces.joint_energy;
    energy.kinetic  = static_analysis ? 0.0 : kinetic_energy(v);

    state.time = t_new;
    state.u    = u;
    if (!static_analysis)
      {
        state.v = v;
        state.a = a;
      }
    forces_old    = forces;
    reactions_old = reactions_new;
    remember_accepted();
  }

  ImplicitIntegrator::StepResult
  ImplicitIntegrator::step(State &state, const double dt, const double error_tolerance)
  {
    const double t_new = state.time + dt;
    const double beta  = beta_nm;
    const double gamma = gamma_nm;
    const double alpha = alpha_hht;

    // Newmark predictors: the parts of u_{n+1}, v_{n+1} known from step n.
    FieldVector u_tilde(state.u), v_tilde(state.v);
    if (!static_analysis)
      {
        u_tilde.add(dt, state.v, dt * dt * (0.5 - beta), state.a);
        v_tilde.add(dt * (1.0 - gamma), state.a);
      }

    // Predict a_{n+1} = a_n (u by Taylor's series). The prescribed values at t_{n+1} enter
    // through the first Newton correction, so a large prescribed jump does not invert the
    // elements next to the boundary (it is spread over the body by the tangent).
    FieldVector u(state.u), v, a;
    v.reinit(state.u);
    a.reinit(state.u);
    if (!static_analysis)
      {
        u = u_tilde;
        u.add(beta * dt * dt, state.a);
      }
    FieldVector prescribed_jump(u);
    system.set_prescribed_values(t_new, prescribed_jump);
    prescribed_jump -= u; // nonzero at prescribed DoFs only
    bool       first_correction = true;
    const auto kinematics       = [&]() {
      if (static_analysis)
        return;
      a = u;
      a -= u_tilde;
      a /= beta * dt * dt;
      v = v_tilde;
      v.add(gamma * dt, a);
    };
    kinematics();

    const TangentCoefficients coefficients = tangent_coefficients(dt);

    SystemForces forces;
    forces.reinit(state.u);
    FieldVector Ma, old_part;
    Ma.reinit(state.u);
    // Old-time part of the HHT residual, -alpha (f_n - f_ext,n), fixed over the step.
    old_part.reinit(state.u);
    old_part.add(-alpha, forces_old.internal, -alpha, forces_old.damping);
    old_part.add(alpha, forces_old.external);

    // The residual from the forces at an iterate with acceleration @p acc.
    const auto residual_from = [&](const SystemForces &f,
                                   const FieldVector  &acc,
                                   FieldVector        &mass_term,
                                   FieldVector        &residual) {
      double scale = 0.0;
      if (static_analysis)
        {
          residual = f.internal;
          residual -= f.external;
        }
      else
        {
          system.mass_vmult(mass_term, acc);
          residual = mass_term;
          residual.add(1.0 + alpha, f.internal, 1.0 + alpha, f.damping);
          residual.add(-(1.0 + alpha), f.external);
          residual += old_part;
          scale = mass_term.l2_norm();
        }
      scale = std::max({scale, f.internal.l2_norm(), f.external.l2_norm(), f.damping.l2_norm()});
      system.zero_prescribed_entries(residual);
      return scale;
    };

    // The corotated preconditioner's turn of each body from where the factorization was
    // formed to the iterate: found at the first preconditioning after either moved.
    bool turn_current = false, turned = false, tangent_new = false;

    NewtonSolver::FieldProblem problem;
    problem.residual = [&](FieldVector &residual, const bool assemble_tangent) {
      system.evaluate(t_new, u, v, forces, assemble_tangent ? &coefficients : nullptr);
      if (assemble_tangent)
        {
          turn_current = false;
          tangent_new  = true;
          // Where, and with which coefficients, the factorized tangent was formed.
          tangent_point     = {t_new, u, v};
          last_coefficients = coefficients;
        }
      return residual_from(forces, a, Ma, residual);
    };
    if (renewal)
      {
        // Krylov acceleration: the residual at u + offset, with the velocity and acceleration
        // that the scheme gives there, in scratch vectors.
        problem.renewal               = renewal.get();
        problem.krylov.trial_residual = [&](const FieldVector &offset, FieldVector &residual) {
          trial.u = u;
          trial.u += offset;
          trial.v = v;
          trial.a = a;
          if (!static_analysis)
            {
              trial.a.add(1.0 / (beta * dt * dt), offset);
              trial.v.add(gamma / (beta * dt), offset);
            }
          system.evaluate(t_new, trial.u, trial.v, trial.forces, nullptr);
          residual_from(trial.forces, trial.a, trial.mass_term, residual);
        };
        problem.krylov.precondition = [&](FieldVector &z, const FieldVector &r) {
          if (corotated_preconditioner && !turn_current)
            {
              turned       = system.turn_tangent(tangent_point.u, u);
              turn_current = true;
            }
          if (turned)
            system.solve_turned_tangent(z, r);
          else
            {
              z = 0.0;
              system.solve_tangent(z, r);
            }
        };
        problem.krylov.iterate_norm = [&]() { return u.l2_norm(); };
      }
    problem.solve = [&](FieldVector &du, const FieldVector &residual) {
      FieldVector minus_r(residual);
      minus_r *= -1.0;
      if (first_correction)
        du = prescribed_jump;
      else
        du = 0.0;
      first_correction = false;
      system.solve_tangent(du, minus_r);
      if (corotated_preconditioner && renewal && tangent_new)
        {
          // The turned tangent's solves with the new factorization are part of the renewal
          // (and of its measured cost), not of the GMRES iterations that follow.
          turned       = system.turn_tangent(tangent_point.u, u);
          turn_current = true;
          tangent_new  = false;
        }
    };
    problem.min_iterations              = prescribed_jump.linfty_norm() > 0.0 ? 1 : 0;
    problem.prescribed_first_correction = problem.min_iterations > 0;
    problem.update                      = [&](const FieldVector &du) {
      u += du;
      kinematics();
      turn_current = false;
    };
    problem.increment_norm = [&]() {
      FieldVector du(u);
      du -= state.u;
      return du.l2_norm();
    };

    StepResult           result;
    NewtonSolver::Result newton_result;
    try
      {
        newton_result = newton.solve(problem, state.u, keeps_tangent(coefficients));
      }
    catch (const SolverError &e)
      {
        // An inverted element in a trial iterate: a cutback, not the end of the run.
        out << "    Newton: " << e.what() << '\n';
        return result;
      }
    result.converged  = newton_result.converged;
    result.iterations = newton_result.iterations;
    if (!result.converged)
      return result;

    if (!static_analysis)
      {
        FieldVector da(a);
        da -= state.a;
        result.error = dt * dt * std::abs(beta - 1.0 / 6.0) * da.linfty_norm();
        if (result.error > error_tolerance)
          return result;
      }
    poison_for_test(t_new, u);
    result.non_finite =
        non_finite_state({{"displacement", &u}, {"velocity", &v}, {"acceleration", &a}});
    if (!result.non_finite.empty())
      return result;
    result.accepted = true;

    accept(state, t_new, u, v, a, forces);
    return result;
  }

  void
  ImplicitIntegrator::save(Checkpoint &c, const State &state) const
  {
    state_checkpoint::save_increment(c, "implicit/", state, forces_old, energy, reactions_old);
    // As of the last accepted increment (remember_accepted()).
    const TangentCoefficients &k = accepted_coefficients;
    c.put("implicit/tangent/coefficients", std::vector<double>{k.mass, k.damping, k.stiffness});
    c.put("implicit/tangent/time", accepted_tangent_point.time);
    c.put("implicit/tangent/u", accepted_tangent_point.u);
    c.put("implicit/tangent/v", accepted_tangent_point.v);
    if (accepted_renewal)
      accepted_renewal->save(c, "implicit/krylov/");
  }

  void
  ImplicitIntegrator::load(const Checkpoint &c, State &state)
  {
    FieldVector layout;
    system.initialize_vector(layout);
    state_checkpoint::load_increment(
        c, "implicit/", layout, state, forces_old, energy, reactions_old);
    const auto &k                = c.get("implicit/tangent/coefficients");
    last_coefficients            = {k.at(0), k.at(1), k.at(2)};
    tangent_point.time           = c.number("implicit/tangent/time");
    const bool has_tangent_point = c.get("implicit/tangent/u").size() == system.n_dofs();
    tangent_point.u.reinit(layout);
    tangent_point.v.reinit(layout);
    if (has_tangent_point)
      {
        c.get("implicit/tangent/u", tangent_point.u);
        c.get("implicit/tangent/v", tangent_point.v);
      }
    if (renewal && c.has("implicit/krylov/ratio"))
      renewal->load(c, "implicit/krylov/");
    if (last_coefficients.mass >= 0.0 && has_tangent_point)
      {
        // The kept tangent, formed again at the same point: the same matrix, bit for bit.
        SystemForces scratch;
        scratch.reinit(layout);
        system.evaluate(
            tangent_point.time, tangent_point.u, tangent_point.v, scratch, &last_coefficients);
      }
    remember_accepted();
  }
} // namespace flexmbd
