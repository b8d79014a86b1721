#include <flexmbd/base/input_error.h>
#include <flexmbd/base/root_process.h>

#include <stdexcept>
#include <string>
#include <utility>

#include <boost/serialization/string.hpp>
#include <boost/serialization/utility.hpp>

namespace flexmbd
{
  using namespace dealii;

  bool
  is_distributed(const MPI_Comm comm)
  {
    return Utilities::MPI::job_supports_mpi() && Utilities::MPI::n_mpi_processes(comm) > 1;
  }

  void
  run_on_rank_zero(const MPI_Comm comm, const std::function<void()> &work)
  {
    if (!is_distributed(comm))
      {
        // Serial runs keep the exception itself (type and all).
        work();
        return;
      }
    enum Outcome : int
    {
      done,
      input_error,
      solver_error,
      other_error
    };
    std::pair<int, std::string> outcome{done, ""};
    if (Utilities::MPI::this_mpi_process(comm) == 0)
      try
        {
          work();
        }
      catch (const InputError &e)
        {
          outcome = {input_error, e.what()};
        }
      catch (const SolverError &e)
        {
          outcome = {solver_error, e.what()};
        }
      catch (const std::exception &e)
        {
          outcome = {other_error, e.what()};
        }
    // The broadcast is also the barrier: no rank goes on before rank 0 is done.
    outcome = Utilities::MPI::broadcast(comm, outcome, 0);
    switch (outcome.first)
      {
        case input_error:
          throw InputError(outcome.second);
        case solver_error:
          throw SolverError(outcome.second);
        case other_error:
          throw std::runtime_error(outcome.second);
        default:
          break;
      }
  }

  bool
  is_root_process(const MPI_Comm comm)
  {
    return !dealii::Utilities::MPI::job_supports_mpi() ||
           dealii::Utilities::MPI::this_mpi_process(comm) == 0;
  }
} // namespace flexmbd
