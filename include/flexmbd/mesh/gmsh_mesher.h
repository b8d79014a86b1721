#pragma once

#include <map>
#include <string>

namespace flexmbd
{
  /**
   * Turns a gmsh .geo script into an ASCII msh 4.1 file, running `gmsh -3` only when needed.
   *
   * The .msh is a build product: its name carries the parameters it was made with
   * (`three_bar.n_along=32.n_across=1.msh`), so changing a refinement in the .prm makes a new
   * file, and a .msh older than its .geo is remade. gmsh writes to a temporary name that is
   * renamed at the end, so two runs that mesh at once never read a half-written file.
   */
  class GmshMesher
  {
  public:
    /**
     * @param geo_file   the .geo script
     * @param parameters values for the script's DefineNumber entries (passed as -setnumber)
     * @param cache_dir  where the .msh goes (the output folder's meshes/, never the source
     *                   tree); empty: next to the .geo
     * @return the path of an up-to-date .msh
     */
    static std::string
    mesh(const std::string                   &geo_file,
         const std::map<std::string, double> &parameters,
         const std::string                   &cache_dir = "");
  };
} // namespace flexmbd
