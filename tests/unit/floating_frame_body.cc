// The floating-frame body against the full FE model it is reduced from (16 Q2 bar, 10 x 10 x
// 400 mm, both end faces as Craig–Bampton interfaces, 4 normal modes -> 10 flexible modes):
//  - mass, modal mass = I, and the mean-axis conditions (int rho Phi = 0, int rho u0 x Phi = 0)
//    of the orthonormalized flexible modes;
//  - its rigid block against RigidBodyProperties (same mesh, independent quadrature);
//  - kinetic energy 1/2 v^T M(eta) v against 1/2 rdot^T M_FE rdot of the FE velocity field of
//    the same motion, at a random pose (large rotation, finite eta) and velocity;
//  - the quadratic-velocity forces against -dr_j^T M_FE a_v, the FE inertia forces of the same
//    motion's velocity-dependent acceleration a_v = A [w x (w x u) + 2 w x Phi eta'];
//  - the same two against the FE model for the frame attached to face A (origin at A, the modes
//    of the bar clamped there: int rho Phi != 0, S_0 = m (X_c - X_A) != 0), its rigid block
//    against RigidBodyProperties moved to A, the modes' face-A coordinates (0) and the first
//    clamped bending frequency against Euler–Bernoulli's cantilever;
//  - the joint constraint Jacobian B (with a motion driver on the second joint) against central
//    differences of Phi along q (+) eps dz;
//  - with geometric stiffness, the exact dQ/dlambda against differences of Q in lambda, and
//    M, Q, B independent of the frames' positions and rates.

#include <deal.II/base/mpi.h>
#include <deal.II/grid/grid_generator.h>

#include <flexmbd/body/solid_model.h>
#include <flexmbd/materials/st_venant_kirchhoff.h>
#include <flexmbd/multibody/floating_frame_body.h>
#include <flexmbd/multibody/multibody_system.h>
#include <flexmbd/multibody/rigid_body_properties.h>
#include <flexmbd/multibody/rotation.h>
#include <flexmbd/rom/attached_frame_modes.h>
#include <flexmbd/rom/craig_bampton.h>

#include <map>
#include <random>

#include "check.h"
#include "free_bar.h"

using namespace dealii;
using namespace flexmbd;

int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  const test::FreeBar              bar;
  const double                     rho = bar.rho, a = bar.a, L = bar.L;
  const SolidModel                &model  = *bar.model;
  const auto                      &face_A = bar.face_A, &face_B = bar.face_B;
  const Tensor<1, 3>               z({0, 0, 1});
  const unsigned int               n = model.n_dofs();
  const SparseMatrix<double>      &M = model.serial_mass();
  CraigBampton::Parameters         cp;
  cp.n_normal_modes = 4;
  const CraigBampton rom(*bar.K,
                         M,
                         std::vector<bool>(n, false),
                         {InterfaceCoordinates(*face_A), InterfaceCoordinates(*face_B)},
                         cp);
  const unsigned int nf = rom.size() - 6;

  // DoF components, nodes and reference positions.
  const auto                  layout    = model.nodal_layout();
  const auto                 &component = layout.component;
  const auto                 &support   = layout.position;
  std::vector<Vector<double>> modes;
  std::vector<double>         lambda;
  for (unsigned int k = 6; k < rom.size(); ++k)
    {
      modes.push_back(rom.modal_shape(k));
      lambda.push_back(rom.modal_eigenvalues()[k]);
    }
  const RigidBodyProperties props(bar.tria, 1, *bar.material);
  const Tensor<1, 3>        X0 = props.center_of_mass();
  FloatingFrameBody         body("BAR",
                         X0,
                         M,
                         component,
                         layout.x_dof,
                         std::vector<bool>(n, true),
                         support,
                         modes,
                         lambda,
                         std::vector<double>(nf, 0.0));

  // Nodal fields (3 DoFs per support point).
  std::map<std::vector<double>, std::array<unsigned int, 3>> nodes;
  for (unsigned int d = 0; d < n; ++d)
    nodes[{support[d][0], support[d][1], support[d][2]}][component[d]] = d;
  const auto field_at = [&](const Vector<double> &f, const std::array<unsigned int, 3> &ids) {
    return Tensor<1, 3>({f[ids[0]], f[ids[1]], f[ids[2]]});
  };

  // Kinetic energy and quadratic-velocity forces of @p body (frame origin @p X0, flexible
  // modes @p modes) against the FE model at a random pose and velocity; returns the pose.
  const auto inertia_against_fe = [&](const std::string                 &frame,
                                      const FloatingFrameBody           &body,
                                      const Tensor<1, 3>                &X0,
                                      const std::vector<Vector<double>> &modes,
                                      const std::vector<double>         &lambda,
                                      std::mt19937                      &gen) {
    std::uniform_real_distribution<double> r(-1.0, 1.0);
    BodyPose pose{X0, Tensor<2, 3>(unit_symmetric_tensor<3>()), Vector<double>(nf)};
    pose.A = rotation::exp(Tensor<1, 3>({0.7 * r(gen), 0.5 * r(gen), 2.0}));
    pose.R += Tensor<1, 3>({r(gen), r(gen), r(gen)});
    for (unsigned int k = 0; k < nf; ++k)
      pose.eta[k] = 0.02 * r(gen);
    Vector<double> vel(6 + nf);
    for (unsigned int i = 0; i < vel.size(); ++i)
      vel[i] = (i < 3 ? 1e3 : i < 6 ? 30.0 : 2.0) * r(gen);
    Tensor<1, 3> omega({vel[3], vel[4], vel[5]}), Rdot({vel[0], vel[1], vel[2]});

    // u = X - X0 + Phi eta, Phi eta'.
    Vector<double> deformation(n), rate(n);
    for (unsigned int k = 0; k < nf; ++k)
      {
        deformation.add(pose.eta[k], modes[k]);
        rate.add(vel[6 + k], modes[k]);
      }
    Vector<double> rdot(n), accel(n);
    for (const auto &[X, ids] : nodes)
      {
        const Tensor<1, 3> uX = Tensor<1, 3>({X[0], X[1], X[2]}) - X0 + field_at(deformation, ids);
        const Tensor<1, 3> wd = field_at(rate, ids);
        const Tensor<1, 3> vX = Rdot + pose.A * (cross_product_3d(omega, uX) + wd);
        const Tensor<1, 3> aX = pose.A * (cross_product_3d(omega, cross_product_3d(omega, uX)) +
                                          2.0 * cross_product_3d(omega, wd));
        for (unsigned int i = 0; i < 3; ++i)
          {
            rdot[ids[i]]  = vX[i];
            accel[ids[i]] = aX[i];
          }
      }
    Vector<double> Mv(n);
    M.vmult(Mv, rdot);
    FullMatrix<double> Mq(6 + nf, 6 + nf);
    body.add_mass_matrix(pose, Mq, 0);
    Vector<double> Mqv(6 + nf);
    Mq.vmult(Mqv, vel);
    test::check_close(
        frame + ": kinetic energy: FFRF vs FE field", 0.5 * (Mqv * vel), 0.5 * (Mv * rdot), 1e-10);

    // Quadratic-velocity forces: Q_j = -dr_j^T M_FE a_v.
    Vector<double> Q(6 + nf), Ma(n);
    body.add_forces(pose, vel, Q, 0);
    for (unsigned int k = 0; k < nf; ++k)
      Q[6 + k] += lambda[k] * pose.eta[k]; // take the elastic force out
    M.vmult(Ma, accel);
    double worst = 0.0, scale = 0.0;
    for (unsigned int j = 0; j < 6 + nf; ++j)
      {
        Vector<double> dr(n);
        if (j >= 6)
          {
            for (const auto &[X, ids] : nodes)
              {
                const Tensor<1, 3> p = pose.A * field_at(modes[j - 6], ids);
                for (unsigned int i = 0; i < 3; ++i)
                  dr[ids[i]] = p[i];
              }
          }
        else
          for (const auto &[X, ids] : nodes)
            {
              Tensor<1, 3> e;
              e[j % 3] = 1.0;
              const Tensor<1, 3> uX =
                  Tensor<1, 3>({X[0], X[1], X[2]}) - X0 + field_at(deformation, ids);
              const Tensor<1, 3> p = j < 3 ? e : Tensor<1, 3>(pose.A * cross_product_3d(e, uX));
              for (unsigned int i = 0; i < 3; ++i)
                dr[ids[i]] = p[i];
            }
        const double fe = -(dr * Ma);
        worst           = std::max(worst, std::abs(Q[j] - fe));
        scale           = std::max(scale, std::abs(fe));
      }
    test::check_below(
        frame + ": quadratic-velocity forces: max |FFRF - FE| / max |FE|", worst / scale, 1e-9);
    return pose;
  };

  // Mass, modal mass, mean axes, rigid block.
  BodyPose           pose0{X0, Tensor<2, 3>(unit_symmetric_tensor<3>()), Vector<double>(nf)};
  FullMatrix<double> M0(6 + nf, 6 + nf);
  body.add_mass_matrix(pose0, M0, 0);
  test::check_close("mass vs rho a^2 L", body.mass(), rho * a * a * L, 1e-12);
  double modal_mass = 0, coupling = 0;
  for (unsigned int k = 0; k < nf; ++k)
    for (unsigned int l = 0; l < nf; ++l)
      modal_mass = std::max(modal_mass, std::abs(M0(6 + k, 6 + l) - (k == l ? 1.0 : 0.0)));
  for (unsigned int i = 0; i < 6; ++i)
    for (unsigned int k = 0; k < nf; ++k)
      coupling = std::max(coupling, std::abs(M0(i, 6 + k)));
  test::check_below("max |M_eta,eta - I|", modal_mass, 1e-9);
  test::check_below("mean axes: max |M_(R,omega),eta| at eta = 0 / sqrt(m J)",
                    coupling / std::sqrt(body.mass() * props.inertia()[2][2]),
                    1e-8);
  for (unsigned int i = 0; i < 3; ++i)
    test::check_close("J_" + std::to_string(i) + std::to_string(i) + " vs RigidBodyProperties",
                      M0(3 + i, 3 + i),
                      props.inertia()[i][i],
                      1e-10);

  // A random pose and velocity: kinetic energy and quadratic-velocity forces.
  std::mt19937   gen(7);
  const BodyPose pose = inertia_against_fe("mean axis", body, X0, modes, lambda, gen);
  std::uniform_real_distribution<double> r(-1.0, 1.0);

  // Constraint Jacobian: the bar hinged at face A to the ground and at face B to a rigid body.
  MultibodySystem    system;
  FullMatrix<double> flexible(rom.size(), nf); // the flexible modes' columns of Q
  for (unsigned int j = 0; j < rom.size(); ++j)
    for (unsigned int k = 0; k < nf; ++k)
      flexible(j, k) = rom.modal_transformation()(j, 6 + k);
  for (const auto &f : {face_A, face_B})
    body.add_interface(FloatingFrameBody::reduced_interface(f->name(),
                                                            f->reference_point() - X0,
                                                            flexible,
                                                            f == face_A ? 0 : 1,
                                                            f->axis(),
                                                            f->inplane_axis()));
  system.add_body(body);
  FloatingFrameBody link(
      "LINK", 1e-4, Point<3>(L + 100, 0, 0), Tensor<2, 3>(1.0 * unit_symmetric_tensor<3>()));
  FloatingFrameBody::Interface end;
  end.name   = "END";
  end.offset = Tensor<1, 3>({-100, 0, 0});
  link.add_interface(end);
  system.add_body(link);
  system.add_joint(RevoluteConstraint("GROUND", {0, 0}, {-1, 0}, z, face_A->reference_point()));
  // The second joint a motion driver (its sixth equation between two moving faces).
  RevoluteConstraint driven("LINK", {0, 1}, {1, 0}, Tensor<1, 3>({0.3, 0, 1}), Tensor<1, 3>());
  driven.drive(0.7, std::make_shared<ConstantAmplitude>(1.0));
  system.add_joint(driven);
  system.setup(1e-9);
  auto q = system.reference_configuration();
  q[0]   = pose;
  q[1].A = rotation::exp(Tensor<1, 3>({0.2, -0.4, 1.1}));
  MultibodySystem::Evaluation ev;
  system.evaluate(0.0, q, Vector<double>(system.n_velocities()), ev);
  Vector<double> dz(system.n_velocities());
  for (unsigned int i = 0; i < dz.size(); ++i)
    dz[i] = (i % (6 + nf) < 6 ? 1.0 : 0.01) * r(gen);
  const double   eps = 1e-6;
  auto           qp = q, qm = q;
  Vector<double> dzp(dz), dzm(dz);
  dzp *= eps;
  dzm *= -eps;
  system.advance(qp, dzp);
  system.advance(qm, dzm);
  MultibodySystem::Evaluation ep, em;
  system.evaluate(0.0, qp, Vector<double>(system.n_velocities()), ep);
  system.evaluate(0.0, qm, Vector<double>(system.n_velocities()), em);
  Vector<double> Bdz(system.n_constraints());
  ev.B.vmult(Bdz, dz);
  double jac = 0.0, jac_scale = 0.0;
  for (unsigned int i = 0; i < Bdz.size(); ++i)
    {
      const double fd = (ep.phi[i] - em.phi[i]) / (2 * eps);
      jac             = std::max(jac, std::abs(Bdz[i] - fd));
      jac_scale       = std::max(jac_scale, std::abs(fd));
    }
  test::check_below("constraint Jacobian: max |B dz - FD| / max |FD|", jac / jac_scale, 1e-6);
  test::check_below(
      "no redundant equations (11 on 2 bodies): dropped", system.redundant_equations().size(), 0);

  // The same system with a stiffening bar (18 random symmetric K_g,k: the 6 centrifugal cases
  // and 6 per face) and a moment load on face B, at a random velocity and multipliers:
  //  - dQ/dlambda (geometric_force_gradient) against central differences of Q in lambda (Q is
  //    linear in lambda: only round-off remains), which MultibodyHHT's matrix takes as exact;
  //  - M, Q and B do not change with the frames' positions R and rates R' (MultibodyHHT forms
  //    the translation columns of its matrix from M alone).
  std::vector<FullMatrix<double>> cases;
  for (unsigned int c = 0; c < 18; ++c)
    {
      FullMatrix<double> Kc(nf, nf);
      for (unsigned int k = 0; k < nf; ++k)
        for (unsigned int l = 0; l <= k; ++l)
          Kc(k, l) = Kc(l, k) = r(gen);
      cases.push_back(Kc);
    }
  // The system with the bar stiffened by these cases: as forces, or as second-order kinematics.
  const auto stiffened = [&](const bool second_order_kinematics) {
    FloatingFrameBody bar = system.bodies()[0];
    bar.set_geometric_stiffness(cases, second_order_kinematics);
    MultibodySystem stiffened_system;
    stiffened_system.add_body(bar);
    stiffened_system.add_body(system.bodies()[1]);
    for (const auto &j : system.joints())
      stiffened_system.add_joint(j);
    stiffened_system.add_moment(
        {"TWIST", 0, 1, Tensor<1, 3>({1e3, -2e3, 5e3}), std::make_shared<ConstantAmplitude>(1.0)});
    stiffened_system.setup(1e-9);
    return stiffened_system;
  };
  const MultibodySystem    stiff     = stiffened(false);
  const FloatingFrameBody &stiff_bar = stiff.bodies()[0];
  Vector<double>           v_stiff(stiff.n_velocities()), multipliers(stiff.n_constraints());
  for (unsigned int i = 0; i < v_stiff.size(); ++i)
    v_stiff[i] = (i % (6 + nf) < 3 ? 1e3 : i % (6 + nf) < 6 ? 30.0 : 2.0) * r(gen);
  for (unsigned int k = 0; k < multipliers.size(); ++k)
    multipliers[k] = 1e3 * r(gen);
  FullMatrix<double> dQ_dlambda;
  stiff.geometric_force_gradient(0.0, q, dQ_dlambda);
  double gradient_error = 0.0, gradient_scale = 0.0;
  for (unsigned int k = 0; k < multipliers.size(); ++k)
    {
      const double   dl = 1e3; // Q is linear in lambda: a large step only lowers round-off
      Vector<double> lp(multipliers), lm(multipliers);
      lp[k] += dl;
      lm[k] -= dl;
      MultibodySystem::Evaluation sp, sm;
      stiff.evaluate(0.0, q, v_stiff, sp, &lp);
      stiff.evaluate(0.0, q, v_stiff, sm, &lm);
      for (unsigned int i = 0; i < stiff.n_velocities(); ++i)
        {
          const double fd = (sp.Q[i] - sm.Q[i]) / (2 * dl);
          gradient_error  = std::max(gradient_error, std::abs(dQ_dlambda(i, k) - fd));
          gradient_scale  = std::max(gradient_scale, std::abs(fd));
        }
    }
  test::check_below("geometric forces: dQ/dlambda, max |exact - FD| / max |FD|",
                    gradient_error / gradient_scale,
                    1e-9);
  {
    auto           q_moved = q;
    Vector<double> v_moved(v_stiff);
    for (unsigned int b = 0; b < q_moved.size(); ++b)
      for (unsigned int d = 0; d < 3; ++d)
        {
          q_moved[b].R[d] += 50.0 * r(gen);
          v_moved[stiff.offset(b) + d] += 1e3 * r(gen);
        }
    MultibodySystem::Evaluation e0, e1;
    stiff.evaluate(0.0, q, v_stiff, e0, &multipliers);
    stiff.evaluate(0.0, q_moved, v_moved, e1, &multipliers);
    double change = 0.0;
    for (unsigned int i = 0; i < stiff.n_velocities(); ++i)
      {
        change = std::max(change, std::abs(e1.Q[i] - e0.Q[i]) / e0.Q.linfty_norm());
        for (unsigned int j = 0; j < stiff.n_velocities(); ++j)
          change = std::max(change, std::abs(e1.M(i, j) - e0.M(i, j)) / e0.M.linfty_norm());
        for (unsigned int k = 0; k < stiff.n_constraints(); ++k)
          change = std::max(change, std::abs(e1.B(k, i) - e0.B(k, i)) / e0.B.linfty_norm());
      }
    test::check_below("M, Q, B at other R and R': max relative change", change, 1e-14);
  }

  // The same cases as second-order kinematics (the mean-axis form, doc/theory.md Sec. 9.3):
  //  - the faces' coordinates gain -1/2 eta^T K_c eta: B against central differences of Phi;
  //  - the joints' part of the first-order forces, -K_g(s(lambda)) eta, is what the faces'
  //    second-order Jacobian adds to the modal rows of -B^T lambda (the same stiffening, now a
  //    constraint force; the frames' rows differ at second order, the joints' lever arms
  //    including the shortening);
  //    the modal forces at lambda = 0 (centrifugal and the moment load's cases) are those of
  //    the force form;
  //  - power balance of the free body: v^T Q + 1/2 v^T M' v = -d/dt(1/2 eta^T Lambda eta)
  //    holds with the centrifugal cases in the kinetic energy; as forces alone they miss
  //    exactly the stiffening's power eta'^T K_g(omega) eta (the imbalance over it is -1).
  {
    const MultibodySystem       kinematic        = stiffened(true);
    const FloatingFrameBody    &second_order_bar = kinematic.bodies()[0];
    MultibodySystem::Evaluation ek, ekp, ekm, ef, ef0;
    kinematic.evaluate(0.0, q, v_stiff, ek, &multipliers);
    auto           qp = q, qm = q;
    Vector<double> dzp(dz), dzm(dz);
    dzp *= 1e-6;
    dzm *= -1e-6;
    kinematic.advance(qp, dzp);
    kinematic.advance(qm, dzm);
    kinematic.evaluate(0.0, qp, v_stiff, ekp, &multipliers);
    kinematic.evaluate(0.0, qm, v_stiff, ekm, &multipliers);
    Vector<double> Bdz_k(kinematic.n_constraints());
    ek.B.vmult(Bdz_k, dz);
    double jac_k = 0.0, jac_k_scale = 0.0;
    for (unsigned int i = 0; i < Bdz_k.size(); ++i)
      {
        const double fd = (ekp.phi[i] - ekm.phi[i]) / 2e-6;
        jac_k           = std::max(jac_k, std::abs(Bdz_k[i] - fd));
        jac_k_scale     = std::max(jac_k_scale, std::abs(fd));
      }
    test::check_below("second-order faces: constraint Jacobian, max |B dz - FD| / max |FD|",
                      jac_k / jac_k_scale,
                      1e-6);

    Vector<double> zero(multipliers.size());
    stiff.evaluate(0.0, q, v_stiff, ef, &multipliers);
    stiff.evaluate(0.0, q, v_stiff, ef0, &zero);
    Vector<double> Bl_k(kinematic.n_velocities()), Bl_f(kinematic.n_velocities());
    ek.B.Tvmult(Bl_k, multipliers);
    ef.B.Tvmult(Bl_f, multipliers);
    double same = 0.0, same_scale = 0.0, modal = 0.0, modal_scale = 0.0;
    for (unsigned int i = 0; i < kinematic.n_velocities(); ++i)
      {
        if (i < 6 || i >= 6 + nf)
          continue; // the frames' rows: the joints' lever arms now include the shortening
        const double joints_force_form = ef.Q[i] - ef0.Q[i];
        same        = std::max(same, std::abs(joints_force_form + (Bl_k[i] - Bl_f[i])));
        same_scale  = std::max(same_scale, std::abs(joints_force_form));
        modal       = std::max(modal, std::abs(ek.Q[i] - ef0.Q[i]));
        modal_scale = std::max(modal_scale, std::abs(ef0.Q[i]));
      }
    test::check_below("second-order faces: modal rows of -(B - B_linear)^T lambda vs the joints' "
                      "-K_g(s) eta (max difference / max force)",
                      same / same_scale,
                      1e-10);
    test::check_below("second-order faces: modal forces at lambda = 0 vs the force form (relative)",
                      modal / modal_scale,
                      1e-12);

    const auto power_imbalance = [&](const FloatingFrameBody &b) {
      const BodyPose &p = q[0];
      Vector<double>  v(b.n_velocities()), Q(b.n_velocities());
      for (unsigned int i = 0; i < v.size(); ++i)
        v[i] = v_stiff[i];
      b.add_forces(p, v, Q, 0);
      b.add_geometric_forces(p, v, std::vector<InterfaceLoad>(b.interfaces().size()), Q, 0);
      // M' along the motion, by central differences of M at q (+) -eps v and q (+) eps v.
      MultibodySystem alone;
      alone.add_body(b);
      alone.setup(1e-9);
      std::vector<BodyPose> qa{p}, qb{p};
      const double          eps = 1e-7;
      Vector<double>        step(v);
      step *= eps;
      alone.advance(qa, step);
      step *= -1.0;
      alone.advance(qb, step);
      FullMatrix<double> Ma(v.size(), v.size()), Mb(v.size(), v.size());
      b.add_mass_matrix(qa[0], Ma, 0);
      b.add_mass_matrix(qb[0], Mb, 0);
      Ma.add(-1.0, Mb);
      double elastic_power = 0.0; // d/dt 1/2 eta^T Lambda eta
      for (unsigned int k = 0; k < nf; ++k)
        elastic_power += lambda[k] * p.eta[k] * v[6 + k];
      return Q * v + 0.5 * Ma.matrix_norm_square(v) / (2 * eps) + elastic_power;
    };
    // The stiffening's power eta'^T K_g(omega) eta, from the centrifugal forces alone.
    Vector<double> v0(stiff_bar.n_velocities()), Qg(stiff_bar.n_velocities());
    for (unsigned int i = 0; i < v0.size(); ++i)
      v0[i] = v_stiff[i];
    stiff_bar.add_geometric_forces(
        q[0], v0, std::vector<InterfaceLoad>(stiff_bar.interfaces().size()), Qg, 0);
    const double stiffening_power = -(Qg * v0);
    test::check_below(
        "power balance of the free body, linear modes: |imbalance| / stiffening power",
        std::abs(power_imbalance(system.bodies()[0]) / stiffening_power),
        1e-6);
    test::check_below("power balance, centrifugal cases in the kinetic energy: the same",
                      std::abs(power_imbalance(second_order_bar) / stiffening_power),
                      1e-6);
    test::check_close("power balance, centrifugal cases as forces only: imbalance / stiffening "
                      "power (T + V changes by minus it)",
                      power_imbalance(stiff_bar) / stiffening_power,
                      -1.0,
                      1e-5);
  }

  // The frame attached to face A (doc/theory.md Sec. 10, "Attached frame"): the modes of the
  // bar clamped at A (B's six constraint modes and the 4 fixed-interface modes,
  // orthonormalized), the frame origin at A's reference point.
  const AttachedFrameModes    attached(rom.reduced_mass(), rom.reduced_stiffness(), 0);
  std::vector<Vector<double>> clamped;
  for (unsigned int k = 0; k < attached.n_modes(); ++k)
    {
      Vector<double> phi(n);
      for (unsigned int j = 0; j < rom.size(); ++j)
        phi.add(attached.transformation()(j, k), rom.basis_vector(j));
      clamped.push_back(std::move(phi));
    }
  const InterfaceCoordinates at_A(*face_A);
  double                     moved = 0.0, tip = 0.0;
  for (const auto &phi : clamped)
    for (unsigned int c = 0; c < 6; ++c)
      {
        moved = std::max(moved, std::abs(at_A.value(c, phi)));
        tip   = std::max(tip, std::abs(InterfaceCoordinates(*face_B).value(c, phi)));
      }
  test::check_below(
      "attached: max |face A's coordinates| of the modes / max |face B's|", moved / tip, 1e-10);
  // First bending frequency against the Euler–Bernoulli cantilever, 1.8751^2 sqrt(EI / (rho A
  // L^4)) (the 3D bar, L/a = 40, has shear and Poisson corrections well below 1 %); bending
  // comes in pairs (square section).
  const double omega_cantilever =
      1.875104 * 1.875104 * std::sqrt(bar.E * a * a / 12.0 / (rho * std::pow(L, 4)));
  test::check_close("attached: first clamped bending frequency vs Euler-Bernoulli (rad/s)",
                    std::sqrt(attached.eigenvalues()[0]),
                    omega_cantilever,
                    0.01);
  test::check_close(
      "attached: its pair (rad/s)", std::sqrt(attached.eigenvalues()[1]), omega_cantilever, 0.01);
  const Tensor<1, 3> XA = face_A->reference_point();
  FloatingFrameBody  hub_body("BAR",
                             XA,
                             M,
                             component,
                             layout.x_dof,
                             std::vector<bool>(n, true),
                             support,
                             clamped,
                             attached.eigenvalues(),
                             std::vector<double>(nf, 0.0));
  // Rigid-body limit at eta = 0: m, the static moment m (X0 - XA) and the inertia about XA
  // (parallel axes) against RigidBodyProperties; the modal mass I, and the coupling of the
  // frame's translation to the modes (int rho Phi, zero in the mean-axis frame) not zero.
  FullMatrix<double> MA(6 + nf, 6 + nf);
  hub_body.add_mass_matrix(
      {XA, Tensor<2, 3>(unit_symmetric_tensor<3>()), Vector<double>(nf)}, MA, 0);
  const Tensor<1, 3> d       = X0 - XA;
  const double       m_total = props.mass();
  double             rigid = 0.0, modal = 0.0, S1 = 0.0;
  for (unsigned int i = 0; i < 3; ++i)
    for (unsigned int j = 0; j < 3; ++j)
      {
        const double J_A = props.inertia()[i][j] + m_total * ((i == j ? d * d : 0.0) - d[i] * d[j]);
        rigid = std::max(rigid, std::abs(MA(3 + i, 3 + j) - J_A) / props.inertia()[2][2]);
        // M_R,omega = -S~, S~ b = S x b with S = m d: entry (i, j) is -eps_ikj S_k.
        Tensor<1, 3> ej;
        ej[j]                 = 1.0;
        const Tensor<1, 3> Sb = cross_product_3d(m_total * d, ej);
        rigid                 = std::max(rigid, std::abs(MA(i, 3 + j) + Sb[i]) / (m_total * L));
      }
  for (unsigned int k = 0; k < nf; ++k)
    {
      for (unsigned int l = 0; l < nf; ++l)
        modal = std::max(modal, std::abs(MA(6 + k, 6 + l) - (k == l ? 1.0 : 0.0)));
      for (unsigned int i = 0; i < 3; ++i)
        S1 = std::max(S1, std::abs(MA(i, 6 + k)));
    }
  test::check_close("attached: mass vs RigidBodyProperties", MA(0, 0), m_total, 1e-10);
  test::check_below("attached: rigid block vs RigidBodyProperties about A (relative)", rigid, 1e-9);
  test::check_below("attached: max |M_eta,eta - I|", modal, 1e-9);
  test::check_below("attached: -max |int rho Phi| / sqrt(m) (not a mean-axis frame)",
                    -S1 / std::sqrt(m_total),
                    -0.1);
  std::mt19937 gen_attached(11);
  inertia_against_fe("attached", hub_body, XA, clamped, attached.eigenvalues(), gen_attached);
  return test::failures == 0 ? 0 : 1;
}
