#include <deal.II/base/mpi.h>

#include <flexmbd/base/checkpoint.h>
#include <flexmbd/solvers/tangent_renewal.h>

#include <algorithm>
#include <vector>

namespace flexmbd
{
  namespace
  {
    // Timings that fix the measured ratio: one renewal and this many Krylov iterations (the
    // first increments of a run; a renewal is timed with its factorization).
    constexpr unsigned long iterations_to_measure = 10;
  } // namespace

  TangentRenewal::TangentRenewal(const double cost_ratio, const MPI_Comm communicator)
      : communicator(communicator)
      , measure(cost_ratio <= 0.0)
      , ratio(cost_ratio > 0.0 ? cost_ratio : 0.0)
  {
  }

  void
  TangentRenewal::renewed(const double seconds)
  {
    ++renewals;
    extra_iterations = 0.0;
    renewal_seconds += seconds;
    ++renewals_timed;
    fix_ratio_when_measured();
  }

  void
  TangentRenewal::krylov_solve(const unsigned int iterations, const double seconds)
  {
    ++krylov_solves;
    krylov_iterations += iterations;
    extra_iterations += iterations > 1 ? iterations - 1 : 0;
    iteration_seconds += seconds;
    iterations_timed += iterations;
    fix_ratio_when_measured();
  }

  bool
  TangentRenewal::due() const
  {
    return ratio > 0.0 && extra_iterations >= ratio;
  }

  void
  TangentRenewal::fix_ratio_when_measured()
  {
    if (!measure || ratio > 0.0 || renewals_timed == 0 || iterations_timed < iterations_to_measure)
      return;
    // Every rank takes rank 0's: the decisions must agree (the iteration counts do already).
    const double measured = seconds_per_renewal() / std::max(seconds_per_krylov_iteration(), 1e-12);
    ratio = std::max(dealii::Utilities::MPI::broadcast(communicator, measured, 0), 1.0);
  }

  void
  TangentRenewal::save(Checkpoint &c, const std::string &prefix) const
  {
    c.put(prefix + "ratio", ratio);
    c.put(prefix + "extra_iterations", extra_iterations);
    c.put(
        prefix + "timings",
        std::vector<double>{
            renewal_seconds, iteration_seconds, double(renewals_timed), double(iterations_timed)});
    c.put(prefix + "counts",
          std::vector<double>{double(renewals),
                              double(forced_renewals),
                              double(krylov_solves),
                              double(krylov_iterations),
                              double(direct_solves)});
  }

  void
  TangentRenewal::load(const Checkpoint &c, const std::string &prefix)
  {
    ratio             = c.number(prefix + "ratio");
    extra_iterations  = c.number(prefix + "extra_iterations");
    const auto &t     = c.get(prefix + "timings");
    renewal_seconds   = t.at(0);
    iteration_seconds = t.at(1);
    renewals_timed    = static_cast<unsigned long>(t.at(2));
    iterations_timed  = static_cast<unsigned long>(t.at(3));
    const auto &n     = c.get(prefix + "counts");
    renewals          = static_cast<unsigned long>(n.at(0));
    forced_renewals   = static_cast<unsigned long>(n.at(1));
    krylov_solves     = static_cast<unsigned long>(n.at(2));
    krylov_iterations = static_cast<unsigned long>(n.at(3));
    direct_solves     = static_cast<unsigned long>(n.at(4));
  }
} // namespace flexmbd
