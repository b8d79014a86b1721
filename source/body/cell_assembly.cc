#include <deal.II/base/work_stream.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/fe/mapping_q_eulerian.h>
#include <deal.II/lac/full_matrix.h>

#include <flexmbd/base/communication_clock.h>
#include <flexmbd/base/input_error.h>
#include <flexmbd/base/root_process.h>
#include <flexmbd/body/cell_assembly.h>
#include <flexmbd/body/owned_cells.h>

#include <algorithm>
#include <memory>
#include <mutex>
#include <string>

namespace flexmbd
{
  using namespace dealii;

  namespace
  {
    /** One thread's scratch of the cell loop. */
    struct Scratch
    {
      Scratch(const Mapping<3> &m, const FiniteElement<3> &fe, const Quadrature<3> &q)
          : fe_values(m, fe, q, update_gradients | update_JxW_values)
          , local_u(fe.n_dofs_per_cell())
          , local_v(fe.n_dofs_per_cell())
          , grad(fe.n_dofs_per_cell())
          , node_grad(fe.n_dofs_per_cell() / 3)
          , stress_grad(fe.n_dofs_per_cell() / 3)
          , h(fe.n_dofs_per_cell() / 3 * 27)
          , node_matrix(fe.n_dofs_per_cell() / 3 * fe.n_dofs_per_cell() / 3 * 9)
      {
      }
      Scratch(const Scratch &other)
          : Scratch(other.fe_values.get_mapping(),
                    other.fe_values.get_fe(),
                    other.fe_values.get_quadrature())
      {
      }
      FEValues<3>               fe_values;
      Vector<double>            local_u, local_v;
      std::vector<Tensor<1, 3>> grad;
      std::vector<Tensor<1, 3>> node_grad, stress_grad; ///< g_a and S g_a, per node
      std::vector<double>       h;                      ///< g_a . A^{ce}, per node
      std::vector<double>       node_matrix;            ///< K_ab[c][e], b >= a
    };

    /** One cell's contribution, added to the global objects by the copier. */
    struct Copy
    {
      std::vector<types::global_dof_index> indices;
      Vector<double>                       internal, damping;
      FullMatrix<double>                   matrix;
      double                               energy = 0.0;
    };

    /** What every cell of one assembly shares. */
    struct CellLoop
    {
      const FieldVector                                    &u, &v;
      const std::map<types::material_id, const Material *> &materials;
      const KinematicsKernel                               &kernel;
      const std::vector<unsigned int>                      &component, &node_of, &node_dof;
      unsigned int                                          n_local, n_q, n_nodes;
      double                                                beta_R, c_material, c_geometric;
      bool                                                  with_matrix;
    };

    /**
     * The tangent of one quadrature point, node by node (theory Eq. 11): with
     * B_(a,c) = sym(F_c x g_a), F_c the c-th row of the strain map,
     *   K_(a,c)(b,e) = c_mat g_a . A^ce g_b + c_geo delta_ce g_a . S g_b,
     *   A^ce_JL = F_cI C_IJKL F_eK,
     * which is the DoF-by-DoF B_i : C : B_j at a third of the operations.
     */
    inline void
    add_node_tangent(const CellLoop &loop, const KernelResponse &r, const double JxW, Scratch &s)
    {
      double C[3][3][3][3], CF[3][3][3][3], A[3][3][3][3];
      for (unsigned int I = 0; I < 3; ++I)
        for (unsigned int J = 0; J < 3; ++J)
          for (unsigned int K = 0; K < 3; ++K)
            for (unsigned int L = 0; L < 3; ++L)
              C[I][J][K][L] = r.tangent[I][J][K][L];
      const Tensor<2, 3> &F = r.strain_map;
      for (unsigned int c = 0; c < 3; ++c)
        for (unsigned int J = 0; J < 3; ++J)
          for (unsigned int K = 0; K < 3; ++K)
            for (unsigned int L = 0; L < 3; ++L)
              CF[c][J][K][L] =
                  F[c][0] * C[0][J][K][L] + F[c][1] * C[1][J][K][L] + F[c][2] * C[2][J][K][L];
      for (unsigned int c = 0; c < 3; ++c)
        for (unsigned int e = 0; e < 3; ++e)
          for (unsigned int J = 0; J < 3; ++J)
            for (unsigned int L = 0; L < 3; ++L)
              A[c][e][J][L] =
                  CF[c][J][0][L] * F[e][0] + CF[c][J][1][L] * F[e][1] + CF[c][J][2][L] * F[e][2];
      const double       w_material = loop.c_material * JxW, w_geometric = loop.c_geometric * JxW;
      const unsigned int n_nodes = loop.n_nodes;
      for (unsigned int a = 0; a < n_nodes; ++a)
        {
          const Tensor<1, 3> &g = s.node_grad[a];
          double             *h = &s.h[27 * a];
          for (unsigned int c = 0; c < 3; ++c)
            for (unsigned int e = 0; e < 3; ++e)
              for (unsigned int L = 0; L < 3; ++L)
                h[9 * c + 3 * e + L] = w_material * (g[0] * A[c][e][0][L] + g[1] * A[c][e][1][L] +
                                                     g[2] * A[c][e][2][L]);
          s.stress_grad[a] = w_geometric * (r.geometric_stress * g);
        }
      for (unsigned int a = 0; a < n_nodes; ++a)
        {
          const double       *h  = &s.h[27 * a];
          const Tensor<1, 3> &sg = s.stress_grad[a];
          for (unsigned int b = a; b < n_nodes; ++b)
            {
              const Tensor<1, 3> &g   = s.node_grad[b];
              double             *k   = &s.node_matrix[(a * n_nodes + b) * 9];
              const double        geo = sg[0] * g[0] + sg[1] * g[1] + sg[2] * g[2];
              for (unsigned int ce = 0; ce < 9; ++ce)
                k[ce] += h[3 * ce] * g[0] + h[3 * ce + 1] * g[1] + h[3 * ce + 2] * g[2];
              k[0] += geo;
              k[4] += geo;
              k[8] += geo;
            }
        }
    }

    /** The cell matrix from the upper node blocks K_ab, b >= a (symmetric). */
    inline void
    scatter_node_matrix(const CellLoop &loop, const Scratch &s, FullMatrix<double> &matrix)
    {
      const unsigned int n_nodes = loop.n_nodes;
      for (unsigned int a = 0; a < n_nodes; ++a)
        for (unsigned int b = a; b < n_nodes; ++b)
          {
            const double *k = &s.node_matrix[(a * n_nodes + b) * 9];
            for (unsigned int c = 0; c < 3; ++c)
              for (unsigned int e = 0; e < 3; ++e)
                {
                  const unsigned int i = loop.node_dof[3 * a + c], j = loop.node_dof[3 * b + e];
                  matrix(i, j) = k[3 * c + e];
                  matrix(j, i) = k[3 * c + e];
                }
          }
    }

    /** One cell's forces, energy and (with_matrix) tangent into @p copy. */
    inline void
    integrate_cell(const CellLoop &loop, const OwnedCell &cell, Scratch &scratch, Copy &copy)
    {
      const unsigned int n_local   = loop.n_local;
      auto              &fe_values = scratch.fe_values;
      auto              &grad      = scratch.grad;
      fe_values.reinit(cell);
      cell->get_dof_indices(copy.indices);
      for (unsigned int i = 0; i < n_local; ++i)
        {
          scratch.local_u[i] = loop.u(copy.indices[i]);
          scratch.local_v[i] = loop.v.size() ? loop.v(copy.indices[i]) : 0.0;
        }
      const Material &mat = *loop.materials.at(cell->material_id());
      for (unsigned int q = 0; q < loop.n_q; ++q)
        {
          Tensor<2, 3> grad_u, grad_v;
          for (unsigned int i = 0; i < n_local; ++i)
            {
              grad[i] = fe_values.shape_grad(i, q);
              if (loop.with_matrix && loop.component[i] == 0)
                scratch.node_grad[loop.node_of[i]] = grad[i];
              for (unsigned int d = 0; d < 3; ++d)
                {
                  grad_u[loop.component[i]][d] += scratch.local_u[i] * grad[i][d];
                  grad_v[loop.component[i]][d] += scratch.local_v[i] * grad[i][d];
                }
            }
          const KernelResponse r =
              loop.kernel.evaluate(mat, grad_u, grad_v, loop.beta_R, loop.with_matrix);
          const double JxW = fe_values.JxW(q);
          copy.energy += r.energy_density * JxW;
          for (unsigned int i = 0; i < n_local; ++i)
            {
              const unsigned int c = loop.component[i];
              double             f = 0.0, fd = 0.0;
              for (unsigned int d = 0; d < 3; ++d)
                {
                  f += r.stress[c][d] * grad[i][d];
                  fd += r.viscous_stress[c][d] * grad[i][d];
                }
              copy.internal[i] += f * JxW;
              copy.damping[i] += fd * JxW;
            }
          if (!loop.with_matrix)
            continue;
          add_node_tangent(loop, r, JxW, scratch);
        }
      if (loop.with_matrix)
        scatter_node_matrix(loop, scratch, copy.matrix);
    }
  } // namespace

  CellAssembly::CellAssembly(const DoFHandler<3>    &dofs,
                             const FiniteElement<3> &fe,
                             const Mapping<3>       &reference_mapping,
                             const Quadrature<3>    &quadrature,
                             const std::map<types::material_id, const Material *> &materials,
                             const KinematicsKernel                               &kernel,
                             const double stiffness_damping)
      : dofs(dofs)
      , fe(fe)
      , reference_mapping(reference_mapping)
      , quadrature(quadrature)
      , materials(materials)
      , kernel(kernel)
      , beta_R(stiffness_damping)
  {
    const unsigned int n_local = fe.n_dofs_per_cell();
    component.resize(n_local);
    node_of.resize(n_local);
    node_dof.resize(n_local);
    for (unsigned int i = 0; i < n_local; ++i)
      {
        component[i]                            = fe.system_to_component_index(i).first;
        node_of[i]                              = fe.system_to_component_index(i).second;
        node_dof[3 * node_of[i] + component[i]] = i;
      }
  }

  void
  CellAssembly::assemble(const FieldVector              &u,
                         const FieldVector              &v,
                         const TangentWeights           &weights,
                         SystemForces                   &forces,
                         TrilinosWrappers::SparseMatrix *matrix)
  {
    const bool                                        current = kernel.uses_current_configuration();
    std::unique_ptr<MappingQEulerian<3, FieldVector>> eulerian;
    if (current)
      {
        current_displacement = u;
        current_displacement.update_ghost_values();
        eulerian = std::make_unique<MappingQEulerian<3, FieldVector>>(
            fe.degree, dofs, current_displacement);
      }
    const Mapping<3> &cell_mapping =
        current ? static_cast<const Mapping<3> &>(*eulerian) : reference_mapping;
    const unsigned int n_local = fe.n_dofs_per_cell();
    const CellLoop     loop{u,
                        v,
                        materials,
                        kernel,
                        component,
                        node_of,
                        node_dof,
                        n_local,
                        static_cast<unsigned int>(quadrature.size()),
                        n_local / 3,
                        beta_R,
                        weights.material,
                        weights.geometric,
                        matrix != nullptr};

    // Each thread has its own scratch, and the copier adds the cell contributions to the
    // global objects one cell at a time.
    std::mutex  failure_mutex;
    std::string failure;
    const auto  worker = [&](const OwnedCell &cell, Scratch &scratch, Copy &copy) {
      copy.indices.resize(n_local);
      copy.internal.reinit(n_local);
      copy.damping.reinit(n_local);
      if (loop.with_matrix)
        copy.matrix.reinit(n_local, n_local);
      copy.energy = 0.0;
      if (skipped.count(cell->material_id()))
        {
          copy.indices.clear(); // nothing to add
          return;
        }
      if (loop.with_matrix)
        std::fill(scratch.node_matrix.begin(), scratch.node_matrix.end(), 0.0);
      try
        {
          integrate_cell(loop, cell, scratch, copy);
        }
      catch (const SolverError &e)
        {
          // Reported after the loop: exceptions must not cross the thread pool.
          std::lock_guard<std::mutex> lock(failure_mutex);
          failure = e.what();
          copy.indices.clear();
        }
    };
    const auto copier = [&](const Copy &copy) {
      if (copy.indices.empty())
        return;
      forces.strain_energy += copy.energy;
      for (unsigned int i = 0; i < n_local; ++i)
        {
          forces.internal(copy.indices[i]) += copy.internal[i];
          forces.damping(copy.indices[i]) += copy.damping[i];
        }
      if (loop.with_matrix)
        matrix->add(copy.indices, copy.matrix);
    };
    WorkStream::run(owned_begin(dofs),
                    owned_end(dofs),
                    worker,
                    copier,
                    Scratch(cell_mapping, fe, quadrature),
                    Copy());

    const MPI_Comm            communicator = dofs.get_communicator();
    CommunicationClock::Scope exchange;
    // Every rank stops alike when an element inverts on any of them.
    if (is_distributed(communicator))
      for (const auto &f : Utilities::MPI::all_gather(communicator, failure))
        if (failure.empty())
          failure = f;
    if (!failure.empty())
      throw SolverError(failure);
    forces.internal.compress(VectorOperation::add);
    forces.damping.compress(VectorOperation::add);
    forces.strain_energy = Utilities::MPI::sum(forces.strain_energy, communicator);
  }
} // namespace flexmbd
