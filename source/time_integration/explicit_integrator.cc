#include <flexmbd/base/checkpoint.h>
#include <flexmbd/base/communication_clock.h>
#include <flexmbd/base/input_error.h>
#include <flexmbd/time_integration/explicit_integrator.h>
#include <flexmbd/time_integration/state_checkpoint.h>
#include <flexmbd/time_integration/state_guard.h>

#include <cmath>
#include <sstream>
#include <utility>

namespace flexmbd
{
  namespace
  {
    /** Increments before the energy guard looks: the very first ones carry the start-up
     *  mismatch of the trapezoidal work against energies that are still near zero. */
    constexpr unsigned int guard_warm_up = 10;

    /** Exchange @p a and @p b by their vectors' storage: std::swap of the struct would copy
     *  every vector (deal.II's distributed vector has no move assignment), 40 us a step. */
    void
    swap_forces(SystemForces &a, SystemForces &b)
    {
      a.internal.swap(b.internal);
      a.damping.swap(b.damping);
      a.external.swap(b.external);
      a.bulk_viscosity.swap(b.bulk_viscosity);
      std::swap(a.strain_energy, b.strain_energy);
      std::swap(a.joint_energy, b.joint_energy);
    }
  } // namespace

  ExplicitIntegrator::ExplicitIntegrator(const Parameters  &p,
                                         SecondOrderSystem &system,
                                         std::ostream      &out)
      : system(system)
      , out(out)
      , safety(p.safety_factor)
      , use_global(p.global_estimate)
      , guard(p.energy_guard)
  {
    check_input(safety > 0.0, "the safety factor must be > 0 (got " + std::to_string(safety) + ")");
    check_input(guard > 0.0, "the energy guard must be > 0 (got " + std::to_string(guard) + ")");
    if (safety > 1.0)
      out << "  warning: safety factor " << safety
          << " > 1: increments above the stable one; expect the energy guard to stop the run\n";
  }

  std::string
  ExplicitIntegrator::describe() const
  {
    std::ostringstream s;
    s << "central differences, lumped mass: dt_crit = " << dt_critical << " s ("
      << (use_global ? "global" : "element-by-element") << " estimate; element "
      << 2.0 / std::sqrt(estimate.element) << " s";
    if (estimate.global > 0.0)
      s << ", global " << 2.0 / std::sqrt(estimate.global) << " s";
    if (estimate.couplings > 0.0)
      s << ", couplings alone " << 2.0 / std::sqrt(estimate.couplings) << " s";
    s << ", xi = " << damping_ratio << "), safety factor " << safety;
    return s.str();
  }

  double
  ExplicitIntegrator::kinetic_energy(const FieldVector &v) const
  {
    const FieldVector &m = system.lumped_mass();
    double             e = 0.0;
    for (unsigned int i = 0; i < v.locally_owned_size(); ++i)
      e += m.local_element(i) * v.local_element(i) * v.local_element(i);
    return 0.5 * dealii::Utilities::MPI::sum(e, v.get_mpi_communicator());
  }

  void
  ExplicitIntegrator::net_force(const SystemForces &f, FieldVector &r) const
  {
    r = f.external;
    r -= f.internal;
    r -= f.damping;
    r -= f.bulk_viscosity;
  }

  void
  ExplicitIntegrator::refresh_stable_increment(const State &state)
  {
    estimate            = system.estimate_frequencies(state.time, state.u, use_global);
    const double omega2 = use_global ? estimate.global : estimate.element;
    AssertThrow(omega2 > 0.0, dealii::ExcMessage("no positive frequency estimate"));
    // Central differences with the damping ratio xi of the highest mode, conservatively the
    // largest damping rate paired with the largest frequency (theory Eq. 27).
    const double xi = estimate.damping / (2.0 * std::sqrt(omega2));
    damping_ratio   = xi;
    dt_critical     = 2.0 / std::sqrt(omega2) * (std::sqrt(1.0 + xi * xi) - xi);
  }

  void
  ExplicitIntegrator::initialize(State &state)
  {
    const unsigned int n = system.n_dofs();
    if (state.u.size() != n)
      system.initialize_vector(state.u);
    if (state.v.size() != n)
      system.initialize_vector(state.v);
    system.initialize_vector(state.a);
    system.set_prescribed_values(state.time, state.u);
    const FieldVector &m = system.lumped_mass();
    system.initialize_vector(inverse_mass);
    // Owned entries only: the updates below act on them, global DoF = first + local index.
    const unsigned int n_owned = m.locally_owned_size();
    const auto         first   = m.get_partitioner()->local_range().first;
    for (unsigned int i = 0; i < n_owned; ++i)
      {
        AssertThrow(m.local_element(i) > 0.0, dealii::ExcMessage("lumped mass entry <= 0"));
        inverse_mass.local_element(i) =
            system.is_prescribed(first + i) ? 0.0 : 1.0 / m.local_element(i);
      }
    system.evaluate_explicit(state.time, state.u, state.v, forces_old);
    net_force(forces_old, net);
    state.a = net;
    state.a.scale(inverse_mass);
    for (FieldVector *w : {&reactions_old, &reactions_new, &v_half, &u_new, &v_new, &a_new})
      system.initialize_vector(*w);
    prescribed.clear();
    for (unsigned int i = 0; i < n_owned; ++i)
      if (system.is_prescribed(first + i))
        {
          prescribed.push_back(i);
          reactions_old.local_element(i) = -net.local_element(i);
        }
    energy          = Energies();
    energy.kinetic  = kinetic_energy(state.v);
    energy.internal = forces_old.strain_energy;
    energy.joint    = forces_old.joint_energy;
    largest_energy  = energy.kinetic + energy.internal + energy.joint;
    initial_total   = energy.total();
    refresh_stable_increment(state);
  }

  void
  ExplicitIntegrator::step(State &state, const double dt)
  {
    // Plain fused loops over the entries: a few thousand DoFs per step do not pay for the
    // threaded vector operations' task overhead.
    // Owned entries, by local index (prescribed holds local indices too).
    const unsigned int n     = state.u.locally_owned_size();
    const double       t_new = state.time + dt;
    {
      double       *vh = v_half.begin(), *un = u_new.begin();
      const double *v0 = state.v.begin(), *a0 = state.a.begin(), *u0 = state.u.begin();
      for (unsigned int i = 0; i < n; ++i)
        {
          vh[i] = v0[i] + 0.5 * dt * a0[i];
          un[i] = u0[i] + dt * vh[i];
        }
    }
    system.set_prescribed_values(t_new, u_new);
    for (const unsigned int i : prescribed)
      v_half.local_element(i) = (u_new.local_element(i) - state.u.local_element(i)) / dt;

    // Forces at t_{n+1}: displacement-dependent terms at u_{n+1}, rate terms at v_{n+1/2}.
    try
      {
        system.evaluate_explicit(t_new, u_new, v_half, forces_new);
      }
    catch (const SolverError &e)
      {
        std::ostringstream why;
        why << "at t = " << t_new << " s: " << e.what() << ". The increment " << dt
            << " s against the stable increment " << dt_critical
            << " s: an unstable run inverts elements within a few dozen increments";
        throw SolverError(why.str(), SolverFailure::unstable_increment);
      }
    const SystemForces &f0 = forces_old, &f1 = forces_new;
    // Energy account: trapezoidal work of each force over du (theory Eq. 28).
    double sums[4] = {0.0, 0.0, 0.0, 0.0}; // external, damping, viscous, kinetic
    {
      const double *m = system.lumped_mass().begin(), *mi = inverse_mass.begin();
      const double *e0 = f0.external.begin(), *e1 = f1.external.begin();
      const double *i1 = f1.internal.begin(), *d0 = f0.damping.begin(), *d1 = f1.damping.begin();
      const double *b0 = f0.bulk_viscosity.begin(), *b1 = f1.bulk_viscosity.begin();
      const double *vh = v_half.begin(), *un = u_new.begin(), *u0 = state.u.begin();
      double       *an = a_new.begin(), *vn = v_new.begin(), *rn = reactions_new.begin();
      // The sums in locals, not in the array MPI reduces: kept in registers, in the same
      // order (the same bits).
      double external = 0.0, damping = 0.0, viscous = 0.0, kinetic = 0.0;
      for (unsigned int i = 0; i < n; ++i)
        {
          const double net_i = e1[i] - i1[i] - d1[i] - b1[i];
          an[i]              = net_i * mi[i];
          vn[i]              = vh[i] + 0.5 * dt * an[i];
          const double du    = un[i] - u0[i];
          external += (e0[i] + e1[i]) * du;
          damping += (d0[i] + d1[i]) * du;
          viscous += (b0[i] + b1[i]) * du;
          kinetic += m[i] * vn[i] * vn[i];
          rn[i] = 0.0;
        }
      sums[0] = external;
      sums[1] = damping;
      sums[2] = viscous;
      sums[3] = kinetic;
      for (const unsigned int i : prescribed)
        {
          // Prescribed accelerations are not resolved: the reaction is -net force.
          rn[i] = -(e1[i] - i1[i] - d1[i] - b1[i]);
          sums[0] += (reactions_old.local_element(i) + rn[i]) * (un[i] - u0[i]);
        }
    }
    {
      CommunicationClock::Scope exchange;
      dealii::Utilities::MPI::sum(dealii::ArrayView<const double>(sums, 4),
                                  state.u.get_mpi_communicator(),
                                  dealii::ArrayView<double>(sums, 4));
    }
    const double external = sums[0], damping = sums[1], viscous = sums[2], kinetic = sums[3];
    Energies     e = energy;
    e.external_work += 0.5 * external;
    e.damping_dissipation += 0.5 * damping;
    e.viscous_dissipation += 0.5 * viscous;
    e.kinetic  = 0.5 * kinetic;
    e.internal = f1.strain_energy;
    e.joint    = f1.joint_energy;

    // The guard: an unstable increment makes the highest mode grow without any work put in.
    const double scale = std::max(largest_energy, std::abs(e.external_work));
    const double error = std::abs(e.total() - initial_total); // E_total is conserved, not 0
    // A value that is not finite anywhere in the new state reaches the kinetic energy (through
    // the forces and the accelerations), so the full search runs only when the sums say so.
    if (poison_for_test(t_new, u_new) || !std::isfinite(e.kinetic) || !std::isfinite(e.internal) ||
        !std::isfinite(error))
      {
        const std::string what = non_finite_state(
            {{"displacement", &u_new}, {"velocity", &v_new}, {"acceleration", &a_new}});
        throw SolverError("at t = " + std::to_string(t_new) + " s " +
                              (what.empty() ? std::string("the energy is not finite") : what) +
                              " (the state at t = " + std::to_string(state.time) +
                              " s is kept); the increment " + std::to_string(dt) +
                              " s may exceed the stable increment " + std::to_string(dt_critical) +
                              " s",
                          SolverFailure::unstable_increment);
      }
    if (++n_steps > guard_warm_up && error > guard * scale)
      {
        std::ostringstream why;
        why << "at t = " << t_new
            << " s the energy balance is lost: |E_total - E_total(0)| = " << error << " is "
            << error / scale << " of the largest energy " << scale << " (guard " << guard
            << "). The increment " << dt << " s against the stable increment " << dt_critical
            << " s: the run is unstable";
        throw SolverError(why.str(), SolverFailure::unstable_increment);
      }

    energy         = e;
    largest_energy = std::max(largest_energy, std::abs(e.external_work));
    state.time     = t_new;
    state.u.swap(u_new);
    state.v.swap(v_new);
    state.a.swap(a_new);
    swap_forces(forces_old, forces_new);
    reactions_old.swap(reactions_new);
  }

  void
  ExplicitIntegrator::save(Checkpoint &c, const State &state) const
  {
    state_checkpoint::save_increment(c, "explicit/", state, forces_old, energy, reactions_old);
    c.put("explicit/guard",
          std::vector<double>{largest_energy, initial_total, static_cast<double>(n_steps)});
    c.put("explicit/stable_increment",
          std::vector<double>{dt_critical,
                              damping_ratio,
                              estimate.global,
                              estimate.element,
                              estimate.couplings,
                              estimate.damping});
  }

  void
  ExplicitIntegrator::load(const Checkpoint &c, State &state)
  {
    FieldVector layout;
    system.initialize_vector(layout);
    state_checkpoint::load_increment(
        c, "explicit/", layout, state, forces_old, energy, reactions_old);
    const auto &g      = c.get("explicit/guard");
    largest_energy     = g.at(0);
    initial_total      = g.at(1);
    n_steps            = static_cast<unsigned int>(g.at(2));
    const auto &s      = c.get("explicit/stable_increment");
    dt_critical        = s.at(0);
    damping_ratio      = s.at(1);
    estimate.global    = s.at(2);
    estimate.element   = s.at(3);
    estimate.couplings = s.at(4);
    estimate.damping   = s.at(5);
  }
} // namespace flexmbd
