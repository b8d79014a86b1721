#include <deal.II/base/multithread_info.h>
#include <deal.II/base/thread_management.h>
#include <deal.II/lac/affine_constraints.h>
#include <deal.II/matrix_free/fe_evaluation.h>

#include <flexmbd/base/communication_clock.h>
#include <flexmbd/base/input_error.h>
#include <flexmbd/body/internal_force_operator.h>
#include <flexmbd/materials/st_venant_kirchhoff.h>

#include <algorithm>
#include <atomic>
#include <functional>
#include <limits>
#include <mutex>
#include <string>

namespace flexmbd
{
  using namespace dealii;

  namespace
  {
    /** S = lambda tr(E) I + 2 mu E and W from H = Grad u, E = (H + H^T + H^T H)/2, free of
     *  cancellation at small strain. */
    template <typename Number, typename Parameters>
    std::pair<Tensor<2, 3, Number>, Number>
    svk_stress(const Tensor<2, 3, Number> &H, const Parameters &m)
    {
      Tensor<2, 3, Number> E;
      for (unsigned int i = 0; i < 3; ++i)
        for (unsigned int j = 0; j < 3; ++j)
          {
            Number hh = H[0][i] * H[0][j] + H[1][i] * H[1][j] + H[2][i] * H[2][j];
            E[i][j]   = 0.5 * (H[i][j] + H[j][i] + hh);
          }
      const Number         tr = E[0][0] + E[1][1] + E[2][2];
      Tensor<2, 3, Number> S  = (2.0 * m.mu) * E;
      for (unsigned int d = 0; d < 3; ++d)
        S[d][d] += m.lambda * tr;
      const Number W = 0.5 * m.lambda * tr * tr + m.mu * scalar_product(E, E);
      return {S, W};
    }

    /** The rates of the viscous stresses at a quadrature point: beta_R (s), the bulk
     *  viscosity's b1 and b2, and which are on. */
    struct PointRates
    {
      double             beta_R, b1, b2;
      bool               with_damping, with_bulk;
      std::atomic<bool> *inverted; ///< set when an element inverts (det F <= 0)
    };

    /** The stresses of one quadrature point that the sweep submits: the elastic P, the
     *  damping P_d and the bulk viscosity's P_b. */
    template <typename Gradient>
    struct PointStresses
    {
      Gradient P, P_d, P_b;
    };

    /**
     * St. Venant-Kirchhoff in TL at one quadrature point, all lanes at once (theory Eqs. 8,
     * 15, 26): the stresses @p out; @p energy += W JxW over the active lanes.
     */
    template <typename Gradient, typename VA, typename Parameters>
    inline void
    svk_point_stresses(const Gradient          &grad_u,
                       const Gradient          &grad_v,
                       const VA                &JxW,
                       const Parameters        &m,
                       const unsigned int       lanes,
                       const PointRates        &rates,
                       PointStresses<Gradient> &out,
                       double                  &energy)
    {
      Gradient    &P = out.P, &P_d = out.P_d, &P_b = out.P_b;
      const double beta_R = rates.beta_R, b2 = rates.b2;
      Gradient     F = grad_u;
      for (unsigned int d = 0; d < 3; ++d)
        F[d][d] += 1.0;
      const auto S = svk_stress(grad_u, m);
      P            = F * Tensor<2, 3, VA>(S.first);
      const VA W   = S.second * JxW;
      for (unsigned int lane = 0; lane < lanes; ++lane)
        energy += W[lane];
      if (rates.with_damping)
        {
          // S_v = beta_R C : sym(F^T grad v) (theory Eq. 15).
          const Tensor<2, 3, VA> E_dot_full = transpose(F) * grad_v;
          Tensor<2, 3, VA>       E_dot;
          for (unsigned int i = 0; i < 3; ++i)
            for (unsigned int j = 0; j < 3; ++j)
              E_dot[i][j] = 0.5 * (E_dot_full[i][j] + E_dot_full[j][i]);
          VA               tr  = E_dot[0][0] + E_dot[1][1] + E_dot[2][2];
          Tensor<2, 3, VA> S_v = (2.0 * beta_R) * m.mu * E_dot;
          for (unsigned int d = 0; d < 3; ++d)
            S_v[d][d] += beta_R * m.lambda * tr;
          P_d = F * S_v;
        }
      if (rates.with_bulk)
        {
          const VA J = determinant(F);
          for (unsigned int lane = 0; lane < lanes; ++lane)
            if (!(J[lane] > 0.0))
              *rates.inverted = true;
          // cof F = J F^-T: P_bv = q cof F, rate = cof F : F_dot / J.
          const Tensor<2, 3, VA> cof  = cofactor(F);
          const VA               rate = scalar_product(cof, grad_v) / J;
          const VA               q_bv =
              m.density * m.length * rate *
              (rates.b1 * m.wave_speed - (b2 * b2) * m.length * std::min(VA(0.0), rate));
          P_b = q_bv * cof;
        }
    }

    /**
     * Any material through its kinematics kernel at one quadrature point, lane by lane: the
     * stresses @p out (the bulk viscosity's from the volumetric strain rate, theory Eq. 26);
     * @p energy += W JxW. A lane whose element inverted is flagged and left out.
     */
    template <typename Gradient, typename VA, typename Parameters>
    inline void
    material_point_stresses(const Gradient                      &grad_u,
                            const Gradient                      &grad_v,
                            const VA                            &JxW,
                            const std::vector<const Material *> &materials,
                            const Parameters                    &parameters,
                            const unsigned int                   lanes,
                            const bool                           need_v,
                            const bool                           linear,
                            const KinematicsKernel              &kernel,
                            const PointRates                    &rates,
                            PointStresses<Gradient>             &out,
                            double                              &energy)
    {
      Gradient    &P = out.P, &P_d = out.P_d, &P_b = out.P_b;
      const double b2 = rates.b2;
      for (unsigned int lane = 0; lane < lanes; ++lane)
        {
          Tensor<2, 3> H, H_dot;
          for (unsigned int i = 0; i < 3; ++i)
            for (unsigned int j = 0; j < 3; ++j)
              {
                H[i][j]     = grad_u[i][j][lane];
                H_dot[i][j] = need_v ? grad_v[i][j][lane] : 0.0;
              }
          if (materials[lane] == nullptr) // a cell of a body the sweep leaves out
            {
              for (unsigned int i = 0; i < 3; ++i)
                for (unsigned int j = 0; j < 3; ++j)
                  P[i][j][lane] = P_d[i][j][lane] = P_b[i][j][lane] = 0.0;
              continue;
            }
          const Material      &mat = *materials[lane];
          const KernelResponse r   = kernel.evaluate(mat, H, H_dot, rates.beta_R, false);
          energy += r.energy_density * JxW[lane];
          Tensor<2, 3> P_bulk;
          if (rates.with_bulk)
            {
              // q from the volumetric strain rate tr(F_dot F^-1) (theory Eq. 26).
              const Tensor<2, 3> F = linear ? Tensor<2, 3>(unit_symmetric_tensor<3>())
                                            : Tensor<2, 3>(unit_symmetric_tensor<3>()) + H;
              const double       J = determinant(F);
              if (!(J > 0.0))
                {
                  *rates.inverted = true;
                  continue;
                }
              const Tensor<2, 3> F_inv_T = transpose(invert(F));
              const double       rate    = scalar_product(F_inv_T, H_dot);
              const double       L_e     = parameters.length[lane];
              const double       q_bv =
                  mat.density() * L_e * rate *
                  (rates.b1 * mat.dilatational_wave_speed() - b2 * b2 * L_e * std::min(0.0, rate));
              P_bulk = (J * q_bv) * F_inv_T;
            }
          for (unsigned int i = 0; i < 3; ++i)
            for (unsigned int j = 0; j < 3; ++j)
              {
                P[i][j][lane]   = r.stress[i][j];
                P_d[i][j][lane] = r.viscous_stress[i][j];
                P_b[i][j][lane] = P_bulk[i][j];
              }
        }
    }
  } // namespace

  InternalForceOperator::InternalForceOperator(
      const Mapping<3>                                     &mapping,
      const DoFHandler<3>                                  &dofs,
      const unsigned int                                    degree,
      const Formulation                                     formulation,
      const std::map<types::material_id, const Material *> &materials,
      const double                                          stiffness_damping,
      const BulkViscosity                                   bulk_viscosity,
      const ForceKernelPath                                 kernel_path)
      : degree(degree)
      // The reference-configuration kernel: TL for TL and UL (same forces), linear for linear.
      , kernel(KinematicsKernel::create(formulation == Formulation::geometrically_linear
                                            ? Formulation::geometrically_linear
                                            : Formulation::total_lagrangian))
      , beta_R(stiffness_damping)
      , bulk(bulk_viscosity)
  {
    AffineConstraints<double> no_constraints;
    no_constraints.close();
    typename MatrixFree<3, double>::AdditionalData data;
    data.tasks_parallel_scheme = MatrixFree<3, double>::AdditionalData::none; // see apply()
    data.mapping_update_flags  = update_gradients | update_JxW_values;
    matrix_free.reinit(mapping, dofs, no_constraints, QGauss<1>(degree + 1), data);
    for (FieldVector *w :
         {&sweep.u, &sweep.v, &sweep.elastic, &sweep.damping, &sweep.bulk_viscosity})
      matrix_free.initialize_dof_vector(*w);

    const unsigned int n_batches = matrix_free.n_cell_batches();
    // One range of cells per thread, at least 8 batches each.
    const unsigned int n_threads =
        std::max(1u, std::min(MultithreadInfo::n_threads(), n_batches / 8));
    thread_forces.resize(n_threads - 1);
    batch_material.resize(n_batches);
    batch_parameters.resize(n_batches);
    linear_kinematics       = formulation == Formulation::geometrically_linear;
    all_st_venant_kirchhoff = !linear_kinematics;
    for (unsigned int b = 0; b < n_batches; ++b)
      for (unsigned int lane = 0; lane < matrix_free.n_active_entries_per_cell_batch(b); ++lane)
        {
          // A body without a material here is left out: its lanes have none (zero stress).
          const auto      cell  = matrix_free.get_cell_iterator(b, lane);
          const auto      found = materials.find(cell->material_id());
          const Material *mat   = found == materials.end() ? nullptr : found->second;
          batch_material[b].push_back(mat);
          if (mat != nullptr && dynamic_cast<const StVenantKirchhoff *>(mat) == nullptr)
            all_st_venant_kirchhoff = false;
          auto &p            = batch_parameters[b];
          p.lambda[lane]     = mat ? mat->lambda() : 0.0;
          p.mu[lane]         = mat ? mat->mu() : 0.0;
          p.density[lane]    = mat ? mat->density() : 0.0;
          p.wave_speed[lane] = mat ? mat->dilatational_wave_speed() : 0.0;
          double shortest    = std::numeric_limits<double>::max();
          for (unsigned int l = 0; l < cell->n_lines(); ++l)
            shortest = std::min(shortest, cell->line(l)->diameter());
          p.length[lane] = shortest / degree;
        }

    path = resolve_force_kernel(kernel_path);
    if (path != ForceKernelPath::scalar &&
        (linear_kinematics || !VectorizedForceKernel::takes(materials) || degree > 2))
      path = ForceKernelPath::scalar;
    if (path != ForceKernelPath::scalar)
      vectorized = std::make_unique<VectorizedForceKernel>(
          mapping, dofs, degree, materials, *sweep.u.get_partitioner(), path, beta_R, bulk.linear);
  }

  double
  InternalForceOperator::apply(const FieldVector &u,
                               const FieldVector &v,
                               FieldVector       &elastic,
                               FieldVector       &damping,
                               FieldVector       &bulk_viscosity) const
  {
    const double energy = vectorized    ? apply_vectorized(u, v, bulk.quadratic)
                          : degree == 1 ? apply_degree<1>(u, v, bulk.quadratic)
                                        : apply_degree<2>(u, v, bulk.quadratic);
    copy_out(sweep.elastic, elastic);
    copy_out(sweep.damping, damping);
    copy_out(sweep.bulk_viscosity, bulk_viscosity);
    return energy;
  }

  void
  InternalForceOperator::copy_out(const FieldVector &from, FieldVector &to) const
  {
    if (to.locally_owned_size() != from.locally_owned_size() || to.size() != from.size())
      to.reinit(from.get_partitioner());
    std::copy(from.begin(), from.begin() + from.locally_owned_size(), to.begin());
  }

  void
  InternalForceOperator::apply_linear_damping(const FieldVector &u,
                                              const FieldVector &v,
                                              FieldVector       &out) const
  {
    if (vectorized)
      apply_vectorized(u, v, 0.0);
    else if (degree == 1)
      apply_degree<1>(u, v, 0.0);
    else
      apply_degree<2>(u, v, 0.0);
    sweep.damping += sweep.bulk_viscosity;
    copy_out(sweep.damping, out);
  }

  void
  InternalForceOperator::load_sweep_state(const FieldVector &u_in, const FieldVector &v_in) const
  {
    // The sweep reads and writes vectors of MatrixFree's own layout (its ghosts are the DoFs
    // of the owned cells): the caller's owned values are copied in, the ghosts exchanged.
    // Plain copies and fills: deal.II's threaded vector operations cost more in task
    // overhead than they save on a few thousand entries per step.
    FieldVector       &u = sweep.u, &v = sweep.v;
    const unsigned int n = u.locally_owned_size();
    std::copy(u_in.begin(), u_in.begin() + n, u.begin());
    if (v_in.size() == u_in.size())
      std::copy(v_in.begin(), v_in.begin() + n, v.begin());
    else
      std::fill(v.begin(), v.begin() + n, 0.0);
    {
      CommunicationClock::Scope exchange;
      u.update_ghost_values();
      v.update_ghost_values();
    }
    zero_with_ghosts(sweep.elastic);
    zero_with_ghosts(sweep.damping);
    zero_with_ghosts(sweep.bulk_viscosity);
  }

  void
  InternalForceOperator::zero_with_ghosts(FieldVector &f) const
  {
    const unsigned int n = f.locally_owned_size() + f.get_partitioner()->n_ghost_indices();
    std::fill(f.begin(), f.begin() + n, 0.0);
  }

  double
  InternalForceOperator::finish_sweep(const std::vector<double> &batch_energy,
                                      const bool                 inverted) const
  {
    FieldVector &elastic = sweep.elastic, &damping = sweep.damping,
                &bulk_viscosity = sweep.bulk_viscosity;
    // Owned and ghost entries: the threads' parts are summed over both before the ghosts'
    // contributions go to their owners.
    const unsigned int n =
        sweep.u.locally_owned_size() + sweep.u.get_partitioner()->n_ghost_indices();
    for (const ThreadForces &f : thread_forces)
      for (unsigned int i = 0; i < n; ++i)
        {
          // Plain loops: threaded vector operations cost more than they save at this size.
          elastic.local_element(i) += f.elastic.local_element(i);
          damping.local_element(i) += f.damping.local_element(i);
          bulk_viscosity.local_element(i) += f.bulk_viscosity.local_element(i);
        }
    double strain_energy = 0.0;
    for (const double e : batch_energy)
      strain_energy += e;
    CommunicationClock::Scope exchange;
    for (FieldVector *f : {&elastic, &damping, &bulk_viscosity})
      f->compress(VectorOperation::add);
    sweep.u.zero_out_ghost_values();
    sweep.v.zero_out_ghost_values();
    // One reduction for both: the energy, and whether an element inverted on any rank (so
    // that every rank stops alike).
    double reduced[2] = {strain_energy, inverted ? 1.0 : 0.0};
    Utilities::MPI::sum(ArrayView<const double>(reduced, 2),
                        sweep.u.get_mpi_communicator(),
                        ArrayView<double>(reduced, 2));
    if (reduced[1] > 0.0)
      throw SolverError("explicit sweep: an element inverted (det F <= 0)");
    return reduced[0];
  }

  void
  InternalForceOperator::in_parts(const unsigned int n_items, const PartWork &work) const
  {
    // Each thread sweeps a contiguous range of cells into its own force vectors, which are
    // summed afterwards. (MatrixFree's own task parallelism is off in Debian's deal.II 9.4,
    // built with oneTBB; private vectors need no coloring and cost one sum per step.)
    const unsigned int       n_parts = thread_forces.size() + 1;
    Threads::TaskGroup<void> tasks;
    for (unsigned int k = 1; k < n_parts; ++k)
      {
        ThreadForces &f = thread_forces[k - 1];
        for (FieldVector *w : {&f.elastic, &f.damping, &f.bulk_viscosity})
          {
            if (w->size() != sweep.u.size())
              matrix_free.initialize_dof_vector(*w);
            zero_with_ghosts(*w);
          }
        tasks += Threads::new_task([&, k]() {
          work({k * n_items / n_parts, (k + 1) * n_items / n_parts},
               f.elastic,
               f.damping,
               f.bulk_viscosity);
        });
      }
    work({0, n_items / n_parts}, sweep.elastic, sweep.damping, sweep.bulk_viscosity);
    tasks.join_all();
  }

  double
  InternalForceOperator::apply_vectorized(const FieldVector &u_in,
                                          const FieldVector &v_in,
                                          const double       b2) const
  {
    load_sweep_state(u_in, v_in);
    std::vector<double> batch_energy(vectorized->n_batches(), 0.0);
    std::atomic<bool>   inverted{false};
    in_parts(vectorized->n_batches(),
             [&](const std::pair<unsigned int, unsigned int> &range,
                 FieldVector                                 &elastic,
                 FieldVector                                 &damping,
                 FieldVector                                 &bulk_viscosity) {
               ForceSweepOutput out{sweep.u.begin(),
                                    sweep.v.begin(),
                                    elastic.begin(),
                                    damping.begin(),
                                    bulk_viscosity.begin(),
                                    batch_energy.data(),
                                    false};
               vectorized->sweep(range.first, range.second, b2, out);
               if (out.inverted)
                 inverted = true;
             });
    return finish_sweep(batch_energy, inverted);
  }

  template <int fe_degree>
  double
  InternalForceOperator::apply_degree(const FieldVector &u_in,
                                      const FieldVector &v_in,
                                      const double       b2) const
  {
    using VA       = VectorizedArray<double>;
    using Gradient = Tensor<2, 3, VA>;
    using Eval     = FEEvaluation<3, fe_degree, fe_degree + 1, 3, double>;
    load_sweep_state(u_in, v_in);
    const FieldVector &u = sweep.u, &v = sweep.v;
    const bool         with_damping = beta_R != 0.0;
    const bool         with_bulk    = bulk.linear != 0.0 || b2 != 0.0;

    std::vector<double> batch_energy(matrix_free.n_cell_batches(), 0.0);
    std::atomic<bool>   inverted{false};
    const PointRates    rates{beta_R, bulk.linear, b2, with_damping, with_bulk, &inverted};

    const auto worker = [&](const std::pair<unsigned int, unsigned int> &range,
                            FieldVector                                 &f_elastic,
                            FieldVector                                 &damping,
                            FieldVector                                 &bulk_viscosity) {
      const MatrixFree<3, double> &data = matrix_free;
      Eval                         phi_u(data), phi_v(data), phi_d(data), phi_b(data);
      for (unsigned int batch = range.first; batch < range.second; ++batch)
        {
          phi_u.reinit(batch);
          phi_u.read_dof_values(u);
          phi_u.evaluate(EvaluationFlags::gradients);
          const bool need_v = with_damping || with_bulk;
          if (need_v)
            {
              phi_v.reinit(batch);
              phi_v.read_dof_values(v);
              phi_v.evaluate(EvaluationFlags::gradients);
            }
          if (with_damping)
            phi_d.reinit(batch);
          if (with_bulk)
            phi_b.reinit(batch);
          const unsigned int lanes  = data.n_active_entries_per_cell_batch(batch);
          double             energy = 0.0;
          for (const unsigned int q : phi_u.quadrature_point_indices())
            {
              const Gradient          grad_u = phi_u.get_gradient(q);
              const Gradient          grad_v = need_v ? phi_v.get_gradient(q) : Gradient();
              const VA                JxW    = phi_u.JxW(q);
              PointStresses<Gradient> stresses;
              if (all_st_venant_kirchhoff)
                svk_point_stresses(
                    grad_u, grad_v, JxW, batch_parameters[batch], lanes, rates, stresses, energy);
              else
                material_point_stresses(grad_u,
                                        grad_v,
                                        JxW,
                                        batch_material[batch],
                                        batch_parameters[batch],
                                        lanes,
                                        need_v,
                                        linear_kinematics,
                                        *kernel,
                                        rates,
                                        stresses,
                                        energy);
              phi_u.submit_gradient(stresses.P, q);
              if (with_damping)
                phi_d.submit_gradient(stresses.P_d, q);
              if (with_bulk)
                phi_b.submit_gradient(stresses.P_b, q);
            }
          batch_energy[batch] = energy;
          phi_u.integrate(EvaluationFlags::gradients);
          phi_u.distribute_local_to_global(f_elastic);
          if (with_damping)
            {
              phi_d.integrate(EvaluationFlags::gradients);
              phi_d.distribute_local_to_global(damping);
            }
          if (with_bulk)
            {
              phi_b.integrate(EvaluationFlags::gradients);
              phi_b.distribute_local_to_global(bulk_viscosity);
            }
        }
    };
    in_parts(matrix_free.n_cell_batches(), worker);
    return finish_sweep(batch_energy, inverted);
  }

} // namespace flexmbd
