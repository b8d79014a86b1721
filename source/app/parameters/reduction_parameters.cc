#include <flexmbd/app/parameters/reduction_parameters.h>
#include <flexmbd/app/parameters/vector_pattern.h>
#include <flexmbd/base/input_error.h>
#include <flexmbd/base/text.h>

namespace flexmbd
{
  using dealii::ParameterHandler;
  namespace Patterns = dealii::Patterns;

  void
  ReductionParameters::declare(ParameterHandler &prm)
  {
    prm.enter_subsection("Reduction");
    prm.declare_entry(
        "Body", "", Patterns::Anything(), "Analysis = Reduction: the body to reduce.");
    prm.declare_entry("Interfaces",
                      "",
                      Patterns::Anything(),
                      "Its interface faces (surface physical groups of that body), comma "
                      "separated: six boundary coordinates each (mean translation and rotation).");
    prm.declare_entry("Interface axis",
                      "0, 0, 1",
                      vector_pattern(),
                      "The axis e of the interfaces' frames (the joint axis the body will be "
                      "hinged about).");
    prm.declare_entry("Number of normal modes",
                      "10",
                      Patterns::Integer(0),
                      "N fixed-interface normal modes kept besides the 6 x interfaces "
                      "constraint modes.");
    prm.declare_entry("Shift frequency",
                      "0",
                      Patterns::Double(0),
                      "f_s (Hz) of the fixed-interface eigensolver's shift -(2 pi f_s)^2; 0: "
                      "automatic, as in Frequency.");
    prm.declare_entry("Output file",
                      "",
                      Patterns::Anything(),
                      "The reduced-model file (HDF5, doc/formats.md); empty: BODY.rom.h5 in the "
                      "output directory.");
    prm.declare_entry("Modal damping",
                      "Adams",
                      Patterns::Anything(),
                      "Damping ratio of the flexible modes: Adams (Adams/Flex's default: 0.01 "
                      "below 100 Hz, 0.1 up to 1000 Hz, 1 above) or a number in [0, 1] for all; "
                      "rigid modes get 0.");
    prm.declare_entry("Mode shape VTU",
                      "true",
                      Patterns::Bool(),
                      "Write the orthonormalized modes' shapes to reduced_modes.pvd.");
    prm.declare_entry("Geometric stiffening",
                      "true",
                      Patterns::Bool(),
                      "Multibody: reduced bodies stiffen in the stress of their motion "
                      "(centrifugal loads, joint forces and moments): the modal stiffness "
                      "becomes K + sum_k s_k K_g,k with the unit load cases' geometric stiffness "
                      "from the reduction (doc/theory.md Sec. 9.3); in the mean-axis frame it "
                      "comes from the second-order kinematics these stand for (the interfaces' "
                      "shortening, the rotational inertia the body loses: conservative), in an "
                      "attached frame as first-order forces. false: the linear modes alone, as "
                      "Adams/Flex. A reduced-model file of format 1 has no K_g,k: its body does "
                      "not stiffen (a note says so).");
    prm.leave_subsection();
  }

  void
  ReductionParameters::parse(const ModelInput &input)
  {
    const std::string s     = "Reduction/";
    const std::string where = input.file() + ": " + s;
    body                    = input.get(s + "Body");
    interfaces              = input.get_list(s + "Interfaces");
    interface_axis  = text::parse_point(input.get(s + "Interface axis"), where + "Interface axis");
    n_normal_modes  = input.get_integer(s + "Number of normal modes");
    shift_frequency = input.get_double(s + "Shift frequency");
    output_file     = input.get_path(s + "Output file");
    mode_shape_vtu  = input.get_bool(s + "Mode shape VTU");
    geometric_stiffening = input.get_bool(s + "Geometric stiffening");
    check_input(interface_axis.norm() > 0.0, where + "Interface axis has zero length");
    const std::string damping = input.get(s + "Modal damping");
    if (damping != "Adams")
      {
        modal_damping = text::parse_double(damping, where + "Modal damping");
        check_input(modal_damping >= 0.0 && modal_damping <= 1.0,
                    where + "Modal damping must be Adams or a ratio in [0, 1] (got " + damping +
                        ")");
      }
  }
} // namespace flexmbd
