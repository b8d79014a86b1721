#include <flexmbd/base/input_error.h>
#include <flexmbd/body/force_kernel_path.h>

namespace flexmbd
{
  bool
  force_kernel_available(const ForceKernelPath path)
  {
    // CPUID and the OS's saved register state, as libgcc reads them. Without the x86 kernels
    // (another architecture), only the baseline.
#if FLEXMBD_X86_KERNELS
    __builtin_cpu_init();
    switch (path)
      {
        case ForceKernelPath::avx2:
        case ForceKernelPath::avx2_8_lanes:
          return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
        case ForceKernelPath::avx512:
          return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("fma");
        default:
          return true;
      }
#else
    return path == ForceKernelPath::scalar || path == ForceKernelPath::sse2 ||
           path == ForceKernelPath::automatic;
#endif
  }

  unsigned int
  force_kernel_lanes(const ForceKernelPath path)
  {
    switch (path)
      {
        case ForceKernelPath::automatic:
          return force_kernel_lanes(resolve_force_kernel(path));
        case ForceKernelPath::scalar:
          return 1;
        case ForceKernelPath::sse2:
          return 2;
        case ForceKernelPath::avx2:
          return 4;
        default:
          return 8;
      }
  }

  ForceKernelPath
  resolve_force_kernel(const ForceKernelPath requested)
  {
    if (requested == ForceKernelPath::automatic)
      {
        for (const ForceKernelPath p : {ForceKernelPath::avx512, ForceKernelPath::avx2})
          if (force_kernel_available(p))
            return p;
        return ForceKernelPath::sse2;
      }
    if (!force_kernel_available(requested))
      {
        std::string offered = "Scalar, SSE2";
        if (force_kernel_available(ForceKernelPath::avx2))
          offered += ", AVX2";
        throw InputError("the " + force_kernel_description(requested) +
                         " force kernel needs a processor with " +
                         (requested == ForceKernelPath::avx512 ? "AVX-512F" : "AVX2 and FMA") +
                         "; this one runs " + offered + " (or Automatic)");
      }
    return requested;
  }

  std::string
  force_kernel_description(const ForceKernelPath path)
  {
    switch (path)
      {
        case ForceKernelPath::automatic:
          return "Automatic";
        case ForceKernelPath::scalar:
          return "Scalar (deal.II MatrixFree, 1 lane)";
        case ForceKernelPath::sse2:
          return "SSE2 (2 lanes)";
        case ForceKernelPath::avx2:
          return "AVX2 (4 lanes)";
        case ForceKernelPath::avx512:
          return "AVX-512 (8 lanes)";
        default:
          return "AVX2 (8 lanes in pairs of registers)";
      }
  }
} // namespace flexmbd
