#include <deal.II/base/mpi.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe.h>

#include <flexmbd/body/body_rotations.h>

#include <cmath>
#include <map>
#include <set>

namespace flexmbd
{
  using namespace dealii;

  Tensor<2, 3>
  orthogonal_factor(const Tensor<2, 3> &H)
  {
    if (!(determinant(H) > 0.0))
      return unit_symmetric_tensor<3>(); // no proper rotation fits: leave vectors as they are
    Tensor<2, 3> R = H;
    for (unsigned int k = 0; k < 50; ++k)
      {
        const Tensor<2, 3> R_inverse = invert(R);
        const double       gamma     = std::sqrt(R_inverse.norm() / R.norm());
        const Tensor<2, 3> next      = 0.5 * (gamma * R + (1.0 / gamma) * transpose(R_inverse));
        const double       change    = (next - R).norm();
        R                            = next;
        if (change <= 1e-15 * std::sqrt(3.0))
          break;
      }
    return R;
  }

  BodyRotations::BodyRotations(const DoFHandler<3> &dofs, const Mapping<3> &mapping)
      : communicator(dofs.get_communicator())
  {
    const FiniteElement<3>                     &fe    = dofs.get_fe();
    const IndexSet                             &owned = dofs.locally_owned_dofs();
    std::map<types::global_dof_index, Point<3>> support;
    DoFTools::map_dofs_to_support_points(mapping, dofs, support);

    // The bodies, numbered in the order of their material ids on every rank alike (a rank's
    // cells of a distributed mesh need not hold every body).
    std::set<unsigned int> local_ids;
    for (const auto &cell : dofs.active_cell_iterators())
      if (!cell->is_artificial())
        local_ids.insert(cell->material_id());
    const std::set<unsigned int> ids = Utilities::MPI::compute_set_union(local_ids, communicator);
    unsigned int                 n   = 0;
    for (const unsigned int id : ids)
      body_index.emplace(static_cast<types::material_id>(id), n++);

    std::map<types::global_dof_index, Node> owned_nodes; // keyed by the x DoF
    std::vector<types::global_dof_index>    indices(fe.n_dofs_per_cell());
    const types::global_dof_index           first = owned.n_elements() > 0 ? *owned.begin() : 0;
    for (const auto &cell : dofs.active_cell_iterators())
      {
        if (cell->is_artificial())
          continue;
        cell->get_dof_indices(indices);
        for (unsigned int base = 0; base < fe.base_element(0).n_dofs_per_cell(); ++base)
          {
            const auto x_dof = indices[fe.component_to_system_index(0, base)];
            if (!owned.is_element(x_dof) || owned_nodes.count(x_dof) > 0)
              continue;
            Node node;
            for (unsigned int c = 0; c < 3; ++c)
              node.local[c] = indices[fe.component_to_system_index(c, base)] - first;
            node.body = body_index.at(cell->material_id());
            node.X    = support.at(x_dof);
            owned_nodes.emplace(x_dof, node);
          }
      }
    nodes.reserve(owned_nodes.size());
    for (const auto &[dof, node] : owned_nodes)
      nodes.push_back(node);

    // Xbar_b over all ranks' nodes.
    std::vector<double> sums(4 * n, 0.0);
    for (const Node &node : nodes)
      {
        for (unsigned int d = 0; d < 3; ++d)
          sums[4 * node.body + d] += node.X[d];
        sums[4 * node.body + 3] += 1.0;
      }
    Utilities::MPI::sum(sums, communicator, sums);
    mean_position.resize(n);
    for (unsigned int b = 0; b < n; ++b)
      for (unsigned int d = 0; d < 3; ++d)
        mean_position[b][d] = sums[4 * b + d] / std::max(sums[4 * b + 3], 1.0);
  }

  std::vector<Tensor<2, 3>>
  BodyRotations::rotations(const FieldVector &u) const
  {
    const unsigned int  n = n_bodies();
    std::vector<double> H(9 * n, 0.0);
    for (const Node &node : nodes)
      {
        const Tensor<1, 3> arm = node.X - mean_position[node.body];
        for (unsigned int i = 0; i < 3; ++i)
          {
            const double x = node.X[i] + u.local_element(node.local[i]);
            for (unsigned int j = 0; j < 3; ++j)
              H[9 * node.body + 3 * i + j] += x * arm[j];
          }
      }
    Utilities::MPI::sum(H, communicator, H);
    std::vector<Tensor<2, 3>> R(n);
    for (unsigned int b = 0; b < n; ++b)
      {
        Tensor<2, 3> Hb;
        for (unsigned int i = 0; i < 3; ++i)
          for (unsigned int j = 0; j < 3; ++j)
            Hb[i][j] = H[9 * b + 3 * i + j];
        R[b] = orthogonal_factor(Hb);
      }
    return R;
  }

  void
  BodyRotations::turn(const std::vector<Tensor<2, 3>> &Q,
                      FieldVector                     &w,
                      const bool                       transpose) const
  {
    for (const Node &node : nodes)
      {
        const Tensor<2, 3> &q = Q[node.body];
        Tensor<1, 3>        v, turned;
        for (unsigned int c = 0; c < 3; ++c)
          v[c] = w.local_element(node.local[c]);
        turned = transpose ? dealii::transpose(q) * v : q * v;
        for (unsigned int c = 0; c < 3; ++c)
          w.local_element(node.local[c]) = turned[c];
      }
  }
} // namespace flexmbd
