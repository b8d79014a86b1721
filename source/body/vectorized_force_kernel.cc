#include <deal.II/base/polynomial.h>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_tools.h>
#include <deal.II/fe/fe_values.h>

#include <flexmbd/body/vectorized_force_kernel.h>
#include <flexmbd/materials/neo_hooke.h>
#include <flexmbd/materials/st_venant_kirchhoff.h>

#include <algorithm>
#include <limits>

#include "force_sweep_paths.h"

namespace flexmbd
{
  using namespace dealii;

  bool
  VectorizedForceKernel::takes(const std::map<types::material_id, const Material *> &materials)
  {
    for (const auto &[id, m] : materials)
      if (dynamic_cast<const StVenantKirchhoff *>(m) == nullptr &&
          dynamic_cast<const NeoHooke *>(m) == nullptr)
        return false;
    return true;
  }

  VectorizedForceKernel::VectorizedForceKernel(
      const Mapping<3>                                     &mapping,
      const DoFHandler<3>                                  &dofs,
      const unsigned int                                    degree,
      const std::map<types::material_id, const Material *> &materials,
      const Utilities::MPI::Partitioner                    &layout,
      const ForceKernelPath                                 path,
      const double                                          stiffness_damping,
      const double                                          linear_bulk_viscosity)
  {
    switch (path)
      {
        case ForceKernelPath::sse2:
          function = force_sweep_sse2::sweep_2_lanes;
          break;
#if FLEXMBD_X86_KERNELS
        case ForceKernelPath::avx2:
          function = force_sweep_avx2::sweep_4_lanes;
          break;
        case ForceKernelPath::avx2_8_lanes:
          function = force_sweep_avx2::sweep_8_lanes;
          break;
        case ForceKernelPath::avx512:
          function = force_sweep_avx512::sweep_8_lanes;
          break;
#endif
        default:
          AssertThrow(false, ExcMessage("not a vectorized force kernel path"));
      }
    const unsigned int W = force_kernel_lanes(path), n = degree + 1, n3 = n * n * n;

    // 1D: the element's Lagrange basis (FE_Q's nodes, lexicographic) at the Gauss points, and
    // the derivative of the Lagrange basis through the Gauss points at the Gauss points.
    const QGauss<1>                 gauss(n);
    const FE_Q<1>                   fe_1d(degree);
    const std::vector<unsigned int> lexicographic_1d =
        FETools::lexicographic_to_hierarchic_numbering<1>(degree);
    const auto collocation = Polynomials::generate_complete_Lagrange_basis(gauss.get_points());
    shape_values.resize(n * n);
    collocation_gradients.resize(n * n);
    for (unsigned int q = 0; q < n; ++q)
      for (unsigned int i = 0; i < n; ++i)
        {
          shape_values[q * n + i] = fe_1d.shape_value(lexicographic_1d[i], gauss.point(q));
          std::vector<double> value_and_derivative(2);
          collocation[i].value(gauss.point(q)[0], value_and_derivative);
          collocation_gradients[q * n + i] = value_and_derivative[1];
        }

    // This rank's cells, St. Venant-Kirchhoff before neo-Hookean (a batch has one model);
    // those of bodies without a material here are left out.
    std::vector<typename DoFHandler<3>::active_cell_iterator> cells[2];
    for (const auto &cell : dofs.active_cell_iterators())
      if (cell->is_locally_owned() && materials.count(cell->material_id()) > 0)
        {
          const bool neo = dynamic_cast<const NeoHooke *>(materials.at(cell->material_id()));
          cells[neo ? 1 : 0].push_back(cell);
        }
    std::vector<std::pair<unsigned char, std::vector<typename DoFHandler<3>::active_cell_iterator>>>
        batches;
    for (unsigned int model = 0; model < 2; ++model)
      for (unsigned int first = 0; first < cells[model].size(); first += W)
        batches.emplace_back(
            model,
            std::vector<typename DoFHandler<3>::active_cell_iterator>(
                cells[model].begin() + first,
                cells[model].begin() + std::min<std::size_t>(first + W, cells[model].size())));

    const unsigned int n_batches = batches.size();
    dof_indices.resize(std::size_t(n_batches) * 3 * n3 * W);
    geometry.resize(std::size_t(n_batches) * n3 * 10 * W);
    material_lanes.resize(std::size_t(n_batches) * 5 * W);
    neo_hookean.resize(n_batches);

    const FiniteElement<3>         &fe = dofs.get_fe();
    const std::vector<unsigned int> lexicographic =
        FETools::lexicographic_to_hierarchic_numbering<3>(degree);
    FEValues<3> fe_values(mapping, fe, QGauss<3>(n), update_inverse_jacobians | update_JxW_values);
    std::vector<types::global_dof_index> cell_dofs(fe.n_dofs_per_cell());
    for (unsigned int b = 0; b < n_batches; ++b)
      {
        neo_hookean[b] = batches[b].first;
        for (unsigned int lane = 0; lane < W; ++lane)
          {
            // Unused lanes repeat the first cell with zero weight: they add nothing.
            const bool  used = lane < batches[b].second.size();
            const auto &cell = batches[b].second[used ? lane : 0];
            cell->get_dof_indices(cell_dofs);
            for (unsigned int c = 0; c < 3; ++c)
              for (unsigned int node = 0; node < n3; ++node)
                dof_indices[(std::size_t(b) * 3 * n3 + c * n3 + node) * W + lane] =
                    layout.global_to_local(
                        cell_dofs[fe.component_to_system_index(c, lexicographic[node])]);
            fe_values.reinit(cell);
            for (unsigned int q = 0; q < n3; ++q)
              {
                double *g = &geometry[(std::size_t(b) * n3 + q) * 10 * W + lane];
                for (unsigned int k = 0; k < 9; ++k)
                  g[k * W] = fe_values.inverse_jacobian(q)[k / 3][k % 3];
                g[9 * W] = used ? fe_values.JxW(q) : 0.0;
              }
            const Material *mat      = materials.at(cell->material_id());
            double          shortest = std::numeric_limits<double>::max();
            for (unsigned int l = 0; l < cell->n_lines(); ++l)
              shortest = std::min(shortest, cell->line(l)->diameter());
            const double constants[5] = {mat->lambda(),
                                         mat->mu(),
                                         mat->density(),
                                         mat->dilatational_wave_speed(),
                                         shortest / degree};
            for (unsigned int k = 0; k < 5; ++k)
              material_lanes[(std::size_t(b) * 5 + k) * W + lane] = constants[k];
          }
      }

    data.n_1d                  = n;
    data.n_batches             = n_batches;
    data.shape_values          = shape_values.data();
    data.collocation_gradients = collocation_gradients.data();
    data.dof_indices           = dof_indices.data();
    data.geometry              = geometry.data();
    data.materials             = material_lanes.data();
    data.neo_hookean           = neo_hookean.data();
    data.beta_R                = stiffness_damping;
    data.b1                    = linear_bulk_viscosity;
    data.b2                    = 0.0;
    data.with_damping          = stiffness_damping != 0.0;
    data.with_bulk             = linear_bulk_viscosity != 0.0;
  }

  void
  VectorizedForceKernel::sweep(const unsigned int first,
                               const unsigned int last,
                               const double       quadratic_bulk_viscosity,
                               ForceSweepOutput  &out) const
  {
    ForceSweepData d = data;
    d.b2             = quadratic_bulk_viscosity;
    d.with_bulk      = data.b1 != 0.0 || quadratic_bulk_viscosity != 0.0;
    function(d, first, last, out);
  }
} // namespace flexmbd
