// The force sweep for avx512, compiled with -mavx512f -mfma (8 doubles per register)
// (CMakeLists.txt). Called only when the processor has it (force_kernel_path.cc).
#include "force_sweep_paths.h"

namespace flexmbd::force_sweep_avx512
{
#include "force_sweep_kernel.h"

  void
  sweep_8_lanes(const ForceSweepData &d,
                const unsigned int    first,
                const unsigned int    last,
                ForceSweepOutput     &out)
  {
    sweep_with_lanes<8>(d, first, last, out);
  }
} // namespace flexmbd::force_sweep_avx512
