#include <deal.II/base/quadrature_lib.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/lac/lapack_full_matrix.h>

#include <flexmbd/rom/geometric_stiffness.h>
#include <flexmbd/rom/saddle_point_solver.h>

#include <algorithm>
#include <cmath>

namespace flexmbd
{
  using namespace dealii;

  namespace
  {
    /**
     * The six rigid motions r_j of a free body (translations, rotations about its centre of
     * mass X0) over its DoFs, their inertia fields M r_j, and inertia relief: the load minus
     * the rigid-body accelerations it would cause, f - sum_j c_j M r_j with
     * (r_i^T M r_j) c = r^T f, so that it has no rigid part.
     */
    struct RigidMotions
    {
      RigidMotions(const SparseMatrix<double>      &M,
                   const std::vector<unsigned int> &component,
                   const std::vector<Point<3>>     &position,
                   const std::vector<bool>         &excluded)
          : r(6, Vector<double>(M.m()))
          , Mr(6, Vector<double>(M.m()))
          , G(6, 6)
      {
        const unsigned int n_dofs = M.m();
        for (unsigned int d = 0; d < n_dofs; ++d)
          if (!excluded[d])
            r[component[d]][d] = 1.0;
        Vector<double> M1(n_dofs);
        for (unsigned int i = 0; i < 3; ++i)
          {
            M.vmult(M1, r[i]);
            double mi = 0.0;
            for (unsigned int d = 0; d < n_dofs; ++d)
              if (!excluded[d] && component[d] == i)
                {
                  mi += M1[d];
                  X0[i] += M1[d] * position[d][i];
                }
            X0[i] /= mi;
          }
        for (unsigned int d = 0; d < n_dofs; ++d)
          if (!excluded[d])
            {
              const unsigned int c = component[d];
              const Tensor<1, 3> x = Tensor<1, 3>(position[d]) - X0;
              for (unsigned int j = 0; j < 3; ++j)
                {
                  Tensor<1, 3> e_j;
                  e_j[j]      = 1.0;
                  r[3 + j][d] = cross_product_3d(e_j, x)[c];
                }
            }
        for (unsigned int j = 0; j < 6; ++j)
          M.vmult(Mr[j], r[j]);
        for (unsigned int i = 0; i < 6; ++i)
          for (unsigned int j = 0; j < 6; ++j)
            G(i, j) = r[i] * Mr[j];
        G.compute_lu_factorization();
      }

      /** @p f with inertia relief. */
      void
      relieve(Vector<double> &f) const
      {
        Vector<double> c(6);
        for (unsigned int j = 0; j < 6; ++j)
          c[j] = r[j] * f;
        G.solve(c);
        for (unsigned int j = 0; j < 6; ++j)
          f.add(-c[j], Mr[j]);
      }

      std::vector<Vector<double>> r, Mr;
      Tensor<1, 3>                X0;
      LAPACKFullMatrix<double>    G; ///< r_i^T M r_j, factorized
    };

    /** The unit loads of the cases and their names (GeometricStiffness::case_names): the six
     *  centrifugal loads M ((tr W I - W)(X - X0)), then six per interface. */
    std::vector<Vector<double>>
    unit_loads(const SparseMatrix<double>              &M,
               const std::vector<unsigned int>         &component,
               const std::vector<Point<3>>             &position,
               const std::vector<bool>                 &excluded,
               const Tensor<1, 3>                      &X0,
               const std::vector<InterfaceCoordinates> &interfaces,
               std::vector<std::string>                &names)
    {
      const unsigned int          n_dofs = M.m();
      std::vector<Vector<double>> loads;
      static const char          *pair_name[6] = {"xx", "yy", "zz", "xy", "xz", "yz"};
      static const unsigned int   pair_i[6] = {0, 1, 2, 0, 0, 1}, pair_j[6] = {0, 1, 2, 1, 2, 2};
      for (unsigned int p = 0; p < GeometricStiffness::n_centrifugal; ++p)
        {
          Tensor<2, 3> W;
          W[pair_i[p]][pair_j[p]] = 1.0; // e_i e_j^T + e_j e_i^T, or e_i e_i^T on the diagonal
          W[pair_j[p]][pair_i[p]] = 1.0;
          const double   trW      = trace(W);
          Vector<double> field(n_dofs), f(n_dofs);
          for (unsigned int d = 0; d < n_dofs; ++d)
            if (!excluded[d])
              {
                const unsigned int c = component[d];
                const Tensor<1, 3> x = Tensor<1, 3>(position[d]) - X0;
                field[d]             = trW * x[c] - (W * x)[c];
              }
          M.vmult(f, field);
          names.push_back(std::string("w_") + pair_name[p]);
          loads.push_back(std::move(f));
        }
      static const char *coordinate_name[6] = {"_Fx", "_Fy", "_Fz", "_Me", "_Mh", "_Mxi"};
      for (const auto &face : interfaces)
        for (unsigned int k = 0; k < 6; ++k)
          {
            Vector<double> f(n_dofs);
            for (const auto &[dof, w] : face.row(k))
              f[dof] += w;
            names.push_back(face.attachment().name() + coordinate_name[k]);
            loads.push_back(std::move(f));
          }
      return loads;
    }

    /** The static responses to @p loads with inertia relief: K u = P f, u mass-orthogonal to
     *  the rigid motions (their multipliers vanish: P f has no rigid part). */
    std::vector<Vector<double>>
    relieved_responses(const SparseMatrix<double> &K,
                       const std::vector<bool>    &excluded,
                       const RigidMotions         &rigid,
                       std::vector<Vector<double>> loads)
    {
      const unsigned int     n_dofs = K.m();
      std::vector<SparseRow> orthogonality(6);
      for (unsigned int j = 0; j < 6; ++j)
        {
          const double largest = rigid.Mr[j].linfty_norm();
          for (unsigned int d = 0; d < n_dofs; ++d)
            if (!excluded[d] && rigid.Mr[j][d] != 0.0)
              orthogonality[j].emplace_back(d, rigid.Mr[j][d] / largest);
        }
      // The other bodies' DoFs are left out of the factorization: the cases' responses are
      // unique (no degenerate pair to turn), and differ by round-off only.
      const SaddlePointSolver solver(
          K, orthogonality, excluded, SaddlePointSolver::Pattern::free_dofs);
      const Vector<double>        zero(6);
      std::vector<Vector<double>> u;
      for (auto &f : loads)
        {
          rigid.relieve(f);
          Vector<double> x;
          solver.solve(f, zero, x);
          u.push_back(std::move(x));
        }
      return u;
    }

    /** K_g,k over @p basis: the stresses sigma_k = C_0 : sym(grad u_k) of the cases against
     *  the basis fields' gradients, int sigma_k : (grad t_a^T grad t_b) dV over the body.
     *  Per cell, one matrix product per case: K_g,k += Z_k G^T, the rows of G the basis'
     *  gradients at the quadrature points (9 n_q entries), those of Z_k the same times
     *  JxW sigma_k. */
    std::vector<FullMatrix<double>>
    projected_geometric_stiffness(const SolidModel                  &solid,
                                  const types::material_id           body,
                                  const std::vector<Vector<double>> &u,
                                  const std::vector<Vector<double>> &basis)
    {
      const unsigned int              m = basis.size(), n_cases = u.size();
      std::vector<FullMatrix<double>> K_g(n_cases, FullMatrix<double>(m, m));
      const auto                     &fe = solid.dof_handler().get_fe();
      const QGauss<3>                 quadrature(fe.degree + 1);
      FEValues<3>                     fe_values(
          solid.reference_mapping(), fe, quadrature, update_gradients | update_JxW_values);
      const FEValuesExtractors::Vector       displacement(0);
      const unsigned int                     n_q = quadrature.size();
      const SymmetricTensor<4, 3>            C0  = solid.material(body).linear_elasticity_tensor();
      std::vector<std::vector<Tensor<2, 3>>> grad_t(m, std::vector<Tensor<2, 3>>(n_q));
      std::vector<Tensor<2, 3>>              grad_u(n_q);
      FullMatrix<double>                     G(m, 9 * n_q), Z(m, 9 * n_q);
      for (const auto &cell : solid.dof_handler().active_cell_iterators())
        {
          if (cell->material_id() != body)
            continue;
          fe_values.reinit(cell);
          for (unsigned int a = 0; a < m; ++a)
            {
              fe_values[displacement].get_function_gradients(basis[a], grad_t[a]);
              for (unsigned int q = 0; q < n_q; ++q)
                grad_t[a][q].unroll(&G(a, 9 * q), &G(a, 9 * q) + 9);
            }
          for (unsigned int k = 0; k < n_cases; ++k)
            {
              fe_values[displacement].get_function_gradients(u[k], grad_u);
              for (unsigned int q = 0; q < n_q; ++q)
                {
                  // (grad t)_mi = d t_m / d x_i; the entry is sum_m (grad t_a sigma grad
                  // t_b^T)_mm, the sum over m and j of (grad t_a sigma)_mj (grad t_b)_mj.
                  const Tensor<2, 3> s(fe_values.JxW(q) * (C0 * symmetrize(grad_u[q])));
                  for (unsigned int a = 0; a < m; ++a)
                    {
                      const Tensor<2, 3> Za = grad_t[a][q] * s;
                      Za.unroll(&Z(a, 9 * q), &Z(a, 9 * q) + 9);
                    }
                }
              Z.mTmult(K_g[k], G, true);
            }
        }
      // Symmetric up to round-off: made exactly so.
      for (auto &Kk : K_g)
        for (unsigned int a = 0; a < m; ++a)
          for (unsigned int b = 0; b < a; ++b)
            Kk(a, b) = Kk(b, a) = 0.5 * (Kk(a, b) + Kk(b, a));
      return K_g;
    }
  } // namespace

  GeometricStiffness::GeometricStiffness(const SolidModel                        &solid,
                                         const types::material_id                 body,
                                         const SparseMatrix<double>              &K,
                                         const std::vector<bool>                 &excluded,
                                         const std::vector<InterfaceCoordinates> &interfaces,
                                         const std::vector<Vector<double>>       &basis)
  {
    const SparseMatrix<double> &M      = solid.serial_mass();
    const auto                  layout = solid.nodal_layout();
    const RigidMotions          rigid(M, layout.component, layout.position, excluded);
    u = relieved_responses(
        K,
        excluded,
        rigid,
        unit_loads(M, layout.component, layout.position, excluded, rigid.X0, interfaces, names));
    K_g = projected_geometric_stiffness(solid, body, u, basis);
  }
} // namespace flexmbd
