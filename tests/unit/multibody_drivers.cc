// Motion drivers and interface loads of the multibody model (doc/theory.md Eqs. 38-40):
//  - a rigid bar hinged to the ground and driven through theta_p = 4 rad S(t / 0.05) (more
//    than half a turn), started at t = 0.04 s off the joints (wrong velocities): the consistent
//    initial conditions of MultibodyHHT::initialize give theta' = theta_p'(t) and the driving
//    moment I_A theta_p''(t) (closed form) within 1e-6;
//  - on the rigid pendulum and on a two-bar chain (a driven ground hinge, a driven tilted
//    hinge between the bars, a moment load), at random poses and multipliers:
//    (a) the interface loads in global axes are the joint reactions of the history output
//        (-lambda of the point equations on face a, +lambda on face b);
//    (b) per body, their resultant force and moment about the frame origin equal the
//        generalized forces Q - B^T lambda on the frame columns (dR, dpi), to round-off;
//    (c) their virtual work on a small motion dz equals -lambda . B dz + Q . dz with B dz by
//        central differences of Phi (not the analytic B).

#include <deal.II/base/symmetric_tensor.h>

#include <flexmbd/multibody/multibody_hht.h>
#include <flexmbd/multibody/multibody_system.h>
#include <flexmbd/multibody/rotation.h>
#include <flexmbd/postprocessing/multibody_history_source.h>

#include <cmath>
#include <random>

#include "check.h"

using namespace dealii;
using namespace flexmbd;

namespace
{
  const double rho = 7.8e-9, a = 10.0, L = 400.0, tau = 0.05;
  const double m = rho * a * a * L;

  /** A rigid bar along x from @p start, with its end faces LEFT and RIGHT. */
  FloatingFrameBody
  bar(const std::string &name, const Tensor<1, 3> &start)
  {
    Tensor<2, 3> J;
    J[0][0] = m * a * a / 6;
    J[1][1] = J[2][2] = m * (L * L + a * a) / 12;
    FloatingFrameBody body(name, m, start + Tensor<1, 3>({L / 2, 0, 0}), J);
    for (const auto &[face, x] : {std::make_pair("LEFT", -L / 2), std::make_pair("RIGHT", L / 2)})
      {
        FloatingFrameBody::Interface f;
        f.name   = face;
        f.offset = Tensor<1, 3>({x, 0, 0});
        body.add_interface(f);
      }
    return body;
  }

  /** Smooth step S(x) = 10 x^3 - 15 x^4 + 6 x^5 and its derivatives in t. */
  double
  step(const double t, const unsigned int derivative)
  {
    const double x = std::clamp(t / tau, 0.0, 1.0);
    switch (derivative)
      {
        case 0:
          return x * x * x * (10 - 15 * x + 6 * x * x);
        case 1:
          return 30 * x * x * (1 - x) * (1 - x) / tau;
        default:
          return (60 * x - 180 * x * x + 120 * x * x * x) / (tau * tau);
      }
  }

  /** max over bodies and frame columns of |interface loads - (Q - B^T lambda)|, and the scale;
   *  max |virtual work - FD|, and its scale. */
  void
  check_loads(const std::string           &what,
              const MultibodySystem       &system,
              const double                 t,
              const std::vector<BodyPose> &q,
              const Vector<double>        &lambda,
              std::mt19937                &gen)
  {
    std::uniform_real_distribution<double>  r(-1.0, 1.0);
    std::vector<std::vector<InterfaceLoad>> loads;
    system.interface_loads(t, q, lambda, loads);
    MultibodySystem::Evaluation ev;
    system.evaluate(t, q, Vector<double>(system.n_velocities()), ev);
    Vector<double> generalized(ev.Q), Btl(system.n_velocities());
    ev.B.Tvmult(Btl, lambda);
    generalized -= Btl;

    // (a) against the history's joint reactions.
    std::vector<MultibodyHistorySource::Probe>   probes;
    std::vector<MultibodyHistorySource::Station> stations;
    MultibodyHistorySource                       source(system, probes, stations);
    MultibodyState                               state;
    state.q      = q;
    state.lambda = lambda;
    source.set_state(state);
    double reaction = 0.0, reaction_scale = 0.0;
    for (unsigned int j = 0; j < system.joints().size(); ++j)
      {
        const auto        &joint = system.joints()[j];
        const Tensor<1, 3> F     = source.joint(j).force;
        const auto        &ea = joint.end_a(), &eb = joint.end_b();
        reaction = std::max(reaction, (q[ea.body].A * loads[ea.body][ea.face].force - F).norm());
        if (eb.body >= 0)
          reaction = std::max(reaction, (q[eb.body].A * loads[eb.body][eb.face].force + F).norm());
        reaction_scale = std::max(reaction_scale, F.norm());
      }
    test::check_below(what + ": (a) |A F_a - JOINT_F| / |JOINT_F| (and -JOINT_F on face b)",
                      reaction / reaction_scale,
                      1e-13);

    // (b) resultants on the frame columns.
    double frame = 0.0, frame_scale = 0.0;
    for (unsigned int b = 0; b < system.bodies().size(); ++b)
      {
        Tensor<1, 3> force, moment;
        for (unsigned int f = 0; f < loads[b].size(); ++f)
          {
            const Tensor<1, 3> u = system.bodies()[b].interfaces()[f].offset;
            force += loads[b][f].force;
            moment += cross_product_3d(u, loads[b][f].force) + loads[b][f].moment;
          }
        force                = q[b].A * force; // dR is global
        const unsigned int o = system.offset(b);
        for (unsigned int i = 0; i < 3; ++i)
          {
            frame       = std::max({frame,
                                    std::abs(force[i] - generalized[o + i]),
                                    std::abs(moment[i] - generalized[o + 3 + i])});
            frame_scale = std::max({frame_scale, std::abs(force[i]), std::abs(moment[i])});
          }
      }
    test::check_below(what + ": (b) max |interface resultants - (Q - B^T lambda)| / max",
                      frame / frame_scale,
                      1e-13);

    // (c) virtual work on a small motion, against differences of Phi.
    double work_error = 0.0, work_scale = 0.0;
    for (unsigned int trial = 0; trial < 4; ++trial)
      {
        Vector<double> dz(system.n_velocities());
        for (auto &x : dz)
          x = r(gen);
        const double   eps = 1e-6;
        auto           qp = q, qm = q;
        Vector<double> dzp(dz), dzm(dz);
        dzp *= eps;
        dzm *= -eps;
        system.advance(qp, dzp);
        system.advance(qm, dzm);
        MultibodySystem::Evaluation ep, em;
        system.evaluate(t, qp, Vector<double>(system.n_velocities()), ep);
        system.evaluate(t, qm, Vector<double>(system.n_velocities()), em);
        double expected = ev.Q * dz;
        for (unsigned int k = 0; k < lambda.size(); ++k)
          expected -= lambda[k] * (ep.phi[k] - em.phi[k]) / (2 * eps);
        double work = 0.0;
        for (unsigned int b = 0; b < system.bodies().size(); ++b)
          {
            const unsigned int o = system.offset(b);
            Tensor<1, 3>       dR, dpi;
            for (unsigned int i = 0; i < 3; ++i)
              {
                dR[i]  = dz[o + i];
                dpi[i] = dz[o + 3 + i];
              }
            for (unsigned int f = 0; f < loads[b].size(); ++f)
              {
                // The face's motion in frame axes: dx = A^T dR + dpi x u, dtheta = dpi.
                const Tensor<1, 3> u  = system.bodies()[b].interfaces()[f].offset;
                const Tensor<1, 3> dx = transpose(q[b].A) * dR + cross_product_3d(dpi, u);
                work += loads[b][f].force * dx + loads[b][f].moment * dpi;
              }
          }
        work_error = std::max(work_error, std::abs(work - expected));
        work_scale = std::max(work_scale, std::abs(expected));
      }
    test::check_below(what + ": (c) max |virtual work - FD of -lambda . Phi| / max",
                      work_error / work_scale,
                      1e-7);
  }
} // namespace

int
main()
{
  std::mt19937                           gen(7);
  std::uniform_real_distribution<double> r(-1.0, 1.0);
  const Tensor<1, 3>                     z({0, 0, 1});
  const double                           I_A   = m * (L * L / 3 + a * a / 12);
  const double                           turns = 4.0; // rad
  auto ramp = std::make_shared<RampAmplitude>(RampAmplitude::Shape::smooth_step, 0, tau, 0, 1);

  // The rigid pendulum.
  MultibodySystem pendulum;
  pendulum.add_body(bar("BAR", Tensor<1, 3>()));
  RevoluteConstraint hinge("HINGE", {0, 0}, {-1, 0}, z, Tensor<1, 3>());
  hinge.drive(turns, ramp);
  pendulum.add_joint(hinge);
  pendulum.setup(1e-9);
  test::check_below(
      "pendulum: 6 equations kept, |n - 6|", std::abs(int(pendulum.n_constraints()) - 6), 0);

  // Rheonomic initial conditions at t = 0.04 s, theta = theta_p(t) = 3.77 rad (past pi).
  const double   t0 = 0.04, theta = turns * step(t0, 0);
  MultibodyState state;
  state.time   = t0;
  state.q      = pendulum.reference_configuration();
  state.q[0].A = rotation::exp(theta * z);
  state.q[0].R = state.q[0].A * Tensor<1, 3>({L / 2, 0, 0});
  state.v.reinit(pendulum.n_velocities());
  state.v[0] = 3.0; // off the joints: projected
  MultibodyHHT::Parameters hp;
  MultibodyHHT(pendulum, hp).initialize(state);
  test::check_below("driven angle: |angle() - remainder(theta_p, 2 pi)| (rad)",
                    std::abs(pendulum.joints()[0].angle(pendulum.bodies(), state.q) -
                             std::remainder(theta, 2 * M_PI)),
                    1e-14);
  test::check_close(
      "consistent omega_z = theta_p'(t) (rad/s)", state.v[5], turns * step(t0, 1), 1e-8);
  test::check_close(
      "consistent alpha_z = theta_p''(t) (rad/s^2)", state.a[5], turns * step(t0, 2), 1e-6);
  test::check_close("driving moment = I_A theta_p''(t) (N mm)",
                    pendulum.drive_moment(0, state.lambda),
                    I_A * turns * step(t0, 2),
                    1e-6);
  test::check_close("driver power = I_A theta_p'' theta_p' (mW)",
                    pendulum.driver_power(t0, state.q, state.v, state.lambda),
                    I_A * turns * step(t0, 2) * turns * step(t0, 1),
                    1e-6);

  const auto random_pose = [&](BodyPose &p) {
    p.A = rotation::exp(Tensor<1, 3>({r(gen), r(gen), 3 * r(gen)}));
    p.R += Tensor<1, 3>({10 * r(gen), 10 * r(gen), 10 * r(gen)});
  };
  const auto random_multipliers = [&](const MultibodySystem &s) {
    Vector<double> lambda(s.n_constraints());
    for (auto &l : lambda)
      l = 1e4 * r(gen);
    return lambda;
  };
  auto q = pendulum.reference_configuration();
  random_pose(q[0]);
  check_loads("pendulum", pendulum, 0.02, q, random_multipliers(pendulum), gen);

  // The two-bar chain with a moment load on the second bar's free end.
  MultibodySystem chain;
  chain.add_body(bar("P", Tensor<1, 3>()));
  chain.add_body(bar("Q", Tensor<1, 3>({L, 0, 0})));
  RevoluteConstraint ground("A", {0, 0}, {-1, 0}, z, Tensor<1, 3>());
  ground.drive(turns, ramp);
  RevoluteConstraint elbow("B", {1, 0}, {0, 1}, Tensor<1, 3>({0.3, 0.2, 1}), Tensor<1, 3>());
  elbow.drive(-2.0, ramp);
  chain.add_joint(ground);
  chain.add_joint(elbow);
  chain.add_moment({"M", 1, 1, Tensor<1, 3>({1e3, -2e3, 5e3}), ramp});
  chain.setup(1e-9);
  test::check_below(
      "chain: 12 equations kept, |n - 12|", std::abs(int(chain.n_constraints()) - 12), 0);
  q = chain.reference_configuration();
  random_pose(q[0]);
  random_pose(q[1]);
  check_loads("chain", chain, 0.02, q, random_multipliers(chain), gen);
  return test::result();
}
