#pragma once

#include <flexmbd/base/checkpoint.h>

namespace flexmbd
{
  /**
   * SUNDIALS IDA's step history in a Checkpoint, under "bdf/": its divided differences, error
   * weights and last step's work vectors, the coefficients of the variable-step BDF, the step
   * sizes, order, phase and counters. IDA's public interface neither reads nor sets these, so
   * the functions read and set IDA's memory record directly (ida_impl.h, installed with
   * SUNDIALS): the one place that depends on its layout. With them a restarted MultibodyBDF
   * continues bit for bit.
   */
  namespace ida_memory_checkpoint
  {
    /** Put the history of the IDA memory @p ida_memory (from IDACreate; vectors of length
     *  @p size) into @p c. */
    void
    save(void *ida_memory, unsigned int size, Checkpoint &c);
    /** Set the history of @p ida_memory from @p c; an InputError when @p c holds the history
     *  of another BDF (another maximum order, or vectors not of length @p size). */
    void
    load(const Checkpoint &c, unsigned int size, void *ida_memory);
  } // namespace ida_memory_checkpoint
} // namespace flexmbd
