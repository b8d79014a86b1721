#include <flexmbd/app/parameters/output_parameters.h>
#include <flexmbd/base/input_error.h>
#include <flexmbd/base/text.h>

namespace flexmbd
{
  using dealii::ParameterHandler;
  namespace Patterns = dealii::Patterns;

  void
  OutputParameters::declare(ParameterHandler &prm)
  {
    prm.declare_entry("Output directory",
                      "output",
                      Patterns::Anything(),
                      "Folder for history.csv, run_info.json, solution.pvd and the VTU files, "
                      "relative to the working directory. Created if missing.");
    prm.enter_subsection("Output");
    prm.declare_entry("Output interval",
                      "0",
                      Patterns::Double(0),
                      "Time between history rows (s); 0: every increment. Increments are cut "
                      "to land on these times.");
    prm.declare_entry("VTU interval",
                      "0",
                      Patterns::Double(0),
                      "Time between VTU frames (s), a multiple of the output interval; 0: no "
                      "VTU output.");
    prm.declare_entry("Progress interval",
                      "0",
                      Patterns::Double(0),
                      "Wall seconds between progress lines; 0: one line per output row.");
    prm.declare_entry("Checkpoint interval",
                      "600",
                      Patterns::Double(0),
                      "Wall seconds between checkpoints of a transient run (OUTPUT_DIRECTORY/"
                      "checkpoints/, the newest two kept; `flexmbd run FILE.prm --restart` "
                      "continues from the newest). A checkpoint is also written at the end, "
                      "when the run fails (the last good state) and on SIGINT/SIGTERM. 0: only "
                      "then.");
    prm.leave_subsection();
  }

  void
  OutputParameters::parse(const ModelInput &input)
  {
    const std::string s = "Output/";
    directory           = input.get("Output directory");
    output_interval     = input.get_double(s + "Output interval");
    vtu_interval        = input.get_double(s + "VTU interval");
    progress_interval   = input.get_double(s + "Progress interval");
    checkpoint_interval = input.get_double(s + "Checkpoint interval");
  }
} // namespace flexmbd
