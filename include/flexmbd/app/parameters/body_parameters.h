#pragma once

#include <deal.II/base/parameter_handler.h>

#include <flexmbd/app/model_input.h>

#include <string>

namespace flexmbd
{
  /**
   * A body (`subsection Body NAME`): its volume group, material and multibody model.
   * Declared with its patterns, read once and checked (doc/parameters.md).
   */
  struct BodyParameters
  {
    std::string name;
    std::string physical_group; ///< the volume group; the body's name when not given
    /** Body NAME/Material model. */
    enum class MaterialModel
    {
      st_venant_kirchhoff,
      neo_hookean
    };
    MaterialModel material_model = MaterialModel::st_venant_kirchhoff;
    double        youngs_modulus = 0.0, poissons_ratio = 0.0, density = 0.0;
    bool          rigid                     = false;  ///< Multibody model = Rigid
    bool          rigid_in_transient        = false;  ///< Model = Rigid
    bool          substructure_in_transient = false;  ///< Model = Substructure
    double        rigid_stiffness_factor    = 1000.0; ///< Model = Rigid
    std::string   reduced_model_file; ///< path resolved against the .prm; empty: reduce
    unsigned int  n_normal_modes = 4;
    bool          attached_frame = false; ///< Floating frame = Attached to interface
    std::string   frame_interface;        ///< the face it is attached to

    /** The entries of one such subsection (the caller enters it). */
    static void
    declare(dealii::ParameterHandler &prm);

    /** Read and check the subsection of @p name; an InputError names the file and entry. */
    void
    parse(const ModelInput &input, const std::string &name);
  };
} // namespace flexmbd
