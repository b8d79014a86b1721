#include <deal.II/base/quadrature_lib.h>
#include <deal.II/fe/fe_nothing.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/fe/mapping_q1.h>

#include <flexmbd/base/input_error.h>
#include <flexmbd/multibody/rigid_body_properties.h>

namespace flexmbd
{
  using namespace dealii;

  RigidBodyProperties::RigidBodyProperties(const Triangulation<3>  &triangulation,
                                           const types::material_id body,
                                           const Material          &material)
  {
    // Only the mapping's quadrature points and weights are needed: FE_Nothing carries no DoFs.
    const MappingQ1<3>  mapping;
    const FE_Nothing<3> fe;
    const QGauss<3>     quadrature(3);
    FEValues<3>  values(mapping, fe, quadrature, update_quadrature_points | update_JxW_values);
    const double rho = material.density();
    Tensor<1, 3> first;
    Tensor<2, 3> second; // int rho X (x) X dV
    for (const auto &cell : triangulation.active_cell_iterators())
      if (cell->material_id() == body)
        {
          values.reinit(cell);
          for (unsigned int q = 0; q < quadrature.size(); ++q)
            {
              const Tensor<1, 3> X  = values.quadrature_point(q);
              const double       dm = rho * values.JxW(q);
              m += dm;
              first += dm * X;
              second += dm * outer_product(X, X);
            }
        }
    check_input(m > 0.0, "rigid body: no cells of volume tag " + std::to_string(body));
    c = Point<3>(first / m);
    // About c: int rho r (x) r = second - m c (x) c; J = tr(that) I - that.
    const Tensor<2, 3> central = second - m * outer_product(Tensor<1, 3>(c), Tensor<1, 3>(c));
    J = symmetrize(trace(central) * Tensor<2, 3>(unit_symmetric_tensor<3>()) - central);
  }
} // namespace flexmbd
