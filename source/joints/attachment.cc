#include <deal.II/base/mpi.h>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/fe/fe_values.h>

#include <flexmbd/base/input_error.h>
#include <flexmbd/joints/attachment.h>
#include <flexmbd/joints/owned_faces.h>

#include <array>
#include <cmath>
#include <map>
#include <set>

namespace flexmbd
{
  using namespace dealii;

  Attachment::Attachment(const std::string       &name,
                         const DoFHandler<3>     &dofs,
                         const Mapping<3>        &mapping,
                         const types::boundary_id face,
                         const Tensor<1, 3>      &axis,
                         const Tensor<1, 3>      &inplane_direction)
      : attachment_name(name)
  {
    check_input(axis.norm() > 0.0, "Attachment " + name + ": the axis has zero length");
    e                                       = axis / axis.norm();
    const auto                          &fe = dofs.get_fe();
    const QGauss<2>                      quadrature(fe.degree + 1);
    FEFaceValues<3>                      fe_face(mapping,
                            fe,
                            quadrature,
                            update_values | update_quadrature_points | update_JxW_values |
                                update_normal_vectors);
    std::vector<types::global_dof_index> indices(fe.n_dofs_per_cell());
    // Each rank integrates over its own cells' faces; the sums and the DoF weights are then
    // combined, so every rank holds the whole attachment.
    const MPI_Comm comm = dofs.get_triangulation().get_communicator();

    // Pass 1: area, centroid, mean normal, cell height, the body.
    Tensor<1, 3>                 first_moment, normal_sum;
    double                       cell_volume = 0;
    std::set<types::material_id> bodies;
    for (const auto &[cell, f] : owned_faces_on(dofs, face))
      {
        fe_face.reinit(cell, f);
        for (unsigned int q = 0; q < quadrature.size(); ++q)
          {
            face_area += fe_face.JxW(q);
            first_moment += fe_face.JxW(q) * fe_face.quadrature_point(q);
            normal_sum += fe_face.JxW(q) * fe_face.normal_vector(q);
          }
        cell_volume += cell->measure();
        bodies.insert(cell->material_id());
      }
    {
      std::array<double, 8> sums = {face_area,
                                    first_moment[0],
                                    first_moment[1],
                                    first_moment[2],
                                    normal_sum[0],
                                    normal_sum[1],
                                    normal_sum[2],
                                    cell_volume};
      Utilities::MPI::sum(ArrayView<const double>(sums), comm, ArrayView<double>(sums));
      face_area   = sums[0];
      cell_volume = sums[7];
      for (unsigned int d = 0; d < 3; ++d)
        {
          first_moment[d] = sums[1 + d];
          normal_sum[d]   = sums[4 + d];
        }
      const std::vector<unsigned int> mine(bodies.begin(), bodies.end());
      for (const auto &part : Utilities::MPI::all_gather(comm, mine))
        bodies.insert(part.begin(), part.end());
    }
    check_input(face_area > 0.0,
                "Attachment " + name + ": face tag " + std::to_string(face) +
                    " has no faces on the mesh boundary");
    check_input(bodies.size() == 1,
                "Attachment " + name + ": the face belongs to more than one body");
    body_id              = *bodies.begin();
    centroid             = Point<3>(first_moment / face_area);
    h                    = cell_volume / face_area;
    const Tensor<1, 3> n = normal_sum / normal_sum.norm();
    if (inplane_direction.norm() > 0.0)
      e_h = inplane_direction - (inplane_direction * e) * e;
    else
      e_h = cross_product_3d(e, n);
    if (e_h.norm() < 1e-8)
      {
        // Axis along the normal: any direction normal to e lies in the face.
        const Tensor<1, 3> trial =
            std::abs(e[0]) < 0.9 ? Tensor<1, 3>({1, 0, 0}) : Tensor<1, 3>({0, 1, 0});
        e_h = trial - (trial * e) * e;
      }
    e_h /= e_h.norm();

    // Pass 2: second moments and the DoF weights.
    const double                   w = 1.0 / face_area;
    std::map<unsigned int, Weight> by_dof;
    for (const auto &[cell, f] : owned_faces_on(dofs, face))
      {
        fe_face.reinit(cell, f);
        cell->get_dof_indices(indices);
        for (unsigned int q = 0; q < quadrature.size(); ++q)
          {
            const Tensor<1, 3> r    = fe_face.quadrature_point(q) - centroid;
            const double       zeta = r * e, eta = r * e_h, wJxW = w * fe_face.JxW(q);
            I_zeta += wJxW * zeta * zeta;
            I_eta += wJxW * eta * eta;
            for (unsigned int i = 0; i < indices.size(); ++i)
              {
                const double N = fe_face.shape_value(i, q);
                if (N == 0.0)
                  continue;
                Weight &wt   = by_dof[indices[i]];
                wt.dof       = indices[i];
                wt.component = fe.system_to_component_index(i).first;
                wt.translation += wJxW * N;
                wt.axial += wJxW * zeta * N;
                wt.inplane += wJxW * eta * N;
              }
          }
      }
    if (Utilities::MPI::n_mpi_processes(comm) > 1)
      {
        I_zeta = Utilities::MPI::sum(I_zeta, comm);
        I_eta  = Utilities::MPI::sum(I_eta, comm);
        // A DoF on the edge between two ranks' faces has a part from each: summed in rank
        // order, so every rank gets the same weights.
        std::vector<std::array<double, 5>> mine;
        for (const auto &[dof, wt] : by_dof)
          mine.push_back({double(dof), double(wt.component), wt.translation, wt.axial, wt.inplane});
        by_dof.clear();
        for (const auto &part : Utilities::MPI::all_gather(comm, mine))
          for (const auto &w : part)
            {
              Weight &wt   = by_dof[static_cast<unsigned int>(w[0])];
              wt.dof       = static_cast<unsigned int>(w[0]);
              wt.component = static_cast<unsigned int>(w[1]);
              wt.translation += w[2];
              wt.axial += w[3];
              wt.inplane += w[4];
            }
      }
    check_input(I_zeta > 1e-12 * face_area,
                "Attachment " + name +
                    ": the face has no extent along the axis, so the axis director is undefined "
                    "(a revolute joint needs a face that contains its axis direction)");
    for (auto &[dof, wt] : by_dof)
      {
        wt.axial /= I_zeta;
        wt.inplane /= I_eta;
        dof_weights.push_back(wt);
      }
  }

  std::vector<unsigned int>
  Attachment::dofs(const Attachment *other) const
  {
    std::vector<unsigned int> result;
    for (const auto *face : {this, other})
      if (face != nullptr)
        for (const auto &w : face->dof_weights)
          result.push_back(w.dof);
    return result;
  }

  Tensor<1, 3>
  Attachment::functional(const FieldVector &u,
                         double Weight::    *weight,
                         const Tensor<1, 3> &offset) const
  {
    Tensor<1, 3> result = offset;
    for (const auto &w : dof_weights)
      {
        Assert(u.in_local_range(w.dof) || u.get_partitioner()->is_ghost_entry(w.dof),
               dealii::ExcMessage("Attachment " + attachment_name +
                                  ": a face DoF that is no ghost here (register the face "
                                  "with SolidModel::add_coupling, or use "
                                  "translation_over_ranks)"));
        result[w.component] += w.*weight * u(w.dof);
      }
    return result;
  }

  Tensor<1, 3>
  Attachment::translation(const FieldVector &u) const
  {
    return functional(u, &Weight::translation, Tensor<1, 3>());
  }

  Tensor<1, 3>
  Attachment::translation_over_ranks(const FieldVector &u) const
  {
    Tensor<1, 3> result;
    for (const auto &w : dof_weights)
      if (u.in_local_range(w.dof))
        result[w.component] += w.translation * u(w.dof);
    return dealii::Utilities::MPI::sum(result, u.get_mpi_communicator());
  }

  Tensor<1, 3>
  Attachment::axis_director(const FieldVector &u) const
  {
    return functional(u, &Weight::axial, e);
  }

  Tensor<1, 3>
  Attachment::inplane_director(const FieldVector &u) const
  {
    return functional(u, &Weight::inplane, e_h);
  }

  double
  Attachment::angle(const FieldVector &u) const
  {
    const Tensor<1, 3> d = inplane_director(u);
    return std::atan2(d * cross_product_3d(e, e_h), d * e_h);
  }

  Tensor<1, 3>
  Attachment::angle_gradient(const FieldVector &u, Tensor<2, 3> *hessian) const
  {
    // theta = atan2(y, x), x = d.e_h, y = d.e_perp: grad = (x e_perp - y e_h) / r^2.
    const Tensor<1, 3> d      = inplane_director(u);
    const Tensor<1, 3> e_perp = cross_product_3d(e, e_h);
    const double       x = d * e_h, y = d * e_perp, r2 = x * x + y * y;
    if (hessian != nullptr)
      {
        const double r4 = r2 * r2;
        *hessian =
            (2.0 * x * y / r4) * (outer_product(e_h, e_h) - outer_product(e_perp, e_perp)) +
            ((y * y - x * x) / r4) * (outer_product(e_h, e_perp) + outer_product(e_perp, e_h));
      }
    return (x * e_perp - y * e_h) / r2;
  }

  void
  Attachment::add_angle_hessian(const FieldVector                      &u,
                                const double                            factor,
                                dealii::TrilinosWrappers::SparseMatrix &A) const
  {
    Tensor<2, 3> hessian;
    angle_gradient(u, &hessian);
    for (const auto &wi : dof_weights)
      if (A.in_local_range(wi.dof))
        for (const auto &wj : dof_weights)
          A.add(wi.dof,
                wj.dof,
                factor * hessian[wi.component][wj.component] * wi.inplane * wj.inplane);
  }
} // namespace flexmbd
