#pragma once

#include <string>

#include <mpi.h>

namespace flexmbd
{
  class Checkpoint;

  /**
   * When Krylov-accelerated modified Newton renews its kept factorization: by cost, measured
   * during the run (doc/theory.md, Sec. 4.3).
   *
   * With the tangent factorized at the current iterate, one Krylov iteration solves a
   * correction exactly; every further iteration is the price of keeping an older
   * factorization, and that price grows as the model moves away from where it was formed.
   * With a renewal costing C (forming the tangent and factorizing it) and a price c(t) that
   * grows with the time t since the last renewal, the mean cost per unit time
   * (C + int_0^T c) / T is least when int_0^T c = C: the factorization is renewed when the
   * Krylov iterations beyond one per correction, summed since the last renewal, have cost as
   * much as one renewal. Both costs are measured in this run (wall time of the renewals and of
   * the Krylov iterations), or their ratio is given.
   *
   * So that a run is repeatable within itself (restart bit for bit, the same decision on every
   * MPI rank), the measured ratio is fixed once it has been measured (the first renewal and
   * the first Krylov iterations, rank 0's timings), and kept in checkpoints.
   */
  class TangentRenewal
  {
  public:
    /** @p cost_ratio: a renewal's cost in Krylov iterations; 0 to measure it. */
    TangentRenewal(double cost_ratio, MPI_Comm communicator);

    /** A tangent was formed and factorized, in @p seconds. */
    void
    renewed(double seconds);
    /** A Krylov solve with the kept factorization took @p iterations in @p seconds. */
    void
    krylov_solve(unsigned int iterations, double seconds);
    /** A correction solved directly (the factorization formed at the iterate). */
    void
    direct_solve()
    {
      ++direct_solves;
    }
    /** A Krylov solve that did not converge forced a renewal. */
    void
    forced()
    {
      ++forced_renewals;
    }

    /** Whether the kept factorization has cost more in extra iterations than a renewal. */
    bool
    due() const;

    /** The renewal cost in Krylov iterations (0 until measured). */
    double
    cost_ratio() const
    {
      return ratio;
    }
    bool
    ratio_measured() const
    {
      return measure;
    }
    unsigned long
    n_renewals() const
    {
      return renewals;
    }
    unsigned long
    n_forced_renewals() const
    {
      return forced_renewals;
    }
    unsigned long
    n_krylov_solves() const
    {
      return krylov_solves;
    }
    unsigned long
    n_krylov_iterations() const
    {
      return krylov_iterations;
    }
    unsigned long
    n_direct_solves() const
    {
      return direct_solves;
    }
    /** Measured: mean seconds of a renewal and of one Krylov iteration (0 when not yet). */
    double
    seconds_per_renewal() const
    {
      return renewals_timed > 0 ? renewal_seconds / renewals_timed : 0.0;
    }
    double
    seconds_per_krylov_iteration() const
    {
      return iterations_timed > 0 ? iteration_seconds / iterations_timed : 0.0;
    }

    /** The ratio, the price paid since the last renewal and the counts, under @p prefix. */
    void
    save(Checkpoint &checkpoint, const std::string &prefix) const;
    void
    load(const Checkpoint &checkpoint, const std::string &prefix);

  private:
    /** Fix the measured ratio once both costs have been timed (rank 0's, on every rank). */
    void
    fix_ratio_when_measured();

    MPI_Comm communicator;
    bool     measure;
    double   ratio;
    double   extra_iterations = 0.0; ///< Krylov iterations beyond one per correction, since
                                     ///< the last renewal

    double        renewal_seconds = 0.0, iteration_seconds = 0.0;
    unsigned long renewals_timed = 0, iterations_timed = 0;

    unsigned long renewals = 0, forced_renewals = 0, krylov_solves = 0, krylov_iterations = 0,
                  direct_solves = 0;
  };
} // namespace flexmbd
