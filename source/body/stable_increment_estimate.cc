#include <deal.II/fe/fe_values.h>
#include <deal.II/lac/full_matrix.h>
#include <deal.II/lac/lapack_full_matrix.h>
#include <deal.II/lac/utilities.h>
#include <deal.II/lac/vector_memory.h>

#include <flexmbd/body/owned_cells.h>
#include <flexmbd/body/stable_increment_estimate.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace flexmbd
{
  using namespace dealii;

  StableIncrementEstimate::StableIncrementEstimate(const DofLayout &layout, const SolidMass &mass)
      : layout(layout)
      , mass(mass)
  {
  }

  void
  StableIncrementEstimate::compute_element_frequencies(
      const FiniteElement<3>                               &fe,
      const Mapping<3>                                     &mapping,
      const Quadrature<3>                                  &quadrature,
      const std::map<types::material_id, const Material *> &materials)
  {
    const DoFHandler<3> &dofs = layout.dof_handler();
    FEValues<3>          fe_values(mapping, fe, quadrature, update_gradients | update_JxW_values);
    const unsigned int   n_local = fe.n_dofs_per_cell();
    LAPACKFullMatrix<double>           scaled(n_local, n_local);
    std::vector<SymmetricTensor<2, 3>> B(n_local);
    cell_frequency_squared.assign(dofs.get_triangulation().n_active_cells(), 0.0);
    for (const auto &cell : owned_cells(dofs))
      {
        fe_values.reinit(cell);
        const SymmetricTensor<4, 3> C =
            materials.at(cell->material_id())->linear_elasticity_tensor();
        FullMatrix<double> K(n_local, n_local);
        for (unsigned int q = 0; q < quadrature.size(); ++q)
          {
            for (unsigned int i = 0; i < n_local; ++i)
              {
                Tensor<2, 3> G;
                G[fe.system_to_component_index(i).first] = fe_values.shape_grad(i, q);
                B[i]                                     = symmetrize(G);
              }
            for (unsigned int i = 0; i < n_local; ++i)
              {
                const SymmetricTensor<2, 3> CB = C * B[i];
                for (unsigned int j = 0; j < n_local; ++j)
                  K(i, j) += (CB * B[j]) * fe_values.JxW(q);
              }
          }
        const dealii::Vector<double> &m = mass.cell_lumped(cell->active_cell_index());
        for (unsigned int i = 0; i < n_local; ++i)
          for (unsigned int j = 0; j < n_local; ++j)
            scaled(i, j) = K(i, j) / std::sqrt(m[i] * m[j]);
        dealii::Vector<double> eigenvalues;
        FullMatrix<double>     eigenvectors;
        scaled.compute_eigenvalues_symmetric(
            -1.0, std::numeric_limits<double>::max(), 0.0, eigenvalues, eigenvectors);
        cell_frequency_squared[cell->active_cell_index()] =
            *std::max_element(eigenvalues.begin(), eigenvalues.end());
      }
  }

  double
  StableIncrementEstimate::largest_element_frequency_squared() const
  {
    const std::vector<double> &scale   = mass.cell_scale();
    double                     largest = 0.0;
    for (unsigned int k = 0; k < cell_frequency_squared.size(); ++k)
      largest = std::max(largest, cell_frequency_squared[k] / scale[k]);
    return Utilities::MPI::max(largest, layout.communicator());
  }

  double
  StableIncrementEstimate::largest_eigenvalue(const Operator &A) const
  {
    const unsigned int lanczos_steps = 40;
    // The operator D^-1/2 A D^-1/2 over the free DoFs: similar to M_L^-1 A, and symmetric.
    struct ScaledOperator
    {
      const Operator     &A;
      FieldVector         inverse_sqrt_mass;
      mutable FieldVector scaled;
      void
      vmult(FieldVector &dst, const FieldVector &src) const
      {
        scaled = src;
        scaled.scale(inverse_sqrt_mass);
        A(dst, scaled);
        dst.scale(inverse_sqrt_mass);
      }
    };
    const auto        &partitioner = layout.partitioner();
    const auto        &prescribed  = layout.prescribed_flags();
    const FieldVector &lumped      = mass.lumped();
    ScaledOperator     op{A, FieldVector(partitioner), FieldVector(partitioner)};
    FieldVector        start(partitioner);
    const auto         first = partitioner->local_range().first;
    for (unsigned int k = 0; k < partitioner->locally_owned_size(); ++k)
      if (!prescribed[k])
        {
          op.inverse_sqrt_mass.local_element(k) = 1.0 / std::sqrt(lumped.local_element(k));
          // A fixed pseudo-random start, so runs repeat exactly (by the global DoF index).
          const double i         = static_cast<double>(first + k);
          start.local_element(k) = 1.0 + 0.5 * std::sin(12.9898 * i + 78.233);
        }
    GrowingVectorMemory<FieldVector> memory;
    std::vector<double>              ritz_values;
    const double                     bound = Utilities::LinearAlgebra::lanczos_largest_eigenvalue(
        op, start, lanczos_steps, memory, &ritz_values);
    // The largest Ritz value: it converges from below, to 1e-6 in 40 steps on these models
    // (tests/unit/explicit_operator.cc), while the bound above it is 10-25 % loose. The
    // safety factor covers the gap.
    (void)bound;
    return ritz_values.back();
  }
} // namespace flexmbd
