#pragma once

#include <flexmbd/base/named_choice.h>

#include <string>

namespace flexmbd
{
  /**
   * The code that runs the explicit force sweep (InternalForceOperator):
   *  - scalar: deal.II's MatrixFree and FEEvaluation, one cell at a time (Debian's deal.II is
   *    built without SIMD: VectorizedArray<double> has width 1); the reference;
   *  - sse2, avx2, avx512: our own sum-factorized kernel over batches of 2, 4 or 8 cells, one
   *    per SIMD lane, each compiled for its instruction set;
   *  - automatic: the widest the processor that runs the program supports.
   * The choice is made at run time, not at build time: one binary built on a cluster's login
   * node runs the widest path each compute node has, and never an instruction it lacks.
   */
  enum class ForceKernelPath
  {
    automatic,
    scalar,
    sse2,
    avx2,
    avx512,
    /** The AVX2 build of the 8-lane kernel (two registers per lane group): runs the AVX-512
     *  path's lane logic on a processor without AVX-512. For the tests; not a .prm choice. */
    avx2_8_lanes
  };

  /** The .prm's names (Explicit/Force kernel). */
  inline constexpr NamedChoices<ForceKernelPath, 5> force_kernel_path_names{
      {{ForceKernelPath::automatic, "Automatic"},
       {ForceKernelPath::scalar, "Scalar"},
       {ForceKernelPath::sse2, "SSE2"},
       {ForceKernelPath::avx2, "AVX2"},
       {ForceKernelPath::avx512, "AVX-512"}}};

  /** Cells per batch (SIMD lanes of doubles) of @p path; 1 for scalar. */
  unsigned int
  force_kernel_lanes(ForceKernelPath path);

  /** Whether this build has @p path and the processor running it can execute it. */
  bool
  force_kernel_available(ForceKernelPath path);

  /** @p requested, or for automatic the widest available path. Throws InputError if @p
   *  requested is not available here (named, with what the processor offers). */
  ForceKernelPath
  resolve_force_kernel(ForceKernelPath requested);

  /** "AVX2 (4 lanes)": what run_info.json and the log call the path. */
  std::string
  force_kernel_description(ForceKernelPath path);
} // namespace flexmbd
