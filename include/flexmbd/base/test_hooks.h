#pragma once

namespace flexmbd
{
  /**
   * Test hooks: faults that the regression tests inject into a real run through environment
   * variables, so that the failure paths (the NaN/Inf guard, signals, checkpoint and restart)
   * run exactly as in production. For the tests only (doc/outputs.md, "Test hooks"); a run
   * never needs them.
   *
   * They are compiled in only with the CMake option FLEXMBD_TEST_HOOKS (ON by default, since
   * CI's regression tests use them; tests/CMakeLists.txt disables the tests that need them when
   * it is OFF). Without it, the environment is never read and every hook is off. Each variable
   * is read once, at the first call.
   *
   * A production code path calls a hook in one line: `poison_for_test` (state_guard.h) after
   * each candidate state, `after_accepted_increment` after each accepted increment of the
   * `TimeLoop`.
   */
  namespace test_hooks
  {
    /**
     * FLEXMBD_TEST_NON_FINITE_AT_TIME = t: the simulated time (s) at or after which the first
     * candidate state is made not finite (`poison_for_test`); +infinity when unset or compiled
     * out.
     */
    double
    non_finite_at_time();

    /**
     * FLEXMBD_TEST_SIGNAL_AT_INCREMENT = N, N:INT or N:TWICE: after the N-th accepted increment
     * (@p increment == N) the process sends itself SIGTERM (N:INT: SIGINT; N:TWICE: the signal
     * twice at once, which ends the process), so the tests interrupt a run at a known increment
     * through the real signal path.
     *
     * FLEXMBD_TEST_PAUSE_PER_INCREMENT = s: after every accepted increment the process sleeps s
     * seconds. A test that signals the MPI launcher from outside needs the run to be still
     * stepping when the signal reaches the ranks (Open MPI's mpiexec passes it on about a second
     * later), whatever the machine's speed; the pause changes no result.
     *
     * Both do nothing when unset or compiled out.
     */
    void
    after_accepted_increment(unsigned int increment);
  } // namespace test_hooks
} // namespace flexmbd
