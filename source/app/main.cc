#include <deal.II/base/exceptions.h>
#include <deal.II/base/mpi.h>

#include <flexmbd/app/analysis_registry.h>
#include <flexmbd/app/model_input.h>
#include <flexmbd/base/input_error.h>
#include <flexmbd/base/interruption.h>
#include <flexmbd/base/root_process.h>

#include <iostream>
#include <string>
#include <vector>

namespace
{
  void
  usage(std::ostream &out)
  {
    out << "usage: flexmbd run FILE.prm [--set \"Subsection/Entry=value\"]... [--dry-run] "
           "[--restart]\n"
           "       flexmbd --print-parameters\n";
  }
} // namespace

int
main(int argc, char **argv)
{
  // One process, or several under mpirun (doc/parallel.md); each assembles on its share of
  // the cores (deal.II divides them among the ranks of a node; DEAL_II_NUM_THREADS limits).
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, dealii::numbers::invalid_unsigned_int);
  std::vector<std::string>                 args(argv + 1, argv + argc);
  if (args.empty())
    {
      usage(std::cerr);
      return 2;
    }
  if (args[0] == "--print-parameters")
    {
      flexmbd::ModelInput::print_parameters(std::cout);
      return 0;
    }
  if (args[0] != "run" || args.size() < 2)
    {
      usage(std::cerr);
      return 2;
    }
  std::string              file;
  std::vector<std::string> overrides;
  bool                     dry_run = false;
  flexmbd::RunOptions      options;
  for (std::size_t i = 1; i < args.size(); ++i)
    if (args[i] == "--set" && i + 1 < args.size())
      overrides.push_back(args[++i]);
    else if (args[i] == "--dry-run")
      dry_run = true;
    else if (args[i] == "--restart")
      options.restart = true;
    else if (file.empty() && args[i][0] != '-')
      file = args[i];
    else
      {
        std::cerr << "flexmbd: unknown argument '" << args[i] << "'\n";
        usage(std::cerr);
        return 2;
      }
  // Under MPI, rank 0 speaks for the run; an error is printed by the rank that meets it, and
  // ends every rank (MPI_Abort), since the others may be waiting for it.
  const bool distributed = flexmbd::is_distributed(MPI_COMM_WORLD);
  if (!flexmbd::is_root_process(MPI_COMM_WORLD))
    std::cout.setstate(std::ios::badbit);
  const auto fail = [&](const int code) {
    if (distributed)
      {
        std::cerr.flush();
        MPI_Abort(MPI_COMM_WORLD, code);
      }
    return code;
  };
  try
    {
      const flexmbd::ModelInput input(file, overrides);
      const auto                analysis = flexmbd::create_analysis(input, std::cout);
      analysis->print_summary(std::cout);
      if (!dry_run)
        analysis->run(options);
      return 0;
    }
  catch (const flexmbd::InputError &e)
    {
      std::cerr << "flexmbd: input error: " << e.what() << '\n';
      return fail(2);
    }
  catch (const flexmbd::Interrupted &e)
    {
      // The shell's convention: 128 + the signal (130 for SIGINT, 143 for SIGTERM).
      std::cerr << "flexmbd: " << e.what() << '\n';
      return fail(128 + e.signal);
    }
  catch (const flexmbd::SolverError &e)
    {
      std::cerr << "flexmbd: solver error: " << e.what() << '\n';
      return fail(3);
    }
  catch (const std::exception &e)
    {
      std::cerr << "flexmbd: error: " << e.what() << '\n';
      return fail(4);
    }
}
