#include <deal.II/base/mpi.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe.h>
#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/trilinos_vector.h>

#include <flexmbd/base/input_error.h>
#include <flexmbd/body/substructure_kinematics.h>
#include <flexmbd/body/transformed_matrix.h>

#include <algorithm>
#include <cmath>
#include <map>

namespace flexmbd
{
  using namespace dealii;

  /**
   * One substructure. Its motion is written over P = 4 + 3n scalar fields g_p of the reference
   * position: g_0 = 1, g_1+b = X_b - X_0,b, g_4+3j+b = Phi_j,b (component b of mode j), so that
   * x_a(X) = sum_p c_a,p g_p(X) for coefficients c that depend on the state only. The frame
   * coordinates p = (u_0, F, eta) (3 + 9 + n; F row by row) map to the carriers' z by the
   * constant dp = B dz.
   */
  struct SubstructureKinematics::BodyData
  {
    types::material_id  id;
    std::string         name;
    Tensor<1, 3>        X0;
    unsigned int        n = 0, P = 0, N = 0; ///< modes, fields, coordinates (12 + n)
    double              L = 1.0;             ///< frame points at X0 + L e_k
    std::vector<double> eigenvalues, damping;
    /** Per mode: its mass int rho |Phi_j|^2 (the modes are scaled to a largest nodal
     *  displacement of 1, so eta_j is a length and its force a force: the residual's
     *  entries are of the same kind as the nodes'), stiffness lambda_j m_j and viscous
     *  coefficient 2 zeta_j omega_j m_j. */
    std::vector<double>       modal_mass, modal_stiffness, modal_viscosity;
    double                    volume = 0, mu = 0, lambda = 0;
    std::vector<unsigned int> carriers;
    IndexSet                  dofs;

    /** This rank's nodes: their x, y, z DoFs and the fields g_p there. */
    std::vector<std::array<types::global_dof_index, 3>> node_dofs;
    std::vector<double>                                 g; ///< P per node

    FullMatrix<double> G; ///< int rho g_p g_q (P x P)
    FullMatrix<double> B; ///< dp/dz (N x N)

    /** The frame and the modes at a state. */
    struct State
    {
      Tensor<1, 3>        u0, u0_dot;
      Tensor<2, 3>        H, F, F_dot; ///< F = I + H (H kept: the strain without round-off)
      std::vector<double> eta, eta_dot;
    };

    /** The state of the carriers' z and z'. */
    State
    state_of(const std::vector<double> &z, const std::vector<double> &z_dot) const
    {
      State s;
      for (unsigned int a = 0; a < 3; ++a)
        {
          s.u0[a]     = z[a];
          s.u0_dot[a] = z_dot[a];
          for (unsigned int b = 0; b < 3; ++b)
            {
              s.H[a][b]     = (z[3 * (b + 1) + a] - z[a]) / L;
              s.F[a][b]     = (a == b ? 1.0 : 0.0) + s.H[a][b];
              s.F_dot[a][b] = (z_dot[3 * (b + 1) + a] - z_dot[a]) / L;
            }
        }
      s.eta.assign(z.begin() + 12, z.end());
      s.eta_dot.assign(z_dot.begin() + 12, z_dot.end());
      return s;
    }

    // The state of set_state().
    std::vector<double> z, z_dot;
    State               now;
    /** dx/dp_r as coefficients of the fields: C[(r * 3 + a) * P + p]. */
    std::vector<double> C;
    FullMatrix<double>  mass;     ///< M(z) over z
    std::vector<double> coriolis; ///< over z
    /** Weighted moments sum f_a g_p of the nodal forces condensed with a weight (3 x P). */
    std::vector<double> moments;

    double &
    c(const unsigned int r, const unsigned int a, const unsigned int p)
    {
      return C[(r * 3 + a) * P + p];
    }
    double
    c(const unsigned int r, const unsigned int a, const unsigned int p) const
    {
      return C[(r * 3 + a) * P + p];
    }

    /** y = B^T x. */
    std::vector<double>
    to_carriers(const std::vector<double> &x) const
    {
      std::vector<double> y(N, 0.0);
      for (unsigned int r = 0; r < N; ++r)
        for (unsigned int s = 0; s < N; ++s)
          y[s] += B(r, s) * x[r];
      return y;
    }

    /** The p-space vector sum_a C_r[a] . (G d_a) for every r (d: 3 x P coefficients). */
    std::vector<double>
    inertia_of(const std::vector<double> &d) const
    {
      std::vector<double> Gd(3 * P, 0.0), y(N, 0.0);
      for (unsigned int a = 0; a < 3; ++a)
        for (unsigned int p = 0; p < P; ++p)
          for (unsigned int q = 0; q < P; ++q)
            Gd[a * P + p] += G(p, q) * d[a * P + q];
      for (unsigned int r = 0; r < N; ++r)
        for (unsigned int a = 0; a < 3; ++a)
          for (unsigned int p = 0; p < P; ++p)
            y[r] += c(r, a, p) * Gd[a * P + p];
      return y;
    }

    /** The frame's Green–Lagrange strain E = (H + H^T + H^T H) / 2 (from H, not F^T F - I:
     *  the penalty is stiff, so its round-off would be a residual floor) and its second
     *  Piola–Kirchhoff stress. */
    void
    frame_strain(const Tensor<2, 3> &Hm, Tensor<2, 3> &E, Tensor<2, 3> &S) const
    {
      E               = 0.5 * (Hm + transpose(Hm) + transpose(Hm) * Hm);
      S               = 2.0 * mu * E;
      const double tr = trace(E);
      for (unsigned int i = 0; i < 3; ++i)
        S[i][i] += lambda * tr;
    }

    /** The state from z and z'. */
    void
    set_state(const std::vector<double> &z_new, const std::vector<double> &z_dot_new)
    {
      z                            = z_new;
      z_dot                        = z_dot_new;
      now                          = state_of(z, z_dot);
      const Tensor<2, 3>        &F = now.F, &F_dot = now.F_dot;
      const std::vector<double> &eta = now.eta, &eta_dot = now.eta_dot;
      // dx_a/dp_r over the fields: u_0 moves every point; F_ab multiplies w_b =
      // g_1+b + sum_j eta_j g_4+3j+b; eta_j moves by F Phi_j.
      std::fill(C.begin(), C.end(), 0.0);
      for (unsigned int a = 0; a < 3; ++a)
        {
          c(a, a, 0) = 1.0;
          for (unsigned int b = 0; b < 3; ++b)
            {
              const unsigned int r = 3 + 3 * a + b;
              c(r, a, 1 + b)       = 1.0;
              for (unsigned int j = 0; j < n; ++j)
                c(r, a, 4 + 3 * j + b) = eta[j];
            }
        }
      for (unsigned int j = 0; j < n; ++j)
        for (unsigned int a = 0; a < 3; ++a)
          for (unsigned int b = 0; b < 3; ++b)
            c(12 + j, a, 4 + 3 * j + b) = F[a][b];

      // M_p = sum_a C_r[a]^T G C_s[a], then B^T M_p B.
      FullMatrix<double> GC(N, 3 * P), Mp(N, N);
      for (unsigned int s = 0; s < N; ++s)
        for (unsigned int a = 0; a < 3; ++a)
          for (unsigned int p = 0; p < P; ++p)
            {
              double sum = 0.0;
              for (unsigned int q = 0; q < P; ++q)
                sum += G(p, q) * c(s, a, q);
              GC(s, a * P + p) = sum;
            }
      for (unsigned int r = 0; r < N; ++r)
        for (unsigned int s = r; s < N; ++s)
          {
            double sum = 0.0;
            for (unsigned int a = 0; a < 3; ++a)
              for (unsigned int p = 0; p < P; ++p)
                sum += c(r, a, p) * GC(s, a * P + p);
            Mp(r, s) = Mp(s, r) = sum;
          }
      mass.reinit(N, N);
      mass.triple_product(Mp, B, B, true, false);

      // x'' - J z'' = 2 F' Phi eta' (the map is bilinear in F and eta).
      std::vector<double> d(3 * P, 0.0);
      for (unsigned int a = 0; a < 3; ++a)
        for (unsigned int b = 0; b < 3; ++b)
          for (unsigned int j = 0; j < n; ++j)
            d[a * P + 4 + 3 * j + b] = 2.0 * F_dot[a][b] * eta_dot[j];
      coriolis = to_carriers(inertia_of(d));
    }

    /** x_a - X_a and x'_a at node k in state @p s. */
    void
    motion_at(const unsigned int k, const State &s, Tensor<1, 3> &u, Tensor<1, 3> &v) const
    {
      const std::vector<double> &eta = s.eta, &eta_dot = s.eta_dot;
      const double              *gk = &g[k * P];
      Tensor<1, 3>               W, w_modes, w_dot;
      for (unsigned int b = 0; b < 3; ++b)
        {
          W[b] = gk[1 + b];
          for (unsigned int j = 0; j < n; ++j)
            {
              w_modes[b] += eta[j] * gk[4 + 3 * j + b];
              w_dot[b] += eta_dot[j] * gk[4 + 3 * j + b];
            }
        }
      // u = u0 + F (W + Phi eta) - W, without the cancellation of W.
      u = s.u0 + s.H * W + s.F * w_modes;
      v = s.u0_dot + s.F_dot * (W + w_modes) + s.F * w_dot;
    }

    /** Write the nodes' displacement, velocity and modal displacement Phi eta (each where
     *  given) in state @p s into this rank's entries of the fields. */
    void
    write_motion(const State &s, FieldVector *u, FieldVector *v, FieldVector *modal) const
    {
      for (unsigned int k = 0; k < node_dofs.size(); ++k)
        {
          Tensor<1, 3> displacement, velocity;
          motion_at(k, s, displacement, velocity);
          for (unsigned int a = 0; a < 3; ++a)
            {
              if (u)
                (*u)(node_dofs[k][a]) = displacement[a];
              if (v)
                (*v)(node_dofs[k][a]) = velocity[a];
              if (modal)
                {
                  double w = 0.0;
                  for (unsigned int j = 0; j < n; ++j)
                    w += s.eta[j] * g[k * P + 4 + 3 * j + a];
                  (*modal)(node_dofs[k][a]) = w;
                }
            }
        }
    }
  };

  SubstructureKinematics::SubstructureKinematics(const DoFHandler<3>                  &dofs,
                                                 const Mapping<3>                     &mapping,
                                                 const IndexSet                       &owned_dofs,
                                                 const std::vector<Body>              &bodies,
                                                 const TrilinosWrappers::SparseMatrix &mass,
                                                 const MPI_Comm                        comm)
      : all_dofs(dofs.n_dofs())
      , follower_dofs(dofs.n_dofs())
      , owned(owned_dofs)
      , communicator(comm)
  {
    const FiniteElement<3>                     &fe = dofs.get_fe();
    std::map<types::global_dof_index, Point<3>> support;
    DoFTools::map_dofs_to_support_points(mapping, dofs, support);
    std::vector<types::global_dof_index> indices(fe.n_dofs_per_cell());

    // The DoFs of each body's cells on this rank, and of every other body's: a node in both
    // would tie the substructure to another body without a joint.
    std::map<types::material_id, IndexSet> cells_dofs;
    for (const auto &cell : dofs.active_cell_iterators())
      {
        if (cell->is_artificial())
          continue;
        auto &set = cells_dofs.emplace(cell->material_id(), IndexSet(dofs.n_dofs())).first->second;
        cell->get_dof_indices(indices);
        set.add_indices(indices.begin(), indices.end());
      }

    for (const Body &body : bodies)
      {
        auto d         = std::make_unique<BodyData>();
        d->id          = body.id;
        d->name        = body.name;
        d->X0          = body.origin;
        d->n           = body.modes.size();
        d->P           = 4 + 3 * d->n;
        d->N           = 12 + d->n;
        d->eigenvalues = body.eigenvalues;
        d->damping     = body.damping;
        d->volume      = body.volume;
        d->mu          = body.mu;
        d->lambda      = body.lambda;
        d->C.assign(d->N * 3 * d->P, 0.0);
        d->moments.assign(3 * d->P, 0.0);
        AssertThrow(d->eigenvalues.size() == d->n && d->damping.size() == d->n,
                    ExcMessage("a substructure needs an eigenvalue and a damping ratio per mode"));

        IndexSet mine(dofs.n_dofs());
        if (cells_dofs.count(body.id))
          mine = cells_dofs.at(body.id);
        int shared = 0;
        for (const auto &[other, set] : cells_dofs)
          if (other != body.id && mine.n_elements() > 0 && (mine & set).n_elements() > 0)
            shared = 1;
        check_input(Utilities::MPI::max(shared, communicator) == 0,
                    "the substructure '" + body.name +
                        "' shares nodes with another body: a substructure is a mesh of its "
                        "own, held to the others by joints");

        // The body's nodes this rank owns (a node's three DoFs have one owner).
        std::map<types::global_dof_index, std::array<types::global_dof_index, 3>> nodes;
        double                                                                    reach = 0.0;
        for (const auto &cell : dofs.active_cell_iterators())
          {
            if (cell->is_artificial() || cell->material_id() != body.id)
              continue;
            cell->get_dof_indices(indices);
            for (unsigned int k = 0; k < fe.base_element(0).n_dofs_per_cell(); ++k)
              {
                std::array<types::global_dof_index, 3> node;
                for (unsigned int c = 0; c < 3; ++c)
                  node[c] = indices[fe.component_to_system_index(c, k)];
                if (owned.is_element(node[0]))
                  nodes.emplace(node[0], node);
              }
          }
        for (const auto &[x_dof, node] : nodes)
          {
            const Point<3> &X = support.at(x_dof);
            reach             = std::max(reach, (Tensor<1, 3>(X) - d->X0).norm());
            d->node_dofs.push_back(node);
            d->g.push_back(1.0);
            for (unsigned int b = 0; b < 3; ++b)
              d->g.push_back(X[b] - d->X0[b]);
            for (unsigned int j = 0; j < d->n; ++j)
              for (unsigned int b = 0; b < 3; ++b)
                d->g.push_back(body.modes[j](node[b]));
          }
        d->L = Utilities::MPI::max(reach, communicator);
        // Each mode scaled to a largest nodal displacement of 1.
        for (unsigned int j = 0; j < d->n; ++j)
          {
            double largest = 0.0;
            for (unsigned int k = 0; k < d->node_dofs.size(); ++k)
              for (unsigned int b = 0; b < 3; ++b)
                largest = std::max(largest, std::abs(d->g[k * d->P + 4 + 3 * j + b]));
            largest = Utilities::MPI::max(largest, communicator);
            check_input(largest > 0.0,
                        "the substructure '" + body.name + "' has a mode that moves nothing");
            for (unsigned int k = 0; k < d->node_dofs.size(); ++k)
              for (unsigned int b = 0; b < 3; ++b)
                d->g[k * d->P + 4 + 3 * j + b] /= largest;
          }
        check_input(d->L > 0.0, "the substructure '" + body.name + "' has no nodes");

        // Its DoFs over all ranks; the first N carry z.
        std::vector<types::global_dof_index> local;
        for (const auto &node : d->node_dofs)
          local.insert(local.end(), node.begin(), node.end());
        d->dofs = IndexSet(dofs.n_dofs());
        for (const auto &part : Utilities::MPI::all_gather(communicator, local))
          d->dofs.add_indices(part.begin(), part.end());
        d->dofs.compress();
        check_input(d->dofs.n_elements() > d->N,
                    "the substructure '" + body.name + "' has fewer DoFs than coordinates");
        for (unsigned int k = 0; k < d->N; ++k)
          d->carriers.push_back(d->dofs.nth_index_in_set(k));
        all_dofs.add_indices(d->dofs);
        for (const auto i : d->dofs)
          if (std::find(d->carriers.begin(), d->carriers.end(), i) == d->carriers.end())
            follower_dofs.add_index(i);
        for (const auto &node : d->node_dofs)
          for (const auto i : node)
            if (std::find(d->carriers.begin(), d->carriers.end(), i) == d->carriers.end())
              owned_followers.push_back(i);

        // dp/dz: u_0 = z_0..2, F_ab = delta_ab + (z_3(b+1)+a - z_a) / L, eta = z_12...
        d->B.reinit(d->N, d->N);
        for (unsigned int a = 0; a < 3; ++a)
          {
            d->B(a, a) = 1.0;
            for (unsigned int b = 0; b < 3; ++b)
              {
                d->B(3 + 3 * a + b, 3 * (b + 1) + a) = 1.0 / d->L;
                d->B(3 + 3 * a + b, a)               = -1.0 / d->L;
              }
          }
        for (unsigned int j = 0; j < d->n; ++j)
          d->B(12 + j, 12 + j) = 1.0;

        // G_pq = g_q^T M g_p over the x components (M is the same scalar mass in each).
        d->G.reinit(d->P, d->P);
        TrilinosWrappers::MPI::Vector field(owned, communicator), product(owned, communicator);
        for (unsigned int p = 0; p < d->P; ++p)
          {
            field = 0.0;
            for (unsigned int k = 0; k < d->node_dofs.size(); ++k)
              field[d->node_dofs[k][0]] = d->g[k * d->P + p];
            field.compress(VectorOperation::insert);
            mass.vmult(product, field);
            for (unsigned int q = 0; q < d->P; ++q)
              {
                double sum = 0.0;
                for (unsigned int k = 0; k < d->node_dofs.size(); ++k)
                  sum += d->g[k * d->P + q] * product[d->node_dofs[k][0]];
                d->G(q, p) = Utilities::MPI::sum(sum, communicator);
              }
          }
        for (unsigned int j = 0; j < d->n; ++j)
          {
            double mass_j = 0.0;
            for (unsigned int b = 0; b < 3; ++b)
              mass_j += d->G(4 + 3 * j + b, 4 + 3 * j + b);
            const double lambda_j = std::max(d->eigenvalues[j], 0.0);
            d->modal_mass.push_back(mass_j);
            d->modal_stiffness.push_back(lambda_j * mass_j);
            d->modal_viscosity.push_back(2.0 * d->damping[j] * std::sqrt(lambda_j) * mass_j);
          }
        d->set_state(std::vector<double>(d->N, 0.0), std::vector<double>(d->N, 0.0));
        body_data.push_back(std::move(d));
      }
    all_dofs.compress();
    follower_dofs.compress();
  }

  SubstructureKinematics::~SubstructureKinematics() = default;

  unsigned int
  SubstructureKinematics::n_bodies() const
  {
    return body_data.size();
  }

  const std::vector<unsigned int> &
  SubstructureKinematics::carriers(const unsigned int b) const
  {
    return body_data[b]->carriers;
  }

  types::material_id
  SubstructureKinematics::body_id(const unsigned int b) const
  {
    return body_data[b]->id;
  }

  std::vector<unsigned int>
  SubstructureKinematics::bodies_touched(const std::vector<unsigned int> &dofs) const
  {
    std::vector<unsigned int> touched;
    for (unsigned int b = 0; b < body_data.size(); ++b)
      if (std::any_of(dofs.begin(), dofs.end(), [&](const unsigned int i) {
            return body_data[b]->dofs.is_element(i);
          }))
        touched.push_back(b);
    return touched;
  }

  const IndexSet &
  SubstructureKinematics::substructure_dofs() const
  {
    return all_dofs;
  }

  bool
  SubstructureKinematics::is_follower(const types::global_dof_index i) const
  {
    return follower_dofs.is_element(i);
  }

  void
  SubstructureKinematics::zero_followers(FieldVector &f) const
  {
    for (const auto i : owned_followers)
      f(i) = 0.0;
  }

  void
  SubstructureKinematics::zero_bodies(FieldVector &f) const
  {
    for (const auto &d : body_data)
      for (const auto &node : d->node_dofs)
        for (const auto i : node)
          f(i) = 0.0;
  }

  namespace
  {
    /** The values of @p field at @p dofs, from their owners (collective). */
    std::vector<double>
    gathered(const FieldVector &field, const std::vector<unsigned int> &dofs)
    {
      std::vector<double> mine(dofs.size(), 0.0), all(dofs.size(), 0.0);
      for (unsigned int k = 0; k < dofs.size(); ++k)
        if (field.in_local_range(dofs[k]))
          mine[k] = field(dofs[k]);
      Utilities::MPI::sum(mine, field.get_mpi_communicator(), all);
      return all;
    }
  } // namespace

  void
  SubstructureKinematics::set_state(const FieldVector &u, const FieldVector &v)
  {
    for (auto &d : body_data)
      {
        const std::vector<double> z = gathered(u, d->carriers);
        const std::vector<double> z_dot =
            v.size() == u.size() ? gathered(v, d->carriers) : std::vector<double>(d->N, 0.0);
        if (z != d->z || z_dot != d->z_dot)
          d->set_state(z, z_dot);
      }
  }

  void
  SubstructureKinematics::expand_displacement(FieldVector &u) const
  {
    for (const auto &d : body_data)
      d->write_motion(d->now, &u, nullptr, nullptr);
  }

  void
  SubstructureKinematics::expand_velocity(FieldVector &v) const
  {
    for (const auto &d : body_data)
      d->write_motion(d->now, nullptr, &v, nullptr);
  }

  int
  SubstructureKinematics::find_body(const types::material_id id) const
  {
    for (unsigned int b = 0; b < body_data.size(); ++b)
      if (body_data[b]->id == id)
        return b;
    return -1;
  }

  void
  SubstructureKinematics::expand_state(const FieldVector &u_state,
                                       const FieldVector &v_state,
                                       FieldVector       &u,
                                       FieldVector       &v,
                                       FieldVector       *modal) const
  {
    for (const auto &d : body_data)
      {
        const std::vector<double> z     = gathered(u_state, d->carriers);
        const std::vector<double> z_dot = v_state.size() == u_state.size()
                                              ? gathered(v_state, d->carriers)
                                              : std::vector<double>(d->N, 0.0);
        d->write_motion(d->state_of(z, z_dot), &u, v.size() == u.size() ? &v : nullptr, modal);
      }
  }

  void
  SubstructureKinematics::rigid_velocity(const Tensor<1, 3> &translation,
                                         const Tensor<1, 3> &angular_velocity,
                                         const Tensor<1, 3> &center,
                                         FieldVector        &v) const
  {
    for (const auto &d : body_data)
      {
        for (const auto &node : d->node_dofs)
          for (const auto i : node)
            v(i) = 0.0;
        // The frame points move with the body; the modes are at rest.
        for (unsigned int k = 0; k < 4; ++k)
          {
            Tensor<1, 3> X = d->X0;
            if (k > 0)
              X[k - 1] += d->L;
            const Tensor<1, 3> velocity =
                translation + cross_product_3d(angular_velocity, X - center);
            for (unsigned int a = 0; a < 3; ++a)
              if (v.in_local_range(d->carriers[3 * k + a]))
                v(d->carriers[3 * k + a]) = velocity[a];
          }
        for (unsigned int j = 0; j < d->n; ++j)
          if (v.in_local_range(d->carriers[12 + j]))
            v(d->carriers[12 + j]) = 0.0;
      }
  }

  void
  SubstructureKinematics::clear_moments()
  {
    for (auto &d : body_data)
      std::fill(d->moments.begin(), d->moments.end(), 0.0);
  }

  void
  SubstructureKinematics::condense(FieldVector &f, const double weight)
  {
    for (auto &d : body_data)
      {
        // sum over the nodes of f_a g_p, then Q_r = sum_a,p C_r[a][p] moment_a,p.
        std::vector<double> mine(3 * d->P, 0.0), moment(3 * d->P, 0.0);
        for (unsigned int k = 0; k < d->node_dofs.size(); ++k)
          for (unsigned int a = 0; a < 3; ++a)
            {
              const double fa = f(d->node_dofs[k][a]);
              if (fa != 0.0)
                for (unsigned int p = 0; p < d->P; ++p)
                  mine[a * d->P + p] += fa * d->g[k * d->P + p];
            }
        Utilities::MPI::sum(mine, communicator, moment);
        std::vector<double> Qp(d->N, 0.0);
        for (unsigned int r = 0; r < d->N; ++r)
          for (unsigned int a = 0; a < 3; ++a)
            for (unsigned int p = 0; p < d->P; ++p)
              Qp[r] += d->c(r, a, p) * moment[a * d->P + p];
        const std::vector<double> Q = d->to_carriers(Qp);
        for (const auto &node : d->node_dofs)
          for (const auto i : node)
            f(i) = 0.0;
        for (unsigned int s = 0; s < d->N; ++s)
          if (f.in_local_range(d->carriers[s]))
            f(d->carriers[s]) = Q[s];
        if (weight != 0.0)
          for (unsigned int k = 0; k < moment.size(); ++k)
            d->moments[k] += weight * moment[k];
      }
  }

  double
  SubstructureKinematics::add_forces(FieldVector &internal,
                                     FieldVector &damping,
                                     const double beta_rayleigh) const
  {
    double energy = 0.0;
    for (const auto &d : body_data)
      {
        std::vector<double> elastic(d->N, 0.0), viscous(d->N, 0.0);
        // The frame's strain penalty: W = V (mu E:E + lambda/2 (tr E)^2), dW/dF = V F S.
        Tensor<2, 3> E, S;
        d->frame_strain(d->now.H, E, S);
        energy +=
            d->volume * (d->mu * scalar_product(E, E) + 0.5 * d->lambda * trace(E) * trace(E));
        const Tensor<2, 3> P = d->volume * (d->now.F * S);
        for (unsigned int a = 0; a < 3; ++a)
          for (unsigned int b = 0; b < 3; ++b)
            elastic[3 + 3 * a + b] = P[a][b];
        for (unsigned int j = 0; j < d->n; ++j)
          {
            const double k_j = d->modal_stiffness[j];
            elastic[12 + j]  = k_j * d->now.eta[j];
            energy += 0.5 * k_j * d->now.eta[j] * d->now.eta[j];
            viscous[12 + j] = (d->modal_viscosity[j] + beta_rayleigh * k_j) * d->now.eta_dot[j];
          }
        const std::vector<double> f_elastic = d->to_carriers(elastic);
        const std::vector<double> f_viscous = d->to_carriers(viscous);
        for (unsigned int s = 0; s < d->N; ++s)
          if (internal.in_local_range(d->carriers[s]))
            {
              internal(d->carriers[s]) += f_elastic[s] + d->coriolis[s];
              damping(d->carriers[s]) += f_viscous[s];
            }
      }
    return energy;
  }

  void
  SubstructureKinematics::add_mass_vmult(FieldVector &out, const FieldVector &in) const
  {
    for (const auto &d : body_data)
      {
        const std::vector<double> x = gathered(in, d->carriers);
        for (unsigned int r = 0; r < d->N; ++r)
          if (out.in_local_range(d->carriers[r]))
            {
              double sum = 0.0;
              for (unsigned int s = 0; s < d->N; ++s)
                sum += d->mass(r, s) * x[s];
              out(d->carriers[r]) += sum;
            }
      }
  }

  std::vector<DenseBlock>
  SubstructureKinematics::blocks(const double c_mass,
                                 const double c_damping,
                                 const double c_material) const
  {
    std::vector<DenseBlock> result;
    for (const auto &d : body_data)
      {
        FullMatrix<double> Kp(d->N, d->N);
        // The penalty's Hessian: dP = dF S + F dS, dS = 2 mu dE + lambda tr(dE) I,
        // dE = sym(F^T dF), times V.
        Tensor<2, 3> E, S;
        d->frame_strain(d->now.H, E, S);
        for (unsigned int c = 0; c < 3; ++c)
          for (unsigned int e = 0; e < 3; ++e)
            {
              Tensor<2, 3> dF;
              dF[c][e]                = 1.0;
              const Tensor<2, 3> FtdF = transpose(d->now.F) * dF;
              const Tensor<2, 3> dE   = 0.5 * (FtdF + transpose(FtdF));
              Tensor<2, 3>       dS   = 2.0 * d->mu * dE;
              for (unsigned int i = 0; i < 3; ++i)
                dS[i][i] += d->lambda * trace(dE);
              const Tensor<2, 3> dP = dF * S + d->now.F * dS;
              for (unsigned int a = 0; a < 3; ++a)
                for (unsigned int b = 0; b < 3; ++b)
                  Kp(3 + 3 * a + b, 3 + 3 * c + e) = c_material * d->volume * dP[a][b];
            }
        for (unsigned int j = 0; j < d->n; ++j)
          Kp(12 + j, 12 + j) =
              c_material * d->modal_stiffness[j] + c_damping * d->modal_viscosity[j];
        // The nodal forces' part: d^2 x_a / dF_ab deta_j = Phi_j,b.
        for (unsigned int a = 0; a < 3; ++a)
          for (unsigned int b = 0; b < 3; ++b)
            for (unsigned int j = 0; j < d->n; ++j)
              {
                const double h = d->moments[a * d->P + 4 + 3 * j + b];
                Kp(3 + 3 * a + b, 12 + j) += h;
                Kp(12 + j, 3 + 3 * a + b) += h;
              }
        DenseBlock block;
        block.dofs = d->carriers;
        block.values.reinit(d->N, d->N);
        block.values.triple_product(Kp, d->B, d->B, true, false);
        block.values.add(c_mass, d->mass);
        result.push_back(std::move(block));
      }
    return result;
  }

  std::unique_ptr<Epetra_CrsMatrix>
  SubstructureKinematics::condense(const TrilinosWrappers::SparseMatrix &K) const
  {
    // J: the identity on the DoFs of other bodies, dx/dz on the substructures' rows that
    // K has (the DoFs of the couplings on their faces).
    if (jacobian.m() == 0)
      {
        DynamicSparsityPattern pattern(owned);
        for (unsigned int b = 0; b < body_data.size(); ++b)
          {
            const BodyData &d = *body_data[b];
            for (unsigned int k = 0; k < d.node_dofs.size(); ++k)
              for (unsigned int a = 0; a < 3; ++a)
                if (K.row_length(d.node_dofs[k][a]) > 0)
                  {
                    jacobian_rows.push_back({b, k, a});
                    for (const auto j : d.carriers)
                      pattern.add(d.node_dofs[k][a], j);
                  }
          }
        for (const auto i : owned)
          if (!all_dofs.is_element(i))
            pattern.add(i, i);
        jacobian.reinit(owned, owned, pattern, communicator);
        for (const auto i : owned)
          if (!all_dofs.is_element(i))
            jacobian.set(i, i, 1.0);
      }
    std::vector<double> dp;
    for (const auto &[b, k, a] : jacobian_rows)
      {
        // dx_a/dp_r at the node, then times B.
        const BodyData &d = *body_data[b];
        dp.assign(d.N, 0.0);
        for (unsigned int r = 0; r < d.N; ++r)
          for (unsigned int p = 0; p < d.P; ++p)
            dp[r] += d.c(r, a, p) * d.g[k * d.P + p];
        const std::vector<double> row = d.to_carriers(dp);
        jacobian.set(d.node_dofs[k][a], d.N, d.carriers.data(), row.data());
      }
    jacobian.compress(VectorOperation::insert);
    return transformed_matrix(jacobian.trilinos_matrix(), K.trilinos_matrix());
  }

  std::array<Tensor<1, 3>, 4>
  SubstructureKinematics::frame_points(const unsigned int b) const
  {
    std::array<Tensor<1, 3>, 4> X;
    for (unsigned int k = 0; k < 4; ++k)
      {
        X[k] = body_data[b]->X0;
        if (k > 0)
          X[k][k - 1] += body_data[b]->L;
      }
    return X;
  }

  Tensor<2, 3>
  SubstructureKinematics::frame_orientation(const unsigned int b) const
  {
    return body_data[b]->now.F;
  }

} // namespace flexmbd
