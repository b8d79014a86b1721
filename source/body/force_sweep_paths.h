#pragma once

#include <flexmbd/body/force_sweep_data.h>

// The vectorized force sweeps, one namespace per instruction set (source/body/
// force_sweep_<isa>.cc, each compiled with its own flags). Only declarations here.
namespace flexmbd
{
  namespace force_sweep_sse2
  {
    void
    sweep_2_lanes(const ForceSweepData &, unsigned int, unsigned int, ForceSweepOutput &);
  } // namespace force_sweep_sse2
  namespace force_sweep_avx2
  {
    void
    sweep_4_lanes(const ForceSweepData &, unsigned int, unsigned int, ForceSweepOutput &);
    void
    sweep_8_lanes(const ForceSweepData &, unsigned int, unsigned int, ForceSweepOutput &);
  } // namespace force_sweep_avx2
  namespace force_sweep_avx512
  {
    void
    sweep_8_lanes(const ForceSweepData &, unsigned int, unsigned int, ForceSweepOutput &);
  } // namespace force_sweep_avx512
} // namespace flexmbd
