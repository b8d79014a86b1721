// The FE model's partition and couplings on several ranks (ctest runs this on 2), against the
// serial model that every rank builds on the same mesh (a plain Triangulation on MPI_COMM_SELF):
// the three-bar mesh (8 x 1 and 16 x 2 Q2 elements per bar) split by METIS.
//  - owned DoFs: disjoint, adding up to the serial n_dofs, every rank owning some;
//  - the mass of each body (SolidModel::mass_of, collective) to 1e-12;
//  - an Attachment on each of the six joint faces: area, reference point, axes, I_zeta, cell
//    height and body to 1e-12; the same weights on every rank (bit for bit, as the couplings
//    need); its weights node by node (matched by support point and component, since the DoF
//    numbers differ) to 1e-12 of the largest; each of its DoFs owned by exactly one rank;
//  - with a linear field u = A X + b interpolated into both models (after the joints are
//    added: only the couplings' DoFs are ghosts of the fields, and a functional reads every
//    DoF of its face): the attachments' translation, axis director, in-plane director and
//    angle equal the serial ones to 1e-12 (and the exact A X_c + b, e + A e), alike on every
//    rank;
//  - FieldSamplers at the probe points, at every vertex the two ranks' cells share and at the
//    centre of faces between the ranks' cells: each is evaluated on exactly one rank and reads
//    the serial value (and the exact A X + b) to 1e-12;
//  - with the four revolute joints (penalty) added: the internal force (cells plus joint
//    penalties; assembled and by the explicit sweep), the stiffness times u and the HRZ lumped
//    mass equal the serial model's node by node to 1e-10 of their largest entry (the element
//    integrals depend on the cell order at ~1e-11, see below), the tangent's Frobenius norm
//    and the strain and joint energies to 1e-12: a coupling added on several ranks (or on
//    none) would show there;
//  - attachments on the sides of a 4 x 4 x 1 plate, of which the partition splits some (at
//    least one must be split): the DoFs on the cut get weights from both ranks, which must
//    add up to the serial ones (1e-12), alike on every rank, as must the functionals.

#include <deal.II/base/function.h>
#include <deal.II/base/mpi.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/grid/grid_generator.h>
#include <deal.II/numerics/vector_tools.h>

#include <flexmbd/body/solid_model.h>
#include <flexmbd/joints/revolute_joint.h>
#include <flexmbd/materials/st_venant_kirchhoff.h>
#include <flexmbd/mesh/mesh_partition.h>
#include <flexmbd/mesh/physical_names.h>
#include <flexmbd/postprocessing/field_sampler.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "check.h"
#include "three_bar_mesh.h"

using namespace dealii;
using namespace flexmbd;

namespace
{
  const MPI_Comm comm = MPI_COMM_WORLD;

  bool
  on_root()
  {
    return Utilities::MPI::this_mpi_process(comm) == 0;
  }

  /** Checks print on rank 0 only; every rank computes the same (reduced) numbers. */
  void
  check_close(const std::string &what, const double value, const double expected, const double tol)
  {
    if (on_root())
      test::check_close(what, value, expected, tol, 1.0);
  }
  void
  check_below(const std::string &what, const double value, const double bound)
  {
    if (on_root())
      test::check_below(what, value, bound);
  }

  /**
   * A DoF by its node's reference position (to 0.1 um: the nodes are >= 1.25 mm apart) and its
   * slot: component + 3 body id. The bars overlap at the hinges, where nodes of two bodies
   * have the same position (the centres of the joint faces).
   */
  using NodeKey = std::array<long long, 4>;
  NodeKey
  key(const Point<3> &X, const unsigned int slot)
  {
    return {{std::llround(X[0] * 1e4),
             std::llround(X[1] * 1e4),
             std::llround(X[2] * 1e4),
             static_cast<long long>(slot)}};
  }

  /** Support points of this rank's relevant DoFs (all DoFs for a serial model). */
  std::map<types::global_dof_index, Point<3>>
  support_points(const SolidModel &model)
  {
    std::map<types::global_dof_index, Point<3>> points;
    DoFTools::map_dofs_to_support_points(model.reference_mapping(), model.dof_handler(), points);
    return points;
  }

  /** The slot (component + 3 body id) of every DoF of this rank's cells. */
  std::map<types::global_dof_index, unsigned int>
  slots(const SolidModel &model)
  {
    std::map<types::global_dof_index, unsigned int> result;
    const auto                                     &fe = model.dof_handler().get_fe();
    std::vector<types::global_dof_index>            indices(fe.n_dofs_per_cell());
    for (const auto &cell : model.dof_handler().active_cell_iterators())
      if (!cell->is_artificial())
        {
          cell->get_dof_indices(indices);
          for (unsigned int i = 0; i < indices.size(); ++i)
            result[indices[i]] = fe.system_to_component_index(i).first + 3 * cell->material_id();
        }
    return result;
  }

  /** The owned entries of @p f of every rank, by node and slot (on every rank). */
  std::map<NodeKey, double>
  by_node(const SolidModel &model, const FieldVector &f)
  {
    const auto                         points = support_points(model);
    const auto                         comps  = slots(model);
    const auto                         owned  = model.dof_handler().locally_owned_dofs();
    std::vector<std::array<double, 5>> mine;
    for (const auto i : owned)
      {
        const Point<3> &X = points.at(i);
        mine.push_back({{X[0], X[1], X[2], double(comps.at(i)), f(i)}});
      }
    std::map<NodeKey, double> result;
    const MPI_Comm            c = model.communicator();
    const auto parts = Utilities::MPI::n_mpi_processes(c) > 1 ? Utilities::MPI::all_gather(c, mine)
                                                              : std::vector<decltype(mine)>{mine};
    for (const auto &part : parts)
      for (const auto &e : part)
        result[key(Point<3>(e[0], e[1], e[2]), static_cast<unsigned int>(e[3]))] = e[4];
    return result;
  }

  /** max |a - b| / max |b| over the nodes; the node sets must be equal. */
  void
  compare_fields(const std::string               &what,
                 const std::map<NodeKey, double> &distributed,
                 const std::map<NodeKey, double> &serial,
                 const double                     tolerance)
  {
    double largest = 0, difference = 0, missing = 0;
    for (const auto &[k, value] : serial)
      {
        largest       = std::max(largest, std::abs(value));
        const auto it = distributed.find(k);
        if (it == distributed.end())
          ++missing;
        else
          difference = std::max(difference, std::abs(it->second - value));
      }
    check_close(what + ": DoFs matched by node (distributed / serial)",
                distributed.size(),
                serial.size(),
                0.0);
    check_close(what + ": serial DoFs without a distributed one", missing, 0.0, 0.0);
    check_below(what + ": max |distributed - serial| / max |serial| (max " +
                    std::to_string(largest) + ")",
                difference / largest,
                tolerance);
  }

  /** u = A X + b. */
  class LinearField : public Function<3>
  {
  public:
    LinearField()
        : Function<3>(3)
    {
      A = Tensor<2, 3>({{2e-3, -1e-3, 5e-4}, {1.5e-3, 3e-3, -2e-3}, {-1e-3, 2.5e-3, 1e-3}});
      b = Tensor<1, 3>({0.3, -0.2, 0.1});
    }
    Tensor<1, 3>
    at(const Point<3> &X) const
    {
      return A * X + b;
    }
    double
    value(const Point<3> &X, const unsigned int c) const override
    {
      return at(X)[c];
    }
    Tensor<2, 3> A;
    Tensor<1, 3> b;
  };

  double
  distance(const Tensor<1, 3> &a, const Tensor<1, 3> &b)
  {
    return (a - b).norm();
  }

  /** Every vertex that an owned cell of this rank and a cell of another rank share, and the
   *  centres of the faces between an owned cell and a ghost: points on the partition
   *  interface, from every rank. */
  std::vector<Point<3>>
  interface_points(const Triangulation<3> &tria)
  {
    std::set<unsigned int> owned_vertices, ghost_vertices;
    std::vector<Point<3>>  faces;
    for (const auto &cell : tria.active_cell_iterators())
      {
        if (cell->is_locally_owned())
          {
            for (const unsigned int v : cell->vertex_indices())
              owned_vertices.insert(cell->vertex_index(v));
            for (const unsigned int f : cell->face_indices())
              if (!cell->at_boundary(f) && cell->neighbor(f)->is_ghost())
                faces.push_back(cell->face(f)->center());
          }
        else if (cell->is_ghost())
          for (const unsigned int v : cell->vertex_indices())
            ghost_vertices.insert(cell->vertex_index(v));
      }
    std::vector<Point<3>> points = faces;
    for (const unsigned int v : owned_vertices)
      if (ghost_vertices.count(v) > 0)
        points.push_back(tria.get_vertices()[v]);
    std::vector<Point<3>> all;
    for (const auto &part : Utilities::MPI::all_gather(comm, points))
      for (const auto &X : part)
        if (std::none_of(
                all.begin(), all.end(), [&](const Point<3> &Y) { return X.distance(Y) < 1e-9; }))
          all.push_back(X);
    return all;
  }

  /** An attachment @p a of the distributed model against the serial one, @p s, on the same
   *  face (@p tag): geometry, weights node by node, the weights alike on every rank, each
   *  weight's DoF owned by exactly one rank; returns on how many ranks the face has cells. */
  unsigned int
  check_attachment(const std::string       &f,
                   const Attachment        &a,
                   const Attachment        &s,
                   const SolidModel        &model,
                   const SolidModel        &serial,
                   const types::boundary_id tag)
  {
    const IndexSet owned         = model.dof_handler().locally_owned_dofs();
    const auto     points_serial = support_points(serial);
    bool           has_face      = false;
    for (const auto &cell : model.dof_handler().active_cell_iterators())
      if (cell->is_locally_owned())
        for (const auto &face : cell->face_iterators())
          has_face = has_face || (face->at_boundary() && face->boundary_id() == tag);
    const unsigned int ranks_with_face = Utilities::MPI::sum(has_face ? 1u : 0u, comm);
    check_close(f + ": area", a.area(), s.area(), 1e-12);
    check_below(f + ": |reference point - serial| / |serial|",
                a.reference_point().distance(s.reference_point()) / s.reference_point().norm(),
                1e-12);
    check_below(f + ": |e_h - serial|", distance(a.inplane_axis(), s.inplane_axis()), 1e-12);
    check_close(f + ": I_zeta", a.axial_inertia(), s.axial_inertia(), 1e-12);
    check_close(f + ": element size", a.element_size(), s.element_size(), 1e-12);
    check_close(f + ": body", a.body(), s.body(), 0.0);

    // The same weights on every rank, bit for bit.
    std::vector<double> flat;
    for (const auto &w : a.weights())
      flat.insert(flat.end(),
                  {double(w.dof), double(w.component), w.translation, w.axial, w.inplane});
    const auto   root_flat = Utilities::MPI::broadcast(comm, flat, 0);
    const double unequal   = Utilities::MPI::sum(flat == root_flat ? 0.0 : 1.0, comm);
    check_close(f + ": ranks whose weights differ from rank 0's (bit for bit)", unequal, 0.0, 0.0);
    // Each of its DoFs owned by exactly one rank.
    std::vector<double> owned_here;
    for (const auto &w : a.weights())
      owned_here.push_back(owned.is_element(w.dof) ? 1.0 : 0.0);
    Utilities::MPI::sum(owned_here, comm, owned_here);
    double badly_owned = 0;
    for (const double n : owned_here)
      badly_owned += (n != 1.0);
    check_close(f + ": DoFs (of " + std::to_string(owned_here.size()) +
                    ") not owned by exactly one rank",
                badly_owned,
                0.0,
                0.0);
    // Weights node by node: gathered from the owners of the DoFs.
    const auto                         points = support_points(model);
    std::vector<std::array<double, 7>> mine;
    for (const auto &w : a.weights())
      if (owned.is_element(w.dof))
        {
          const Point<3> &X = points.at(w.dof);
          mine.push_back(
              {{X[0], X[1], X[2], double(w.component), w.translation, w.axial, w.inplane}});
        }
    std::map<NodeKey, std::array<double, 3>> weights;
    for (const auto &part : Utilities::MPI::all_gather(comm, mine))
      for (const auto &e : part)
        weights[key(Point<3>(e[0], e[1], e[2]), static_cast<unsigned int>(e[3]))] = {
            {e[4], e[5], e[6]}};
    std::array<double, 3> largest = {{0, 0, 0}}, difference = {{0, 0, 0}};
    double                unmatched = 0;
    for (const auto &w : s.weights())
      {
        const std::array<double, 3> ws = {{w.translation, w.axial, w.inplane}};
        const auto                  it = weights.find(key(points_serial.at(w.dof), w.component));
        for (unsigned int k = 0; k < 3; ++k)
          {
            largest[k] = std::max(largest[k], std::abs(ws[k]));
            if (it != weights.end())
              difference[k] = std::max(difference[k], std::abs(it->second[k] - ws[k]));
          }
        unmatched += (it == weights.end());
      }
    check_close(
        f + ": weights (distributed / serial)", a.weights().size(), s.weights().size(), 0.0);
    check_close(f + ": serial weights without a distributed node", unmatched, 0.0, 0.0);
    const char *kind[3] = {"translation", "axial", "in-plane"};
    for (unsigned int k = 0; k < 3; ++k)
      check_below(f + ": max |" + kind[k] + " weight - serial| / largest",
                  difference[k] / largest[k],
                  1e-12);
    return ranks_with_face;
  }

  /** The functionals of the linear @p field (@p ug, @p usg: ghosted) of @p a against @p s,
   *  and against the exact values; alike on every rank. */
  void
  check_functionals(const std::string &f,
                    const Attachment  &a,
                    const Attachment  &s,
                    const FieldVector &ug,
                    const FieldVector &usg,
                    const LinearField &field)
  {
    const Tensor<1, 3> z = s.axis();
    const Tensor<1, 3> t = a.translation(ug), ts = s.translation(usg);
    const Tensor<1, 3> d = a.axis_director(ug), ds = s.axis_director(usg);
    const Tensor<1, 3> h = a.inplane_director(ug), hs = s.inplane_director(usg);
    const double       scale = ts.norm();
    check_below(f + ": |translation - serial| / |serial|", distance(t, ts) / scale, 1e-12);
    check_below(f + ": |axis director - serial|", distance(d, ds), 1e-12);
    check_below(f + ": |in-plane director - serial|", distance(h, hs), 1e-12);
    check_below(f + ": |angle - serial|", std::abs(a.angle(ug) - s.angle(usg)), 1e-12);
    check_below(f + ": |translation - (A X_c + b)| / |A X_c + b|",
                distance(t, field.at(s.reference_point())) / scale,
                1e-12);
    check_below(f + ": |axis director - (e + A e)|", distance(d, z + field.A * z), 1e-12);
    const Tensor<1, 3> t0    = Utilities::MPI::broadcast(comm, t, 0),
                       d0    = Utilities::MPI::broadcast(comm, d, 0);
    const double disagreeing = Utilities::MPI::sum((t == t0 && d == d0) ? 0.0 : 1.0, comm);
    check_close(f + ": ranks whose functionals differ from rank 0's", disagreeing, 0.0, 0.0);
  }

  void
  check_model(const int n_along, const int n_across)
  {
    const unsigned int rank    = Utilities::MPI::this_mpi_process(comm);
    const unsigned int n_ranks = Utilities::MPI::n_mpi_processes(comm);
    auto               tria    = MeshPartition::create(
        [&](Triangulation<3> &serial) { test::read_three_bar_mesh(serial, n_along, n_across); },
        comm);
    Triangulation<3>    serial_tria;
    const std::string   msh = test::read_three_bar_mesh(serial_tria, n_along, n_across);
    const PhysicalNames names(msh);
    auto                material = std::make_shared<StVenantKirchhoff>(70000, 0.29, 7.8e-9);
    std::vector<SolidModel::Body> bodies;
    for (const std::string name : {"P", "Q", "L"})
      bodies.push_back({name, static_cast<material_id>(names.tag(name, 3, "test")), material});
    SolidModel model(*tria, bodies, 2, Formulation::total_lagrangian, {}, {});
    SolidModel serial(serial_tria, bodies, 2, Formulation::total_lagrangian, {}, {});
    model.setup();
    serial.setup();
    if (on_root())
      std::cout << "three-bar " << n_along << " x " << n_across << ", Q2: " << serial.n_dofs()
                << " DoFs on " << n_ranks << " ranks\n";

    // Owned DoFs.
    const IndexSet owned  = model.dof_handler().locally_owned_dofs();
    const auto     ranges = Utilities::MPI::all_gather(
        comm, std::vector<types::global_dof_index>(owned.begin(), owned.end()));
    std::vector<double> per_rank;
    std::vector<int>    owners(serial.n_dofs() + 1, 0);
    for (const auto &r : ranges)
      {
        per_rank.push_back(r.size());
        for (const auto i : r)
          ++owners.at(std::min<types::global_dof_index>(i, serial.n_dofs()));
      }
    double total = 0, fewest = serial.n_dofs(), multiply_owned = 0;
    for (const double n : per_rank)
      total += n, fewest = std::min(fewest, n);
    for (unsigned int i = 0; i < serial.n_dofs(); ++i)
      multiply_owned += (owners[i] != 1);
    check_close("n_dofs (distributed)", model.n_dofs(), serial.n_dofs(), 0.0);
    check_close("owned DoFs over all ranks", total, serial.n_dofs(), 0.0);
    check_close("DoFs owned by no rank or by several, or out of range",
                multiply_owned + owners[serial.n_dofs()],
                0.0,
                0.0);
    check_below("-(owned DoFs of the rank with the fewest) < 0", -fewest, -1.0);

    // Masses.
    for (const auto &b : bodies)
      check_close("mass of " + b.name, model.mass_of(b.id), serial.mass_of(b.id), 1e-12);

    // The attachments of the three-bar's joints.
    const Tensor<1, 3>                                     z({0, 0, 1});
    const std::vector<std::pair<std::string, std::string>> joint_faces = {
        {"P_A", ""}, {"P_B", "Q_B"}, {"Q_C", "L_C"}, {"L_D", ""}};
    std::map<std::string, std::pair<std::shared_ptr<Attachment>, std::shared_ptr<Attachment>>>
        attachments; // name -> (distributed, serial)
    for (const auto &[first, second] : joint_faces)
      for (const std::string &face : {first, second})
        {
          if (face.empty())
            continue;
          const auto         tag = names.tag(face, 2, "test");
          const Tensor<1, 3> inplane =
              face == first ? Tensor<1, 3>() : attachments[first].first->inplane_axis();
          const Tensor<1, 3> inplane_serial =
              face == first ? Tensor<1, 3>() : attachments[first].second->inplane_axis();
          auto a            = model.make_attachment(face, tag, z, inplane);
          auto s            = serial.make_attachment(face, tag, z, inplane_serial);
          attachments[face] = {a, s};
          check_attachment("attachment " + face, *a, *s, model, serial, tag);
        }

    // The joints: their DoFs become ghosts of the fields (the attachments' functionals read
    // a face's DoFs from a ghosted field, and only the couplings' DoFs are ghosts).
    for (const auto &[first, second] : joint_faces)
      {
        const auto  &a     = attachments[first];
        const double kappa = 100 * 70000 * a.first->area() / a.first->element_size();
        const auto   b     = second.empty() ? decltype(a){} : attachments[second];
        model.add_coupling(std::make_shared<RevoluteJoint>(
            first, RevoluteJoint::Type::revolute, a.first, b.first, kappa));
        serial.add_coupling(std::make_shared<RevoluteJoint>(
            first, RevoluteJoint::Type::revolute, a.second, b.second, kappa));
      }

    // The functionals of a linear field (every rank holds the whole attachment).
    const LinearField field;
    FieldVector       u, us;
    model.initialize_vector(u);
    serial.initialize_vector(us);
    VectorTools::interpolate(model.reference_mapping(), model.dof_handler(), field, u);
    VectorTools::interpolate(serial.reference_mapping(), serial.dof_handler(), field, us);
    const FieldVector &ug  = model.ghosted(u);
    const FieldVector &usg = serial.ghosted(us);
    for (const auto &[face, pair] : attachments)
      {
        const auto &[a, s] = pair;
        check_functionals("attachment " + face, *a, *s, ug, usg, field);
      }

    // Field samplers: probe points, a point near each joint face, the partition interface.
    std::vector<std::pair<std::string, Point<3>>> samples = {
        {"P1", Point<3>(0, 200, 0)},
        {"Q1", Point<3>(237.52337711, 434.38961069, 0)},
        {"L1", Point<3>(362.52337712, 234.38961069, 0)},
        {"P-Q overlap at B", Point<3>(4.9, 399.9, 4.9)},
        {"L off-axis", Point<3>(252, 1, -3)}};
    const auto on_interface = interface_points(*tria);
    for (unsigned int k = 0; k < on_interface.size(); ++k)
      samples.push_back({"interface point " + std::to_string(k), on_interface[k]});
    if (on_root())
      std::cout << "  " << on_interface.size()
                << " points on the partition interface (shared vertices, face centres)\n";
    double not_once = 0, wrong_owner = 0, worst_serial = 0, worst_exact = 0, worst_gradient = 0;
    for (const auto &[name, X] : samples)
      {
        const FieldSampler p(model, X, name), ps(serial, X, name);
        const double       evaluators = Utilities::MPI::sum(p.is_local() ? 1.0 : 0.0, comm);
        not_once += (evaluators != 1.0);
        wrong_owner +=
            Utilities::MPI::sum(p.is_local() != (p.evaluating_rank() == rank) ? 1.0 : 0.0, comm);
        const Tensor<1, 3> value = p.value(ug), expected = ps.value(usg);
        const double       scale = field.at(X).norm();
        worst_serial             = std::max(worst_serial, distance(value, expected) / scale);
        worst_exact              = std::max(worst_exact, distance(value, field.at(X)) / scale);
        worst_gradient = std::max(worst_gradient, (p.gradient(ug) - ps.gradient(usg)).norm());
      }
    check_close("samplers (of " + std::to_string(samples.size()) +
                    ") not evaluated on exactly one rank",
                not_once,
                0.0,
                0.0);
    check_close(
        "samplers whose is_local() disagrees with evaluating_rank()", wrong_owner, 0.0, 0.0);
    check_below("samplers: max |value - serial| / |u(X)|", worst_serial, 1e-12);
    check_below("samplers: max |value - (A X + b)| / |u(X)|", worst_exact, 1e-12);
    check_below("samplers: max |gradient - serial|", worst_gradient, 1e-12);

    // The forces and stiffness of cells and penalties, node by node. Cell by cell these
    // differ by more than round-off: deal.II's FEValues reuses the previous cell's Jacobians
    // when a cell is a translation of it to 1e-12 of their distance (TriaAccessor::
    // is_translation_of), which the gmsh cells, translations to about 1e-13 mm, pass or fail
    // depending on which cell came before, so the cell order (owned cells of each rank) moves
    // element integrals by up to ~1e-11 (the serial mesh swept backwards: 9e-12 of a cell's
    // volume on 16 x 2). Hence 1e-10 node by node; the sums (masses, energies) to 1e-12.
    const double node_tolerance = 1e-10;
    FieldVector  v, vs;
    model.initialize_vector(v);
    serial.initialize_vector(vs);
    SystemForces              forces, forces_s;
    const TangentCoefficients stiffness{0.0, 0.0, 1.0};
    model.evaluate(0.0, u, v, forces, &stiffness);
    serial.evaluate(0.0, us, vs, forces_s, &stiffness);
    compare_fields("internal force (cells and joints) at u = A X + b",
                   by_node(model, forces.internal),
                   by_node(serial, forces_s.internal),
                   node_tolerance);
    check_close("strain energy", forces.strain_energy, forces_s.strain_energy, 1e-12);
    check_close("joint energy", forces.joint_energy, forces_s.joint_energy, 1e-12);
    FieldVector Ku, Kus;
    model.initialize_vector(Ku);
    serial.initialize_vector(Kus);
    model.last_tangent().vmult(Ku, u);
    serial.last_tangent().vmult(Kus, us);
    compare_fields("tangent times u", by_node(model, Ku), by_node(serial, Kus), node_tolerance);
    check_close("tangent: Frobenius norm",
                model.last_tangent().frobenius_norm(),
                serial.last_tangent().frobenius_norm(),
                1e-12);
    model.setup_explicit({});
    serial.setup_explicit({});
    compare_fields("HRZ lumped mass",
                   by_node(model, model.lumped_mass()),
                   by_node(serial, serial.lumped_mass()),
                   node_tolerance);
    model.evaluate_explicit(0.0, u, v, forces);
    serial.evaluate_explicit(0.0, us, vs, forces_s);
    compare_fields("explicit sweep: internal force (cells and joints) at u = A X + b",
                   by_node(model, forces.internal),
                   by_node(serial, forces_s.internal),
                   node_tolerance);
  }
  /**
   * Attachments on faces that the partition splits: a 40 x 40 x 10 plate of 4 x 4 x 1 Q2 cells
   * (boundary ids 0..3 on its sides), whose two halves leave some of its sides on both ranks.
   * Their DoFs on the cut get weights from each rank (summed in rank order), which must add up
   * to the serial ones, alike on every rank, with the functionals of the linear field.
   */
  void
  check_split_faces()
  {
    const auto make = [](Triangulation<3> &tria) {
      GridGenerator::subdivided_hyper_rectangle(
          tria, {4, 4, 1}, Point<3>(0, 0, 0), Point<3>(40, 40, 10), true);
      for (const auto &cell : tria.active_cell_iterators())
        cell->set_material_id(1);
    };
    auto             tria = MeshPartition::create(make, comm);
    Triangulation<3> serial_tria;
    make(serial_tria);
    auto material = std::make_shared<StVenantKirchhoff>(70000, 0.29, 7.8e-9);
    const std::vector<SolidModel::Body> bodies = {{"PLATE", 1, material}};
    SolidModel model(*tria, bodies, 2, Formulation::total_lagrangian, {}, {});
    SolidModel serial(serial_tria, bodies, 2, Formulation::total_lagrangian, {}, {});
    model.setup();
    serial.setup();
    if (on_root())
      std::cout << "plate 4 x 4 x 1, Q2: " << serial.n_dofs() << " DoFs\n";
    const Tensor<1, 3>                                                               z({0, 0, 1});
    std::vector<std::pair<std::shared_ptr<Attachment>, std::shared_ptr<Attachment>>> sides;
    unsigned int                                                                     split = 0;
    for (types::boundary_id id = 0; id < 4; ++id)
      {
        sides.emplace_back(model.make_attachment("side", id, z),
                           serial.make_attachment("side", id, z));
        const std::string  f = "plate side " + std::to_string(id);
        const unsigned int ranks =
            check_attachment(f, *sides.back().first, *sides.back().second, model, serial, id);
        if (on_root())
          std::cout << "  " << f << ": cells on " << ranks << " rank(s)\n";
        split += (ranks > 1);
      }
    check_below("-(plate sides with cells on both ranks) < 0", -double(split), -1.0);
    for (auto &[a, s] : sides)
      {
        model.add_coupling(
            std::make_shared<RevoluteJoint>("J", RevoluteJoint::Type::revolute, a, nullptr, 1.0));
        serial.add_coupling(
            std::make_shared<RevoluteJoint>("J", RevoluteJoint::Type::revolute, s, nullptr, 1.0));
      }
    const LinearField field;
    FieldVector       u, us;
    model.initialize_vector(u);
    serial.initialize_vector(us);
    VectorTools::interpolate(model.reference_mapping(), model.dof_handler(), field, u);
    VectorTools::interpolate(serial.reference_mapping(), serial.dof_handler(), field, us);
    const FieldVector &ug  = model.ghosted(u);
    const FieldVector &usg = serial.ghosted(us);
    for (unsigned int id = 0; id < 4; ++id)
      check_functionals(
          "plate side " + std::to_string(id), *sides[id].first, *sides[id].second, ug, usg, field);
  }
} // namespace

int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  for (const auto &[n_along, n_across] : std::vector<std::pair<int, int>>{{8, 1}, {16, 2}})
    check_model(n_along, n_across);
  check_split_faces();
  // Every rank returns rank 0's verdict.
  test::failures = Utilities::MPI::broadcast(comm, test::failures, 0);
  if (on_root())
    return test::result();
  return test::failures == 0 ? 0 : 1;
}
