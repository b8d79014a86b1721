// Benchmark (not a test): what this machine can do, for the flop and bandwidth account of the
// hot loops in doc/benchmarks.md. Built and run by benchmarks/machine_limits.py:
//  - double-precision FMA throughput of one core and of all cores (12 independent chains of
//    W-lane FMAs, W = 4 with AVX2, 8 with AVX-512, 2 with SSE2 and no FMA: mul + add),
//  - memory bandwidth of a triad a = b + s c over arrays far larger than the caches, one and
//    all cores,
//  - the same triad over 5265-entry arrays (the default three-bar's DoFs: in L1/L2).
#include <chrono>
#include <cstdio>
#include <thread>
#include <vector>

#if defined(__AVX512F__)
constexpr int W = 8;
#elif defined(__AVX__)
constexpr int W = 4;
#else
constexpr int W = 2;
#endif
typedef double V __attribute__((vector_size(8 * W)));

static double
seconds_since(const std::chrono::steady_clock::time_point &t0)
{
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// 12 chains: enough to cover the FMA latency (4-5 cycles) on 2 pipes.
static double
fma_gflops(long n)
{
  V a[12], x = {}, y = {};
  x += 1.0 + 1e-9;
  y += 1e-9;
  for (int k = 0; k < 12; ++k)
    a[k] = x * (k + 1.0);
  const auto t0 = std::chrono::steady_clock::now();
  for (long i = 0; i < n; ++i)
#pragma GCC unroll 12
    for (int k = 0; k < 12; ++k)
      a[k] = a[k] * x + y;
  const double s   = seconds_since(t0);
  double       sum = 0.0;
  for (int k = 0; k < 12; ++k)
    for (int l = 0; l < W; ++l)
      sum += a[k][l];
  if (sum == 42.0)
    std::printf("%g\n", sum); // keep the loop
  return 2.0 * W * 12.0 * n / s * 1e-9;
}

static double
triad_gbytes(std::size_t size, int repeats)
{
  std::vector<double> a(size, 0.0), b(size, 1.0), c(size, 2.0);
  const auto          t0 = std::chrono::steady_clock::now();
  for (int r = 0; r < repeats; ++r)
    {
      double *pa = a.data();
      const double *pb = b.data(), *pc = c.data();
      for (std::size_t i = 0; i < size; ++i)
        pa[i] = pb[i] + 0.5 * pc[i];
      if (a[size / 2] == 42.0)
        std::printf("x\n");
    }
  return 3.0 * 8.0 * size * repeats / seconds_since(t0) * 1e-9;
}

template <typename F>
static double
on_all_cores(unsigned int cores, F f)
{
  std::vector<double>      result(cores);
  std::vector<std::thread> threads;
  for (unsigned int c = 0; c < cores; ++c)
    threads.emplace_back([&, c]() { result[c] = f(); });
  double total = 0.0;
  for (unsigned int c = 0; c < cores; ++c)
    {
      threads[c].join();
      total += result[c];
    }
  return total;
}

int
main()
{
  const unsigned int cores = std::thread::hardware_concurrency();
  const long         n     = 200000000L / W;
  std::printf("lanes %d, cores %u\n", W, cores);
  std::printf("fma_gflops_1_core %.1f\n", fma_gflops(n));
  std::printf("fma_gflops_all_cores %.1f\n", on_all_cores(cores, [&]() { return fma_gflops(n); }));
  std::printf("triad_gbytes_1_core %.1f\n", triad_gbytes(20000000, 10));
  std::printf("triad_gbytes_all_cores %.1f\n",
              on_all_cores(cores, [&]() { return triad_gbytes(20000000, 10); }));
  std::printf("triad_gbytes_5265_1_core %.1f\n", triad_gbytes(5265, 200000));
  return 0;
}
