#include <flexmbd/app/parameters/body_parameters.h>
#include <flexmbd/app/parameters/vector_pattern.h>
#include <flexmbd/base/input_error.h>
#include <flexmbd/base/text.h>

namespace flexmbd
{
  using dealii::ParameterHandler;
  namespace Patterns = dealii::Patterns;

  void
  BodyParameters::declare(ParameterHandler &prm)
  {
    prm.declare_entry("Physical group",
                      "",
                      Patterns::Anything(),
                      "Name of the volume physical group in the mesh that is this body; "
                      "empty: the body's own name.");
    prm.declare_entry("Material model",
                      "St. Venant-Kirchhoff",
                      Patterns::Selection("St. Venant-Kirchhoff|Neo-Hookean"),
                      "Hyperelastic law (doc/theory.md, Eqs. 4-5).");
    prm.declare_entry(
        "Young's modulus", "70000", Patterns::Double(0), "E (MPa in the mm-t-s system), > 0.");
    prm.declare_entry("Poisson's ratio", "0.29", Patterns::Double(-1, 0.5), "nu, in (-1, 0.5).");
    prm.declare_entry("Density",
                      "7.8e-9",
                      Patterns::Double(0),
                      "Mass density (t/mm^3 in the mm-t-s system), > 0.");
    prm.declare_entry("Model",
                      "Finite elements",
                      Patterns::Selection("Finite elements|Rigid|Substructure"),
                      "Analysis = Transient, implicit schemes: Finite elements, the body's "
                      "nonlinear FE mesh; Rigid, the same mesh moving rigidly: every node "
                      "follows four of them (natural coordinates), so its mass and inertia "
                      "are its mesh's and its joints, loads and outputs are those of any body "
                      "(doc/theory.md Sec. 3.1); Substructure, the body reduced by "
                      "Craig-Bampton (Reduced model file, or reduced at the start with the "
                      "faces of its joints and loads as interfaces) moving in a floating "
                      "frame through any large rotation, its nodes following the frame and "
                      "its flexible modes (doc/theory.md Sec. 3.2; one MPI rank).");
    prm.declare_entry("Rigid stiffness factor",
                      "1000",
                      Patterns::Double(1),
                      "Model = Rigid: what keeps the motion rigid, the body's material "
                      "stiffened by this factor against the one homogeneous strain its nodes "
                      "can still take (>= 1; its joints keep the penalty of the modulus as "
                      "given). Model = Substructure: the same for the strain of its floating "
                      "frame, whose orientation must stay a rotation.");
    prm.declare_entry("Multibody model",
                      "Reduced",
                      Patterns::Selection("Reduced|Rigid"),
                      "Multibody schemes: Reduced, a Craig-Bampton body in a floating frame; "
                      "Rigid, mass, centre and inertia integrated from its mesh.");
    prm.declare_entry("Reduced model file",
                      "",
                      Patterns::Anything(),
                      "Reduced: the body's reduced-model file (doc/formats.md), relative to "
                      "the .prm; it must have been reduced from the same mesh and material "
                      "with every face the joints, moments and face probes use as an "
                      "interface. Empty: reduce the body at the start of the run (subsection "
                      "Reduction's shift and modal damping) and write BODY.rom.h5 in the "
                      "output directory.");
    prm.declare_entry("Number of normal modes",
                      "4",
                      Patterns::Integer(0),
                      "Reduced, when reduced in the run: N fixed-interface modes besides the "
                      "6 per interface constraint modes (6 of those become the frame's rigid "
                      "motion; 6 x interfaces - 6 + N flexible modes).");
    prm.declare_entry("Floating frame",
                      "Mean axis",
                      Patterns::Selection("Mean axis|Attached to interface"),
                      "Reduced: the body's reference frame (doc/theory.md Sec. 10). Mean axis: "
                      "at the centre of mass, the orthonormalized Craig-Bampton modes without "
                      "the six rigid ones, mass-orthogonal to the rigid motions. Attached to "
                      "interface: at the reference point of the Frame interface and turning "
                      "with it; the modes are those of the body clamped there (the basis "
                      "without that interface's six constraint modes, orthonormalized: 6 x "
                      "interfaces - 6 + N flexible modes), so that face does not move in the "
                      "frame (the hub frame of the classic floating-frame models).");
    prm.declare_entry("Frame interface",
                      "",
                      Patterns::Anything(),
                      "Reduced, Floating frame = Attached to interface: the face the frame is "
                      "attached to, one of the body's interfaces (a face of its joints or "
                      "moments).");
  }

  void
  BodyParameters::parse(const ModelInput &input, const std::string &item)
  {
    name                = item;
    const std::string s = "Body " + name + "/";

    physical_group = input.get(s + "Physical group");
    if (physical_group.empty())
      physical_group = name;
    material_model            = input.get(s + "Material model") == "Neo-Hookean"
                                    ? MaterialModel::neo_hookean
                                    : MaterialModel::st_venant_kirchhoff;
    youngs_modulus            = input.get_double(s + "Young's modulus");
    poissons_ratio            = input.get_double(s + "Poisson's ratio");
    density                   = input.get_double(s + "Density");
    rigid                     = input.get(s + "Multibody model") == "Rigid";
    rigid_in_transient        = input.get(s + "Model") == "Rigid";
    substructure_in_transient = input.get(s + "Model") == "Substructure";
    rigid_stiffness_factor    = input.get_double(s + "Rigid stiffness factor");
    reduced_model_file        = input.get_path(s + "Reduced model file");
    n_normal_modes            = input.get_integer(s + "Number of normal modes");
    attached_frame            = input.get(s + "Floating frame") == "Attached to interface";
    frame_interface           = input.get(s + "Frame interface");
    check_input(!attached_frame || !frame_interface.empty(),
                input.file() + ": " + s +
                    "Frame interface: Floating frame = Attached to interface needs the face "
                    "the frame is attached to");
  }
} // namespace flexmbd
