#include <deal.II/base/mpi.h>
#include <deal.II/fe/fe.h>

#include <flexmbd/body/corotated_tangent.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>

namespace flexmbd
{
  using namespace dealii;

  namespace
  {
    /** One body's side of a penalty row: its nodes (by x DoF) and weights. */
    struct Side
    {
      unsigned int                                 body;
      std::vector<std::pair<unsigned int, double>> weights;

      bool
      same_as(const Side &other) const
      {
        if (body != other.body || weights.size() != other.weights.size())
          return false;
        double largest = 0.0;
        for (const auto &[node, w] : weights)
          largest = std::max(largest, std::abs(w));
        for (unsigned int i = 0; i < weights.size(); ++i)
          if (weights[i].first != other.weights[i].first ||
              std::abs(weights[i].second - other.weights[i].second) > 1e-13 * largest)
            return false;
        return true;
      }
    };
  } // namespace

  CorotatedTangent::CorotatedTangent(const DoFHandler<3>                                &dofs,
                                     const Mapping<3>                                   &mapping,
                                     const std::vector<std::shared_ptr<const Coupling>> &couplings,
                                     const FieldVector                                  &layout,
                                     Solve                                               solve,
                                     std::function<void(FieldVector &)> zero_prescribed_,
                                     std::function<void(FieldVector &)> to_coordinates)
      : rotations(dofs, mapping)
      , solve_kept(std::move(solve))
      , zero_prescribed(std::move(zero_prescribed_))
  {
    turned_residual.reinit(layout);

    // Per DoF of the couplings' rows: its component, its node (the x DoF), its body, and its
    // node's three DoFs. A rank knows them from its own cells; the rows are the same on every
    // rank (the attachments are), so one maximum over the ranks gives every rank all of them.
    std::map<unsigned int, unsigned int> row_dof_index;
    for (const auto &coupling : couplings)
      for (const auto &row : coupling->penalty_rows())
        for (const auto &[dof, coefficient] : row.entries)
          row_dof_index.emplace(dof, 0);
    unsigned int count = 0;
    for (auto &[dof, index] : row_dof_index)
      index = count++;
    constexpr unsigned int    fields = 6; // component, node, body, x, y, z DoFs (all + 1)
    std::vector<unsigned int> table(fields * count, 0);
    const FiniteElement<3>   &fe = dofs.get_fe();
    std::vector<types::global_dof_index> indices(fe.n_dofs_per_cell());
    for (const auto &cell : dofs.active_cell_iterators())
      {
        if (cell->is_artificial())
          continue;
        cell->get_dof_indices(indices);
        const unsigned int b = rotations.body_of(cell->material_id());
        for (unsigned int base = 0; base < fe.base_element(0).n_dofs_per_cell(); ++base)
          for (unsigned int c = 0; c < 3; ++c)
            {
              const auto found = row_dof_index.find(indices[fe.component_to_system_index(c, base)]);
              if (found == row_dof_index.end())
                continue;
              unsigned int *entry = &table[fields * found->second];
              entry[0]            = c + 1;
              entry[1]            = indices[fe.component_to_system_index(0, base)] + 1;
              entry[2]            = b + 1;
              for (unsigned int d = 0; d < 3; ++d)
                entry[3 + d] = indices[fe.component_to_system_index(d, base)] + 1;
            }
      }
    Utilities::MPI::max(table, layout.get_mpi_communicator(), table);
    const auto field_of = [&](const unsigned int dof, const unsigned int field) {
      return table[fields * row_dof_index.at(dof) + field] - 1;
    };
    std::map<unsigned int, std::array<unsigned int, 3>> node_dofs;
    for (const auto &[dof, index] : row_dof_index)
      node_dofs[field_of(dof, 1)] = {field_of(dof, 3), field_of(dof, 4), field_of(dof, 5)};
    const auto component = [&](const unsigned int dof) { return field_of(dof, 0); };
    const auto node      = [&](const unsigned int dof) { return field_of(dof, 1); };
    const auto body      = [&](const unsigned int dof) { return field_of(dof, 2); };

    // The sides of the rows that tie two bodies; each distinct side gives three columns.
    std::vector<Side>                                         sides;
    std::vector<std::pair<std::vector<unsigned int>, double>> row_columns;
    for (const auto &coupling : couplings)
      for (const auto &row : coupling->penalty_rows())
        {
          if (row.entries.empty())
            continue;
          const unsigned int c = component(row.entries.front().first);
          std::map<unsigned int, std::vector<std::pair<unsigned int, double>>> by_body;
          bool                                                                 one_component = true;
          for (const auto &[dof, coefficient] : row.entries)
            {
              one_component = one_component && component(dof) == c;
              by_body[body(dof)].emplace_back(node(dof), coefficient);
            }
          if (!one_component || by_body.size() < 2)
            continue; // a tie to the ground turns with its one body
          std::vector<unsigned int> columns;
          for (auto &[b, weights] : by_body)
            {
              std::sort(weights.begin(), weights.end());
              const Side   side{b, weights};
              unsigned int s = 0;
              while (s < sides.size() && !sides[s].same_as(side))
                ++s;
              if (s == sides.size())
                sides.push_back(side);
              columns.push_back(3 * s + c);
            }
          row_columns.emplace_back(columns, row.kappa);
        }

    const unsigned int m = 3 * sides.size();
    A.reinit(m, m);
    for (const auto &[columns, kappa] : row_columns)
      for (const unsigned int p : columns)
        for (const unsigned int q : columns)
          A(p, q) += kappa;

    V.resize(m);
    solved_columns.resize(m);
    column_body.resize(m);
    column_entries.resize(m);
    for (unsigned int s = 0; s < sides.size(); ++s)
      for (unsigned int c = 0; c < 3; ++c)
        {
          const unsigned int p = 3 * s + c;
          V[p].reinit(layout);
          for (const auto &[x, w] : sides[s].weights)
            {
              const unsigned int i = node_dofs.at(x)[c];
              if (V[p].in_local_range(i))
                V[p](i) = w;
            }
          if (to_coordinates)
            to_coordinates(V[p]); // Q V = V D still: a rigid body's masters turn as its nodes
          zero_prescribed(V[p]);
          for (unsigned int k = 0; k < V[p].locally_owned_size(); ++k)
            if (V[p].local_element(k) != 0.0)
              column_entries[p].emplace_back(k, V[p].local_element(k));
          column_body[p] = sides[s].body;
          solved_columns[p].reinit(layout);
        }
  }

  std::vector<double>
  CorotatedTangent::column_products(const FieldVector &w) const
  {
    std::vector<double> products(V.size(), 0.0);
    for (unsigned int p = 0; p < V.size(); ++p)
      for (const auto &[i, value] : column_entries[p])
        products[p] += value * w.local_element(i);
    Utilities::MPI::sum(products, w.get_mpi_communicator(), products);
    return products;
  }

  void
  CorotatedTangent::turn(const FieldVector &u_tangent, const FieldVector &u)
  {
    const std::vector<Tensor<2, 3>> R_tangent = rotations.rotations(u_tangent);
    Q                                         = rotations.rotations(u);
    for (unsigned int b = 0; b < Q.size(); ++b)
      Q[b] = Q[b] * transpose(R_tangent[b]);

    const unsigned int m = V.size();
    if (m == 0)
      return;
    if (!have_solved_columns)
      {
        // Z = K_0^-1 V and V^T Z, once per factorization.
        for (unsigned int p = 0; p < m; ++p)
          {
            solved_columns[p] = 0.0;
            solve_kept(solved_columns[p], V[p]);
          }
        columns_solved.reinit(m, m);
        for (unsigned int q = 0; q < m; ++q)
          {
            const std::vector<double> column = column_products(solved_columns[q]);
            for (unsigned int p = 0; p < m; ++p)
              columns_solved(p, q) = column[p];
          }
        have_solved_columns = true;
      }

    // D: Q V = V D, the 3 x 3 block of a side's columns its body's turn; C = A - D A D^T.
    D.reinit(m, m);
    for (unsigned int s = 0; s < m / 3; ++s)
      for (unsigned int i = 0; i < 3; ++i)
        for (unsigned int j = 0; j < 3; ++j)
          D(3 * s + i, 3 * s + j) = Q[column_body[3 * s]][i][j];
    FullMatrix<double> DA(m, m), DAD(m, m);
    D.mmult(DA, A);
    DA.mTmult(DAD, D);
    C = A;
    C.add(-1.0, DAD);

    // (I + C V^T Y)^-1 with V^T Y = V^T Q Z D^T = D (V^T Z) D^T (Q^T V = V D^T).
    FullMatrix<double> DW(m, m), VtY(m, m), S(m, m);
    D.mmult(DW, columns_solved);
    DW.mTmult(VtY, D);
    C.mmult(S, VtY);
    for (unsigned int p = 0; p < m; ++p)
      S(p, p) += 1.0;
    capacitance_inverse.reinit(m, m);
    capacitance_inverse.invert(S);
  }

  void
  CorotatedTangent::solve(FieldVector &z, const FieldVector &r)
  {
    // z' = K_0^-1 Q^T r in K_0's frame; P^-1 r = Q z'.
    turned_residual = r;
    rotations.turn(Q, turned_residual, true);
    zero_prescribed(turned_residual);
    z = 0.0;
    solve_kept(z, turned_residual);

    // Woodbury, still in K_0's frame: V^T P^-1 r = D V^T z', and Y x = Q Z D^T x, so
    // K^-1 r = Q (z' - Z D^T x) with x = (I + C V^T Y)^-1 C D V^T z'.
    const unsigned int m = V.size();
    if (m > 0)
      {
        const std::vector<double> Vz = column_products(z);
        Vector<double>            t(m), Dt(m), CDt(m), x(m), y(m);
        std::copy(Vz.begin(), Vz.end(), t.begin());
        D.vmult(Dt, t);
        C.vmult(CDt, Dt);
        capacitance_inverse.vmult(x, CDt);
        D.Tvmult(y, x);
        for (unsigned int q = 0; q < m; ++q)
          z.add(-y(q), solved_columns[q]);
      }
    rotations.turn(Q, z, false);
    zero_prescribed(z);
  }
} // namespace flexmbd
