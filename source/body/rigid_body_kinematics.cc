#include <deal.II/base/mpi.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe.h>
#include <deal.II/lac/dynamic_sparsity_pattern.h>

#include <flexmbd/base/input_error.h>
#include <flexmbd/body/rigid_body_kinematics.h>
#include <flexmbd/body/transformed_matrix.h>

#include <algorithm>
#include <cmath>
#include <map>

#include <Epetra_CrsMatrix.h>

namespace flexmbd
{
  using namespace dealii;

  namespace
  {
    /** A node of a rigid body: its reference position and its x, y, z DoFs. */
    struct Node
    {
      Point<3>                               X;
      std::array<types::global_dof_index, 3> dof;
    };

    /**
     * The node of @p nodes (this rank's) with the largest @p score over all ranks; a tie goes
     * to the lexicographically smaller position, so every number of ranks picks the same one.
     * Collective.
     */
    template <typename Score>
    Node
    farthest(const std::vector<Node> &nodes, const Score &score, const MPI_Comm communicator)
    {
      std::array<double, 7> best = {-1.0, 0, 0, 0, 0, 0, 0};
      const auto better = [](const std::array<double, 7> &x, const std::array<double, 7> &y) {
        if (x[0] != y[0])
          return x[0] > y[0];
        return std::lexicographical_compare(
            x.begin() + 1, x.begin() + 4, y.begin() + 1, y.begin() + 4);
      };
      for (const Node &n : nodes)
        {
          const std::array<double, 7> candidate = {score(n.X),
                                                   n.X[0],
                                                   n.X[1],
                                                   n.X[2],
                                                   static_cast<double>(n.dof[0]),
                                                   static_cast<double>(n.dof[1]),
                                                   static_cast<double>(n.dof[2])};
          if (better(candidate, best))
            best = candidate;
        }
      for (const auto &other : Utilities::MPI::all_gather(communicator, best))
        if (better(other, best))
          best = other;
      Node n;
      n.X = Point<3>(best[1], best[2], best[3]);
      for (unsigned int c = 0; c < 3; ++c)
        n.dof[c] = static_cast<types::global_dof_index>(best[4 + c]);
      return n;
    }
  } // namespace

  RigidBodyKinematics::RigidBodyKinematics(const DoFHandler<3>     &dofs,
                                           const Mapping<3>        &mapping,
                                           const IndexSet          &owned,
                                           const std::vector<Body> &bodies,
                                           const MPI_Comm           communicator)
      : followers(dofs.n_dofs())
      , all_rigid(dofs.n_dofs())
  {
    const FiniteElement<3>                     &fe = dofs.get_fe();
    std::map<types::global_dof_index, Point<3>> support;
    DoFTools::map_dofs_to_support_points(mapping, dofs, support);

    // Every DoF this rank sees, with the body of its cells: a DoF in cells of two bodies
    // would tie a rigid body to another without a joint.
    std::map<types::global_dof_index, types::material_id> body_of;
    std::vector<types::global_dof_index>                  indices(fe.n_dofs_per_cell());
    std::string                                           shared;
    for (const auto &cell : dofs.active_cell_iterators())
      {
        if (cell->is_artificial())
          continue;
        cell->get_dof_indices(indices);
        for (const auto i : indices)
          {
            const auto [it, inserted] = body_of.emplace(i, cell->material_id());
            if (!inserted && it->second != cell->material_id())
              for (const Body &b : bodies)
                if (b.id == it->second || b.id == cell->material_id())
                  shared = b.name;
          }
      }
    const bool any_shared = Utilities::MPI::max(shared.empty() ? 0 : 1, communicator) > 0;
    check_input(!any_shared,
                "the rigid body '" + (shared.empty() ? std::string("?") : shared) +
                    "' shares nodes with another body: a rigid body is a mesh of its own, "
                    "held to the others by joints");

    DynamicSparsityPattern pattern(owned);
    // Row i of T: (column, value) pairs.
    std::map<types::global_dof_index, std::vector<std::pair<types::global_dof_index, double>>> rows;
    std::vector<types::global_dof_index> local_followers;

    for (const Body &body : bodies)
      {
        // The body's nodes on this rank (keyed by the x DoF).
        std::map<types::global_dof_index, Node> nodes;
        for (const auto &cell : dofs.active_cell_iterators())
          {
            if (cell->is_artificial() || cell->material_id() != body.id)
              continue;
            cell->get_dof_indices(indices);
            for (unsigned int n = 0; n < fe.base_element(0).n_dofs_per_cell(); ++n)
              {
                Node node;
                for (unsigned int c = 0; c < 3; ++c)
                  node.dof[c] = indices[fe.component_to_system_index(c, n)];
                node.X = support.at(node.dof[0]);
                nodes.emplace(node.dof[0], node);
              }
          }
        std::vector<Node> list;
        for (const auto &[key, node] : nodes)
          list.push_back(node);

        // The farthest-point tetrahedron: a near one corner of the bounding box, b farthest
        // from a, c farthest from the line ab, d farthest from the plane abc.
        Point<3> low(1e300, 1e300, 1e300);
        for (const Node &n : list)
          for (unsigned int d = 0; d < 3; ++d)
            low[d] = std::min(low[d], n.X[d]);
        for (unsigned int d = 0; d < 3; ++d)
          low[d] = Utilities::MPI::min(low[d], communicator);
        const Node a = farthest(
            list, [&](const Point<3> &X) { return X.distance(low); }, communicator);
        const Node b = farthest(
            list, [&](const Point<3> &X) { return X.distance(a.X); }, communicator);
        const Tensor<1, 3> e_ab = (b.X - a.X) / std::max(b.X.distance(a.X), 1e-300);
        const Node         c    = farthest(
            list,
            [&](const Point<3> &X) { return cross_product_3d(X - a.X, e_ab).norm(); },
            communicator);
        Tensor<1, 3> normal = cross_product_3d(b.X - a.X, c.X - a.X);
        normal /= std::max(normal.norm(), 1e-300);
        const Node d = farthest(
            list, [&](const Point<3> &X) { return std::abs((X - a.X) * normal); }, communicator);
        const double size = b.X.distance(a.X);
        check_input(size > 0.0 && std::abs((d.X - a.X) * normal) > 1e-6 * size &&
                        cross_product_3d(c.X - a.X, e_ab).norm() > 1e-6 * size,
                    "the rigid body '" + body.name +
                        "': its nodes lie on one line or in one plane; a rigid body needs a "
                        "volume");

        const std::array<Node, 4> corner = {a, b, c, d};
        Frame                     frame;
        frame.id = body.id;
        for (unsigned int k = 0; k < 4; ++k)
          for (unsigned int comp = 0; comp < 3; ++comp)
            frame.masters[3 * k + comp] = static_cast<unsigned int>(corner[k].dof[comp]);

        // Barycentric coordinates: X = a + D mu, lambda = (1 - sum mu, mu); their gradients
        // are the rows of D^-1 (and minus their sum).
        Tensor<2, 3> D;
        for (unsigned int k = 0; k < 3; ++k)
          for (unsigned int r = 0; r < 3; ++r)
            D[r][k] = corner[k + 1].X[r] - a.X[r];
        const Tensor<2, 3> D_inverse = invert(D);
        for (unsigned int k = 0; k < 3; ++k)
          {
            frame.gradients[k + 1] = D_inverse[k];
            frame.gradients[0] -= D_inverse[k];
          }
        std::vector<types::global_dof_index> mine;
        for (const Node &n : list)
          for (unsigned int comp = 0; comp < 3; ++comp)
            if (owned.is_element(n.dof[comp]))
              mine.push_back(n.dof[comp]);
        frame.dofs = IndexSet(dofs.n_dofs());
        for (auto part : Utilities::MPI::all_gather(communicator, mine))
          {
            std::sort(part.begin(), part.end());
            frame.dofs.add_indices(part.begin(), part.end());
          }
        frame.dofs.compress();
        body_frames.push_back(frame);
        const auto is_master = [&](const types::global_dof_index i) {
          for (const Node &m : corner)
            if (std::find(m.dof.begin(), m.dof.end(), i) != m.dof.end())
              return true;
          return false;
        };
        for (const Node &n : list)
          {
            if (is_master(n.dof[0]))
              continue;
            const Tensor<1, 3>          mu     = D_inverse * (n.X - a.X);
            const std::array<double, 4> lambda = {1.0 - mu[0] - mu[1] - mu[2], mu[0], mu[1], mu[2]};
            for (unsigned int comp = 0; comp < 3; ++comp)
              {
                const auto i = n.dof[comp];
                if (!owned.is_element(i))
                  continue;
                local_followers.push_back(i);
                for (unsigned int k = 0; k < 4; ++k)
                  rows[i].emplace_back(corner[k].dof[comp], lambda[k]);
              }
          }
      }

    // T: the identity on every owned row, the masters' weights on the followers' rows.
    for (const auto i : owned)
      pattern.add(i, i);
    for (const auto &[i, entries] : rows)
      for (const auto &[j, value] : entries)
        pattern.add(i, j);
    transformation.reinit(owned, owned, pattern, communicator);
    for (const auto i : owned)
      transformation.set(i, i, 1.0);
    for (const auto &[i, entries] : rows)
      for (const auto &[j, value] : entries)
        transformation.set(i, j, value);
    transformation.compress(VectorOperation::insert);

    std::sort(local_followers.begin(), local_followers.end());
    local_followers.erase(std::unique(local_followers.begin(), local_followers.end()),
                          local_followers.end());
    owned_followers.assign(local_followers.begin(), local_followers.end());
    for (const auto &part : Utilities::MPI::all_gather(communicator, local_followers))
      followers.add_indices(part.begin(), part.end());
    followers.compress();
    for (const Frame &frame : body_frames)
      all_rigid.add_indices(frame.dofs);
    all_rigid.compress();
  }

  std::vector<unsigned int>
  RigidBodyKinematics::bodies_touched(const std::vector<unsigned int> &dofs) const
  {
    std::vector<unsigned int> touched;
    for (unsigned int b = 0; b < body_frames.size(); ++b)
      if (std::any_of(dofs.begin(), dofs.end(), [&](const unsigned int i) {
            return body_frames[b].dofs.is_element(i);
          }))
        touched.push_back(b);
    return touched;
  }

  std::array<double, 12>
  RigidBodyKinematics::master_values(const unsigned int b, const FieldVector &u) const
  {
    std::vector<double> mine(12, 0.0), all(12, 0.0);
    for (unsigned int k = 0; k < 12; ++k)
      if (u.in_local_range(body_frames[b].masters[k]))
        mine[k] = u(body_frames[b].masters[k]);
    Utilities::MPI::sum(mine, u.get_mpi_communicator(), all);
    std::array<double, 12> values;
    std::copy(all.begin(), all.end(), values.begin());
    return values;
  }

  void
  RigidBodyKinematics::zero_followers(FieldVector &r) const
  {
    for (const auto i : owned_followers)
      r(i) = 0.0;
  }

  void
  RigidBodyKinematics::expand(FieldVector &u) const
  {
    if (scratch.size() != u.size())
      scratch.reinit(u, true);
    scratch.copy_locally_owned_data_from(u);
    zero_followers(scratch);
    transformation.vmult(u, scratch);
  }

  void
  RigidBodyKinematics::condense(FieldVector &f) const
  {
    if (scratch.size() != f.size())
      scratch.reinit(f, true);
    scratch.copy_locally_owned_data_from(f);
    transformation.Tvmult(f, scratch);
    zero_followers(f);
  }

  std::unique_ptr<Epetra_CrsMatrix>
  RigidBodyKinematics::condense(const TrilinosWrappers::SparseMatrix &K) const
  {
    return transformed_matrix(transformation.trilinos_matrix(), K.trilinos_matrix());
  }
} // namespace flexmbd
