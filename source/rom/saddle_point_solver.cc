#include <deal.II/lac/dynamic_sparsity_pattern.h>

#include <flexmbd/rom/saddle_point_solver.h>

#include <cmath>

namespace flexmbd
{
  using namespace dealii;

  SaddlePointSolver::SaddlePointSolver(const SparseMatrix<double>   &A,
                                       const std::vector<SparseRow> &constraints,
                                       const std::vector<bool>      &excluded,
                                       const Pattern                 structure)
      : n(A.m())
      , n_constraints(constraints.size())
      , excluded(excluded)
  {
    const unsigned int     N = n + n_constraints;
    DynamicSparsityPattern dsp(N, N);
    const bool             whole = structure == Pattern::whole;
    for (unsigned int i = 0; i < n; ++i)
      if (whole || !excluded[i])
        {
          for (auto e = A.begin(i); e != A.end(i); ++e)
            if (whole || !excluded[e->column()])
              dsp.add(i, e->column());
        }
      else
        dsp.add(i, i);
    for (unsigned int k = 0; k < n_constraints; ++k)
      for (const auto &[dof, w] : constraints[k])
        if (whole || !excluded[dof])
          {
            dsp.add(n + k, dof);
            dsp.add(dof, n + k);
          }
    pattern.copy_from(dsp);
    matrix.reinit(pattern);
    double scale = 0.0;
    for (unsigned int i = 0; i < n; ++i)
      scale = std::max(scale, std::abs(A.diag_element(i)));
    for (unsigned int i = 0; i < n; ++i)
      for (auto e = A.begin(i); e != A.end(i); ++e)
        if (!excluded[i] && !excluded[e->column()])
          matrix.set(i, e->column(), e->value());
    for (unsigned int i = 0; i < n; ++i)
      if (excluded[i])
        matrix.set(i, i, scale);
    // Constraint rows scaled like the matrix, so that UMFPACK's pivoting sees one scale.
    for (unsigned int k = 0; k < n_constraints; ++k)
      for (const auto &[dof, w] : constraints[k])
        if (!excluded[dof])
          {
            matrix.add(n + k, dof, scale * w);
            matrix.add(dof, n + k, scale * w);
          }
    factorization.initialize(matrix);
    // Keep the constraint scale: mu and g are scaled back in solve().
    this->scale = scale;
  }

  void
  SaddlePointSolver::solve(const Vector<double> &f,
                           const Vector<double> &g,
                           Vector<double>       &x,
                           Vector<double>       *mu) const
  {
    Vector<double> rhs(n + n_constraints);
    for (unsigned int i = 0; i < n; ++i)
      rhs[i] = excluded[i] ? 0.0 : f[i];
    for (unsigned int k = 0; k < n_constraints && k < g.size(); ++k)
      rhs[n + k] = scale * g[k];
    factorization.solve(rhs);
    x.reinit(n);
    for (unsigned int i = 0; i < n; ++i)
      x[i] = rhs[i];
    if (mu)
      {
        mu->reinit(n_constraints);
        for (unsigned int k = 0; k < n_constraints; ++k)
          (*mu)[k] = scale * rhs[n + k];
      }
  }

  void
  SaddlePointSolver::vmult(Vector<double> &x, const Vector<double> &f) const
  {
    solve(f, Vector<double>(), x);
  }
} // namespace flexmbd
