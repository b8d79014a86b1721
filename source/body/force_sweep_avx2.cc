// The force sweep for avx2, compiled with -mavx2 -mfma (4 doubles per register; the 8-lane build
// uses two) (CMakeLists.txt). Called only when the processor has it (force_kernel_path.cc).
#include "force_sweep_paths.h"

namespace flexmbd::force_sweep_avx2
{
#include "force_sweep_kernel.h"

  void
  sweep_4_lanes(const ForceSweepData &d,
                const unsigned int    first,
                const unsigned int    last,
                ForceSweepOutput     &out)
  {
    sweep_with_lanes<4>(d, first, last, out);
  }

  void
  sweep_8_lanes(const ForceSweepData &d,
                const unsigned int    first,
                const unsigned int    last,
                ForceSweepOutput     &out)
  {
    sweep_with_lanes<8>(d, first, last, out);
  }
} // namespace flexmbd::force_sweep_avx2
