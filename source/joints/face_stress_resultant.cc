#include <deal.II/base/quadrature_lib.h>
#include <deal.II/fe/fe_values.h>

#include <flexmbd/base/root_process.h>
#include <flexmbd/joints/face_stress_resultant.h>
#include <flexmbd/joints/owned_faces.h>

#include <array>
#include <set>

namespace flexmbd
{
  using namespace dealii;

  FaceStressResultant::FaceStressResultant(
      const DoFHandler<3>                                &dofs,
      const Mapping<3>                                   &mapping,
      const types::boundary_id                            face,
      const dealii::Point<3>                             &reference_point,
      const Tensor<1, 3>                                 &axis,
      std::function<const Material &(types::material_id)> material,
      const bool                                          linear)
      : linear(linear)
      , communicator(dofs.get_triangulation().get_communicator())
  {
    const auto                          &fe = dofs.get_fe();
    const QGauss<2>                      face_quadrature(fe.degree + 1);
    const QGauss<3>                      cell_quadrature(fe.degree + 1);
    FEFaceValues<3>                      fe_face(mapping,
                            fe,
                            face_quadrature,
                            update_gradients | update_quadrature_points | update_JxW_values |
                                update_normal_vectors);
    FEValues<3>                          fe_cell(mapping,
                        fe,
                        cell_quadrature,
                        update_gradients | update_quadrature_points | update_JxW_values);
    std::vector<types::global_dof_index> indices(fe.n_dofs_per_cell());
    const Tensor<1, 3>                   e = axis / axis.norm();
    for (const auto &[cell, f] : owned_faces_on(dofs, face))
      {
        // The force resultant from the stress averaged through the cell layer on the face,
        // int_G P N dA ~ (1/h) int_cell P N dV (h = cell volume / face area): at the face
        // itself the small shear stresses of a bent bar are poor. The first moment is taken
        // at the face, where the bending stresses that make it are accurate.
        fe_face.reinit(cell, f);
        cell->get_dof_indices(indices);
        for (unsigned int q = 0; q < face_quadrature.size(); ++q)
          {
            Point p;
            p.material  = &material(cell->material_id());
            p.normal    = fe_face.normal_vector(q) * fe_face.JxW(q);
            p.zeta      = (fe_face.quadrature_point(q) - reference_point) * e;
            p.for_force = false;
            for (unsigned int i = 0; i < indices.size(); ++i)
              {
                p.dofs.push_back(indices[i]);
                p.components.push_back(fe.system_to_component_index(i).first);
                p.gradients.push_back(fe_face.shape_grad(i, q));
              }
            points.push_back(std::move(p));
          }
        double       face_area = 0;
        Tensor<1, 3> n;
        for (unsigned int q = 0; q < face_quadrature.size(); ++q)
          {
            face_area += fe_face.JxW(q);
            n += fe_face.JxW(q) * fe_face.normal_vector(q);
          }
        n /= n.norm();
        const double h = cell->measure() / face_area;
        fe_cell.reinit(cell);
        cell->get_dof_indices(indices);
        for (unsigned int q = 0; q < cell_quadrature.size(); ++q)
          {
            Point p;
            p.material = &material(cell->material_id());
            p.normal   = n * (fe_cell.JxW(q) / h);
            p.zeta     = 0.0; // force only
            for (unsigned int i = 0; i < indices.size(); ++i)
              {
                p.dofs.push_back(indices[i]);
                p.components.push_back(fe.system_to_component_index(i).first);
                p.gradients.push_back(fe_cell.shape_grad(i, q));
              }
            points.push_back(std::move(p));
          }
      }
    std::set<unsigned int> all;
    for (const auto &p : points)
      all.insert(p.dofs.begin(), p.dofs.end());
    if (is_distributed(communicator))
      for (const auto &part : Utilities::MPI::all_gather(
               communicator, std::vector<unsigned int>(all.begin(), all.end())))
        all.insert(part.begin(), part.end());
    all_dofs.assign(all.begin(), all.end());
  }

  void
  FaceStressResultant::evaluate(const FieldVector                  &u,
                                Tensor<1, 3>                       &force,
                                Tensor<1, 3>                       &moment,
                                std::map<unsigned int, Derivative> *derivatives) const
  {
    force  = 0;
    moment = 0;
    if (derivatives)
      derivatives->clear();
    const Tensor<2, 3> I = unit_symmetric_tensor<3>();
    for (const auto &p : points)
      {
        Tensor<2, 3> H;
        for (unsigned int i = 0; i < p.dofs.size(); ++i)
          H[p.components[i]] += u(p.dofs[i]) * p.gradients[i];
        SymmetricTensor<2, 3> S;
        SymmetricTensor<4, 3> C;
        Tensor<2, 3>          P, F = I + H;
        if (linear)
          {
            C = p.material->linear_elasticity_tensor();
            P = C * symmetrize(H);
          }
        else
          {
            p.material->evaluate(H, S, derivatives ? &C : nullptr, nullptr);
            P = F * Tensor<2, 3>(S);
          }
        const Tensor<1, 3> PN = P * p.normal;
        if (p.for_force)
          force += PN;
        moment += p.zeta * PN;
        if (!derivatives)
          continue;
        for (unsigned int i = 0; i < p.dofs.size(); ++i)
          {
            // dP for dH = e_c x g: e_c x (S g) + F (C : sym(row_c(F) x g)) (TL), C_0 : sym(e_c x
            // g).
            const unsigned int  c = p.components[i];
            const Tensor<1, 3> &g = p.gradients[i];
            Tensor<2, 3>        dP;
            if (linear)
              {
                Tensor<2, 3> dH;
                dH[c] = g;
                dP    = C * symmetrize(dH);
              }
            else
              {
                dP[c] = Tensor<1, 3>(S * g);
                dP += F * Tensor<2, 3>(C * symmetrize(outer_product(F[c], g)));
              }
            const Tensor<1, 3> dPN = dP * p.normal;
            Derivative        &d   = (*derivatives)[p.dofs[i]];
            if (p.for_force)
              d.force += dPN;
            d.moment += p.zeta * dPN;
          }
      }
    if (!is_distributed(communicator))
      return;
    // The ranks' parts, summed in rank order (the same on every rank).
    force  = Utilities::MPI::sum(force, communicator);
    moment = Utilities::MPI::sum(moment, communicator);
    if (!derivatives)
      return;
    std::vector<std::array<double, 7>> mine;
    for (const auto &[dof, d] : *derivatives)
      mine.push_back(
          {double(dof), d.force[0], d.force[1], d.force[2], d.moment[0], d.moment[1], d.moment[2]});
    derivatives->clear();
    for (const auto &part : Utilities::MPI::all_gather(communicator, mine))
      for (const auto &e : part)
        {
          Derivative &d = (*derivatives)[static_cast<unsigned int>(e[0])];
          for (unsigned int c = 0; c < 3; ++c)
            {
              d.force[c] += e[1 + c];
              d.moment[c] += e[4 + c];
            }
        }
  }

  std::vector<unsigned int>
  FaceStressResultant::dofs() const
  {
    return all_dofs;
  }
} // namespace flexmbd
