#include <deal.II/lac/lapack_full_matrix.h>

#include <flexmbd/base/checkpoint.h>
#include <flexmbd/base/input_error.h>
#include <flexmbd/multibody/ida_memory_checkpoint.h>
#include <flexmbd/multibody/multibody_bdf.h>
#include <flexmbd/multibody/multibody_checkpoint.h>
#include <flexmbd/multibody/rotation.h>
#include <flexmbd/time_integration/state_guard.h>

#include <cmath>
#include <sstream>

#include <ida/ida.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_linearsolver.h>
#include <sundials/sundials_matrix.h>

namespace flexmbd
{
  namespace
  {
    /** Where each part of y lies. */
    struct Layout
    {
      std::vector<unsigned int> q; ///< per body: R (3), p (4), eta (n)
      unsigned int              v = 0, lambda = 0, mu = 0, nu = 0, work = 0, size = 0;

      Layout(const MultibodySystem &s)
      {
        unsigned int o = 0;
        for (const auto &b : s.bodies())
          {
            q.push_back(o);
            o += 7 + b.n_modes();
          }
        v      = o;
        lambda = v + s.n_velocities();
        mu     = lambda + s.n_constraints();
        nu     = mu + s.n_constraints();
        work   = nu + s.bodies().size();
        size   = work + 2;
      }
    };

    std::array<double, 4>
    euler_parameters(const Vector<double> &y, const unsigned int o)
    {
      return {{y[o + 3], y[o + 4], y[o + 5], y[o + 6]}};
    }
  } // namespace

  /** The SUNDIALS objects and the DAE's residual and Jacobian. */
  struct MultibodyBDF::Ida
  {
    Ida(const MultibodySystem &system, const Parameters &p, MultibodyState &state, double end_time);
    ~Ida();

    /** F(t, y, y') of the GGL form; non-zero: recoverable (IDA cuts the step). */
    int
    residual(double t, const Vector<double> &Y, const Vector<double> &Yp, Vector<double> &F);
    /** The Jacobian dF/dy + alpha dF/dy' by differences, factorized; kept until IDA asks again. */
    int
    setup_jacobian(double t, const Vector<double> &Y, const Vector<double> &Yp, double alpha);
    void
    unpack(const Vector<double> &Y);
    /** The MultibodyState at time @p t from y, y'. */
    void
    to_state(const Vector<double> &Y, const Vector<double> &Yp, double t);
    /** IDA's step history, the kept Jacobian's point and the counters, under "bdf/". */
    void
    save_history(Checkpoint &c) const;
    void
    load_history(const Checkpoint &c);

    const MultibodySystem                &system;
    const Parameters                      p;
    MultibodyState                       &state;
    const Layout                          L;
    const std::vector<FloatingFrameBody> &bodies;
    const unsigned int                    n_v, n_c;
    const double                          end_time;
    SUNContext                            context = nullptr;
    void                                 *mem     = nullptr;
    N_Vector        yy = nullptr, yp = nullptr, id = nullptr, weights = nullptr;
    SUNLinearSolver solver = nullptr;
    SUNMatrix       matrix = nullptr; ///< IDA's handle on J (it does not look into it)
    dealii::LAPACKFullMatrix<double> J;
    unsigned int                     jacobians = 0;
    unsigned long                    outputs   = 0; ///< output intervals completed
    std::string                      ida_message;   ///< IDA's last error message
    /** Where the kept Jacobian was formed. */
    struct
    {
      double         t = 0.0, alpha = 0.0;
      Vector<double> Y, Yp;
    } jacobian_point;
    Checkpoint last_good; ///< IDA's history after the last successful increment
    // Scratch of the residual.
    MultibodySystem::Evaluation eval;
    std::vector<BodyPose>       q;
    Vector<double>              v, Bt_mu, Bt_lambda, Bv, Ma, a, Y, Yp, F, phi_t, c;
  };

  namespace
  {
    MultibodyBDF::Ida *
    of(void *data)
    {
      return static_cast<MultibodyBDF::Ida *>(data);
    }

    void
    copy(const N_Vector from, Vector<double> &to)
    {
      const double *x = N_VGetArrayPointer(from);
      std::copy(x, x + to.size(), to.begin());
    }

    void
    copy(const Vector<double> &from, N_Vector to)
    {
      std::copy(from.begin(), from.end(), N_VGetArrayPointer(to));
    }

    int
    ida_residual(realtype t, N_Vector yy, N_Vector yp, N_Vector rr, void *data)
    {
      auto &ida = *of(data);
      copy(yy, ida.Y);
      copy(yp, ida.Yp);
      const int status = ida.residual(t, ida.Y, ida.Yp, ida.F);
      copy(ida.F, rr);
      return status;
    }

    // IDA's linear solver interface: a "direct" solver on a matrix IDA does not look into;
    // the Jacobian routine forms and factorizes our own matrix, and IDA scales the solutions
    // for the change of alpha since then (modified Newton).
    SUNLinearSolver_Type
    solver_type(SUNLinearSolver)
    {
      return SUNLINEARSOLVER_DIRECT;
    }

    int
    solver_setup(SUNLinearSolver, SUNMatrix)
    {
      return 0; // factorized by ida_jacobian
    }

    SUNMatrix_ID
    matrix_id(SUNMatrix)
    {
      return SUNMATRIX_CUSTOM;
    }

    int
    matrix_zero(SUNMatrix)
    {
      return 0;
    }

    int
    ida_jacobian(realtype t,
                 realtype alpha,
                 N_Vector y,
                 N_Vector y_prime,
                 N_Vector,
                 SUNMatrix,
                 void *data,
                 N_Vector,
                 N_Vector,
                 N_Vector)
    {
      auto          &ida = *of(data);
      Vector<double> Y(ida.L.size), Yp(ida.L.size);
      copy(y, Y);
      copy(y_prime, Yp);
      return ida.setup_jacobian(t, Y, Yp, alpha);
    }

    int
    solver_solve(SUNLinearSolver S, SUNMatrix, N_Vector x, N_Vector b, realtype)
    {
      auto          &ida = *of(S->content);
      Vector<double> rhs(ida.L.size);
      copy(b, rhs);
      ida.J.solve(rhs);
      copy(rhs, x);
      return 0;
    }

    void
    note_error(int, const char *, const char *, char *message, void *data)
    {
      of(data)->ida_message = message; // reported with the SolverError, not printed by IDA
    }

    void
    check(const int flag, const char *call)
    {
      if (flag < 0)
        throw SolverError(std::string("Multibody BDF: ") + call + " failed (IDA flag " +
                          std::to_string(flag) + ")");
    }
  } // namespace

  MultibodyBDF::Ida::Ida(const MultibodySystem &system,
                         const Parameters      &p,
                         MultibodyState        &s,
                         const double           end_time)
      : system(system)
      , p(p)
      , state(s)
      , L(system)
      , bodies(system.bodies())
      , n_v(system.n_velocities())
      , n_c(system.n_constraints())
      , end_time(end_time)
      , q(s.q)
      , v(n_v)
      , Bt_mu(n_v)
      , Bt_lambda(n_v)
      , Bv(n_c)
      , Ma(n_v)
      , a(n_v)
      , Y(L.size)
      , Yp(L.size)
      , F(L.size)
  {
    Vector<double> &y = Y, &yp_ = Yp;
    y   = 0.0;
    yp_ = 0.0;
    // y0, y0' from the consistent state (the orientations as Euler parameters of A).
    for (unsigned int b = 0; b < bodies.size(); ++b)
      {
        const auto        &A = s.q[b].A;
        const unsigned int o = L.q[b];
        // Shepperd's method is not needed: the frames start near the identity, e0 > 0.
        const double e0    = 0.5 * std::sqrt(std::max(1.0 + A[0][0] + A[1][1] + A[2][2], 1e-300));
        const double ep[4] = {e0,
                              (A[2][1] - A[1][2]) / (4 * e0),
                              (A[0][2] - A[2][0]) / (4 * e0),
                              (A[1][0] - A[0][1]) / (4 * e0)};
        for (unsigned int i = 0; i < 3; ++i)
          y[o + i] = s.q[b].R[i];
        for (unsigned int i = 0; i < 4; ++i)
          y[o + 3 + i] = ep[i];
        for (unsigned int k = 0; k < bodies[b].n_modes(); ++k)
          y[o + 7 + k] = s.q[b].eta[k];
        const unsigned int ov = system.offset(b);
        const auto         G  = rotation::euler_parameter_G({{ep[0], ep[1], ep[2], ep[3]}});
        for (unsigned int i = 0; i < 3; ++i)
          yp_[o + i] = s.v[ov + i];
        for (unsigned int j = 0; j < 4; ++j)
          for (unsigned int i = 0; i < 3; ++i)
            yp_[o + 3 + j] += 0.5 * G[i][j] * s.v[ov + 3 + i];
        for (unsigned int k = 0; k < bodies[b].n_modes(); ++k)
          yp_[o + 7 + k] = s.v[ov + 6 + k];
      }
    for (unsigned int i = 0; i < n_v; ++i)
      {
        y[L.v + i]   = s.v[i];
        yp_[L.v + i] = s.a[i];
      }
    for (unsigned int j = 0; j < n_c; ++j)
      y[L.lambda + j] = s.lambda[j];
    y[L.work]     = s.external_work;
    y[L.work + 1] = s.damping_dissipation;
    yp_[L.work] =
        system.external_power(s.time, s.q, s.v) + system.driver_power(s.time, s.q, s.v, s.lambda);
    yp_[L.work + 1] = system.damping_power(s.v);

    check(SUNContext_Create(nullptr, &context), "SUNContext_Create");
    yy      = N_VNew_Serial(L.size, context);
    yp      = N_VNew_Serial(L.size, context);
    id      = N_VNew_Serial(L.size, context);
    weights = N_VNew_Serial(L.size, context);
    copy(y, yy);
    copy(yp_, yp);
    // Differential components: positions, velocities, the energy integrals; the
    // multipliers are algebraic, out of the error test.
    Vector<double> kind(L.size), tolerances(L.size);
    for (unsigned int i = 0; i < L.size; ++i)
      {
        kind[i]       = (i < L.lambda || i >= L.work) ? 1.0 : 0.0;
        tolerances[i] = p.absolute_tolerance;
      }
    for (unsigned int i = L.v; i < L.lambda; ++i)
      tolerances[i] = 1e3 * p.absolute_tolerance; // velocities: about a length per ms
    for (unsigned int i = L.lambda; i < L.work; ++i)
      tolerances[i] = 1e6; // multipliers: out of the error test, loose in Newton's
    copy(kind, id);
    copy(tolerances, weights);

    mem = IDACreate(context);
    if (mem == nullptr)
      throw SolverError("Multibody BDF: IDACreate failed");
    check(IDASetErrHandlerFn(mem, note_error, this), "IDASetErrHandlerFn");
    check(IDAInit(mem, ida_residual, s.time, yy, yp), "IDAInit");
    check(IDASetUserData(mem, this), "IDASetUserData");
    check(IDASVtolerances(mem, p.relative_tolerance, weights), "IDASVtolerances");
    check(IDASetId(mem, id), "IDASetId");
    check(IDASetSuppressAlg(mem, SUNTRUE), "IDASetSuppressAlg");
    check(IDASetMaxOrd(mem, p.maximum_order), "IDASetMaxOrd");
    check(IDASetInitStep(mem, p.initial_step), "IDASetInitStep");
    check(IDASetMaxNonlinIters(mem, 5), "IDASetMaxNonlinIters");
    check(IDASetMaxNumSteps(mem, 1000000), "IDASetMaxNumSteps");
    check(IDASetStopTime(mem, end_time), "IDASetStopTime");
    solver               = SUNLinSolNewEmpty(context);
    solver->content      = this;
    solver->ops->gettype = solver_type;
    solver->ops->setup   = solver_setup;
    solver->ops->solve   = solver_solve;
    matrix               = SUNMatNewEmpty(context);
    matrix->ops->getid   = matrix_id;
    matrix->ops->zero    = matrix_zero;
    check(IDASetLinearSolver(mem, solver, matrix), "IDASetLinearSolver");
    check(IDASetJacFn(mem, ida_jacobian), "IDASetJacFn");
  }

  MultibodyBDF::Ida::~Ida()
  {
    IDAFree(&mem);
    if (solver)
      {
        solver->content = nullptr;
        SUNLinSolFreeEmpty(solver);
      }
    if (matrix)
      SUNMatFreeEmpty(matrix);
    for (N_Vector x : {yy, yp, id, weights})
      if (x)
        N_VDestroy(x);
    SUNContext_Free(&context);
  }

  void
  MultibodyBDF::Ida::unpack(const Vector<double> &Y)
  {
    for (unsigned int b = 0; b < bodies.size(); ++b)
      {
        const unsigned int o = L.q[b];
        for (unsigned int i = 0; i < 3; ++i)
          q[b].R[i] = Y[o + i];
        q[b].A = rotation::from_euler_parameters(euler_parameters(Y, o));
        for (unsigned int k = 0; k < bodies[b].n_modes(); ++k)
          q[b].eta[k] = Y[o + 7 + k];
      }
    for (unsigned int i = 0; i < n_v; ++i)
      v[i] = Y[L.v + i];
  }

  int
  MultibodyBDF::Ida::residual(const double          t,
                              const Vector<double> &Y,
                              const Vector<double> &Yp,
                              Vector<double>       &F)
  {
    for (unsigned int i = 0; i < Y.size(); ++i)
      if (!std::isfinite(Y[i]) || !std::isfinite(Yp[i]))
        return 1; // recoverable: IDA cuts the step
    unpack(Y);
    Vector<double> mu(n_c), lambda(n_c);
    for (unsigned int j = 0; j < n_c; ++j)
      {
        mu[j]     = Y[L.mu + j];
        lambda[j] = Y[L.lambda + j];
      }
    system.evaluate(t, q, v, eval, &lambda);
    eval.B.Tvmult(Bt_mu, mu);
    eval.B.Tvmult(Bt_lambda, lambda);
    for (unsigned int b = 0; b < bodies.size(); ++b)
      {
        const unsigned int o = L.q[b], ov = system.offset(b);
        const auto         e = euler_parameters(Y, o);
        const auto         G = rotation::euler_parameter_G(e);
        for (unsigned int i = 0; i < 3; ++i)
          F[o + i] = Yp[o + i] - v[ov + i] - Bt_mu[ov + i];
        // p' = G^T omega / 2 + 2 G^T (B_pi^T mu) + 2 p nu: Phi_p = B_pi dpi/dp = 2 B_pi G.
        for (unsigned int j = 0; j < 4; ++j)
          {
            double r = Yp[o + 3 + j] - 2.0 * e[j] * Y[L.nu + b];
            for (unsigned int i = 0; i < 3; ++i)
              r -= G[i][j] * (0.5 * v[ov + 3 + i] + 2.0 * Bt_mu[ov + 3 + i]);
            F[o + 3 + j] = r;
          }
        for (unsigned int k = 0; k < bodies[b].n_modes(); ++k)
          F[o + 7 + k] = Yp[o + 7 + k] - v[ov + 6 + k] - Bt_mu[ov + 6 + k];
        F[L.nu + b] = e[0] * e[0] + e[1] * e[1] + e[2] * e[2] + e[3] * e[3] - 1.0;
      }
    for (unsigned int i = 0; i < n_v; ++i)
      a[i] = Yp[L.v + i];
    eval.M.vmult(Ma, a);
    for (unsigned int i = 0; i < n_v; ++i)
      F[L.v + i] = Ma[i] - eval.Q[i] + Bt_lambda[i];
    eval.B.vmult(Bv, v);
    system.rheonomic_terms(t, q, v, phi_t, c);
    for (unsigned int j = 0; j < n_c; ++j)
      {
        F[L.lambda + j] = Bv[j] + phi_t[j];
        F[L.mu + j]     = eval.phi[j];
      }
    F[L.work] = Yp[L.work] - system.external_power(t, q, v) - system.driver_power(t, q, v, lambda);
    F[L.work + 1] = Yp[L.work + 1] - system.damping_power(v);
    return 0;
  }

  int
  MultibodyBDF::Ida::setup_jacobian(const double          t,
                                    const Vector<double> &Y,
                                    const Vector<double> &Yp,
                                    const double          alpha)
  {
    Vector<double> F0(L.size), F1(L.size), Y1(Y), Yp1(Yp);
    if (residual(t, Y, Yp, F0) != 0)
      return 1;
    int status = 0;
    J.reinit(L.size, L.size);
    for (unsigned int j = 0; j < L.size; ++j)
      {
        const double eps = 1e-8 * std::max(1.0, std::abs(Y[j]));
        Y1[j] += eps;
        Yp1[j] += alpha * eps;
        status = std::max(status, residual(t, Y1, Yp1, F1));
        Y1[j]  = Y[j];
        Yp1[j] = Yp[j];
        for (unsigned int i = 0; i < L.size; ++i)
          J(i, j) = (F1[i] - F0[i]) / eps;
      }
    if (status != 0)
      return 1;
    try
      {
        J.compute_lu_factorization();
      }
    catch (const dealii::ExceptionBase &)
      {
        return 1; // singular: recoverable, IDA cuts the step (and fails if it keeps on)
      }
    ++jacobians;
    jacobian_point = {t, alpha, Y, Yp};
    return 0;
  }

  void
  MultibodyBDF::Ida::to_state(const Vector<double> &Y, const Vector<double> &Yp, const double t)
  {
    unpack(Y);
    state.time = t;
    state.q    = q;
    state.v    = v;
    for (unsigned int i = 0; i < n_v; ++i)
      state.a[i] = Yp[L.v + i];
    for (unsigned int j = 0; j < n_c; ++j)
      state.lambda[j] = Y[L.lambda + j];
    state.external_work       = Y[L.work];
    state.damping_dissipation = Y[L.work + 1];
  }

  void
  MultibodyBDF::Ida::save_history(Checkpoint &c) const
  {
    ida_memory_checkpoint::save(mem, L.size, c);
    c.put("bdf/jacobian/point", std::vector<double>{jacobian_point.t, jacobian_point.alpha});
    c.put("bdf/jacobian/Y", jacobian_point.Y);
    c.put("bdf/jacobian/Yp", jacobian_point.Yp);
    c.put("bdf/counters", std::vector<double>{double(jacobians), double(outputs)});
  }

  void
  MultibodyBDF::Ida::load_history(const Checkpoint &c)
  {
    ida_memory_checkpoint::load(c, L.size, mem);
    // The kept Jacobian, formed again where it was: the same factors, bit for bit.
    const auto    &point = c.get("bdf/jacobian/point");
    Vector<double> Yj, Ypj;
    c.get("bdf/jacobian/Y", Yj);
    c.get("bdf/jacobian/Yp", Ypj);
    if (Yj.size() == L.size && setup_jacobian(point.at(0), Yj, Ypj, point.at(1)) != 0)
      throw SolverError("Multibody BDF: the Jacobian of the checkpoint cannot be formed again");
    const auto &k = c.get("bdf/counters");
    jacobians     = static_cast<unsigned int>(k.at(0));
    outputs       = static_cast<unsigned long>(k.at(1));
  }

  MultibodyBDF::MultibodyBDF(const MultibodySystem &system,
                             const Parameters      &parameters,
                             MultibodyState        &state,
                             const double           end_time)
      : ida(std::make_unique<Ida>(system, parameters, state, end_time))
  {
  }

  MultibodyBDF::~MultibodyBDF() = default;

  StepReport
  MultibodyBDF::step(const double dt, const double)
  {
    Ida       &d = *ida;
    StepReport report;
    // The output times are multiples of the output interval: no drift over a long run.
    double tout = std::min(d.end_time, (d.outputs + 1) * d.p.output_interval);
    if (std::abs(d.state.time + dt - tout) > 1e-9 * d.p.output_interval)
      tout = d.state.time + dt;
    realtype  reached = d.state.time;
    const int flag    = IDASolve(d.mem, tout, &reached, d.yy, d.yp, IDA_NORMAL);
    if (flag < 0)
      {
        std::ostringstream why;
        why << "Multibody BDF: IDA failed on the way to t = " << tout << " s (" << d.ida_message
            << "); check the model, or loosen the BDF's relative error tolerance";
        report.success = false;
        report.failure = why.str();
        report.kind    = SolverFailure::error_tolerance;
        return report; // no increment of ours can help: IDA has cut its steps already
      }
    Vector<double> Y(d.L.size), Yp(d.L.size);
    copy(d.yy, Y);
    copy(d.yp, Yp);
    poison_for_test(tout, Y);
    const std::string non_finite = non_finite_state({{"BDF state", &Y}, {"BDF rate", &Yp}});
    if (!non_finite.empty())
      {
        report.success = false;
        report.fatal   = true;
        report.failure = non_finite + " at t = " + std::to_string(tout) + " s";
        return report;
      }
    d.to_state(Y, Yp, tout);
    ++d.outputs;
    d.last_good = Checkpoint();
    d.save_history(d.last_good);
    return report;
  }

  void
  MultibodyBDF::save(Checkpoint &c) const
  {
    multibody_checkpoint::save(c, "state/", ida->state);
    if (ida->outputs == 0)
      return; // nothing integrated yet: a restart starts IDA afresh
    c.merge(ida->last_good);
  }

  void
  MultibodyBDF::load(const Checkpoint &c)
  {
    Ida &d = *ida;
    multibody_checkpoint::load(c, "state/", d.state);
    if (!c.has("bdf/counters"))
      return;
    // One step from the initial state completes IDA's own set-up (its nonlinear and linear
    // solver interfaces); then its whole memory is overwritten with the checkpoint's.
    realtype reached;
    check(IDASolve(d.mem, d.end_time, &reached, d.yy, d.yp, IDA_ONE_STEP), "IDASolve");
    d.load_history(c);
    d.last_good = Checkpoint();
    d.save_history(d.last_good);
  }

  unsigned long
  MultibodyBDF::n_steps() const
  {
    long int steps = 0;
    IDAGetNumSteps(ida->mem, &steps);
    return static_cast<unsigned long>(steps);
  }

  unsigned int
  MultibodyBDF::n_jacobians() const
  {
    return ida->jacobians;
  }
} // namespace flexmbd
