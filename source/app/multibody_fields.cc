#include <flexmbd/app/multibody_fields.h>

#include <map>

namespace flexmbd
{
  MultibodyFields::MultibodyFields(const MultibodySystem                          &system,
                                   const std::vector<unsigned int>                &body_of_dof,
                                   const std::vector<unsigned int>                &component,
                                   const std::vector<unsigned int>                &x_dof,
                                   const std::vector<dealii::Point<3>>            &support,
                                   const std::vector<std::vector<Vector<double>>> &modes)
      : system(system)
      , modes(modes)
      , n_dofs(component.size())
  {
    std::map<unsigned int, unsigned int> node_of; // x DoF -> node
    for (unsigned int d = 0; d < n_dofs; ++d)
      {
        const auto [it, added] = node_of.emplace(x_dof[d], nodes.size());
        if (added)
          nodes.push_back({body_of_dof[d], {{0, 0, 0}}, Tensor<1, 3>(support[d])});
        nodes[it->second].dofs[component[d]] = d;
      }
  }

  void
  MultibodyFields::evaluate(const MultibodyState &s, Vector<double> &u, Vector<double> &v) const
  {
    u.reinit(n_dofs);
    v.reinit(n_dofs);
    const auto &bodies = system.bodies();
    for (const auto &node : nodes)
      {
        const unsigned int b = node.body, o = system.offset(b);
        const auto        &pose  = s.q[b];
        Tensor<1, 3>       local = node.X - bodies[b].origin(), rate, omega, Rdot;
        for (unsigned int k = 0; k < modes[b].size(); ++k)
          for (unsigned int i = 0; i < 3; ++i)
            {
              const double phi = modes[b][k][node.dofs[i]];
              local[i] += phi * pose.eta[k];
              rate[i] += phi * s.v[o + 6 + k];
            }
        for (unsigned int i = 0; i < 3; ++i)
          {
            omega[i] = s.v[o + 3 + i];
            Rdot[i]  = s.v[o + i];
          }
        const Tensor<1, 3> x  = pose.R + pose.A * local;
        const Tensor<1, 3> xd = Rdot + pose.A * (cross_product_3d(omega, local) + rate);
        for (unsigned int i = 0; i < 3; ++i)
          {
            u[node.dofs[i]] = x[i] - node.X[i];
            v[node.dofs[i]] = xd[i];
          }
      }
  }
} // namespace flexmbd
