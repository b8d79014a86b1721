#include <deal.II/base/quadrature.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/grid/grid_tools.h>

#include <flexmbd/base/input_error.h>
#include <flexmbd/postprocessing/field_sampler.h>

#include <sstream>

namespace flexmbd
{
  using namespace dealii;

  FieldSampler::FieldSampler(const SolidModel &model, const Point<3> &X, const std::string &what)
      : model(&model)
      , X(X)
  {
    std::pair<DoFHandler<3>::active_cell_iterator, Point<3>> found;
    try
      {
        found = GridTools::find_active_cell_around_point(
            model.reference_mapping(), model.dof_handler(), X);
      }
    catch (...)
      {
        found.first = model.dof_handler().end();
      }
    // Evaluated on one rank: the lowest whose own cell holds the point (a point on the
    // boundary between two ranks' cells is found by both).
    const MPI_Comm     comm = model.communicator();
    const unsigned int rank = Utilities::MPI::this_mpi_process(comm);
    const bool mine = found.first != model.dof_handler().end() && found.first->is_locally_owned();
    const unsigned int n_ranks   = Utilities::MPI::n_mpi_processes(comm);
    const unsigned int evaluator = Utilities::MPI::min(mine ? rank : n_ranks, comm);
    std::ostringstream p;
    p << X;
    check_input(evaluator < n_ranks, what + ": point (" + p.str() + ") is not inside any body");
    body_id     = Utilities::MPI::broadcast(comm, mine ? found.first->material_id() : 0, evaluator);
    owner       = evaluator;
    is_here     = evaluator == rank;
    distributed = n_ranks > 1;
    if (!is_here)
      return;
    const auto &cell = found.first;
    const auto &fe   = model.dof_handler().get_fe();
    // Clamp the unit-cell point: a point on a face may come back a round-off outside.
    Point<3> xi = found.second;
    for (unsigned int d = 0; d < 3; ++d)
      xi[d] = std::min(1.0, std::max(0.0, xi[d]));
    const Quadrature<3> point(xi);
    FEValues<3> fe_values(model.reference_mapping(), fe, point, update_values | update_gradients);
    fe_values.reinit(cell);
    std::vector<types::global_dof_index> indices(fe.n_dofs_per_cell());
    cell->get_dof_indices(indices);
    for (unsigned int i = 0; i < indices.size(); ++i)
      {
        dofs.push_back(indices[i]);
        components.push_back(fe.system_to_component_index(i).first);
        values.push_back(fe_values.shape_value(i, 0));
        gradients.push_back(fe_values.shape_grad(i, 0));
      }
  }

  Tensor<1, 3>
  FieldSampler::local_value(const FieldVector &field) const
  {
    Tensor<1, 3> result;
    for (unsigned int i = 0; i < dofs.size(); ++i)
      result[components[i]] += values[i] * field(dofs[i]);
    return result;
  }

  Tensor<2, 3>
  FieldSampler::local_gradient(const FieldVector &field) const
  {
    Tensor<2, 3> result;
    for (unsigned int i = 0; i < dofs.size(); ++i)
      result[components[i]] += field(dofs[i]) * gradients[i];
    return result;
  }

  Tensor<1, 3>
  FieldSampler::value(const FieldVector &field) const
  {
    const Tensor<1, 3> result = local_value(field);
    return distributed ? Utilities::MPI::sum(result, model->communicator()) : result;
  }

  Tensor<2, 3>
  FieldSampler::gradient(const FieldVector &field) const
  {
    const Tensor<2, 3> result = local_gradient(field);
    return distributed ? Utilities::MPI::sum(result, model->communicator()) : result;
  }

  SymmetricTensor<2, 3>
  FieldSampler::cauchy_stress(const FieldVector &u) const
  {
    return model->kernel().cauchy_stress(model->material(body_id), gradient(u));
  }

  SymmetricTensor<2, 3>
  FieldSampler::local_cauchy_stress(const FieldVector &u) const
  {
    return model->stress_kernel(body_id).cauchy_stress(model->material(body_id), local_gradient(u));
  }
} // namespace flexmbd
