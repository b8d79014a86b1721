// The force sweep for sse2, compiled with none beyond x86-64's baseline (SSE2: 2 doubles per
// register) (CMakeLists.txt). Called only when the processor has it (force_kernel_path.cc).
#include "force_sweep_paths.h"

namespace flexmbd::force_sweep_sse2
{
#include "force_sweep_kernel.h"

  void
  sweep_2_lanes(const ForceSweepData &d,
                const unsigned int    first,
                const unsigned int    last,
                ForceSweepOutput     &out)
  {
    sweep_with_lanes<2>(d, first, last, out);
  }
} // namespace flexmbd::force_sweep_sse2
