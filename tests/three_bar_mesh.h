#pragma once

// The three-bar benchmark's joint points (doc/three_bar.md) and its gmsh mesh, for
// unit tests that check bodies of that mesh.

#include <deal.II/base/point.h>
#include <deal.II/grid/grid_in.h>
#include <deal.II/grid/tria.h>

#include <flexmbd/mesh/gmsh_mesher.h>

#include <fstream>
#include <string>

namespace test
{
  inline const dealii::Point<3> A(0, 0, 0), B(0, 400, 0), C(475.04675423, 468.77922139, 0),
      D(250, 0, 0);

  /** Mesh meshes/three_bar.geo (gmsh, cached under meshes/) into @p tria; returns the .msh. */
  inline std::string
  read_three_bar_mesh(dealii::Triangulation<3> &tria, const int n_along, const int n_across)
  {
    const std::string msh =
        flexmbd::GmshMesher::mesh(FLEXMBD_SOURCE_DIR "/meshes/three_bar.geo",
                                  {{"n_along", double(n_along)}, {"n_across", double(n_across)}},
                                  "meshes");
    dealii::GridIn<3> grid_in;
    grid_in.attach_triangulation(tria);
    std::ifstream in(msh);
    grid_in.read_msh(in);
    return msh;
  }
} // namespace test
