// The machine's floors, measured in the same run as the phases they bound
// (docs/performance.md): the bandwidth of a STREAM triad on one and two
// threads, the cost of touching fresh memory per 4 KiB (with and without
// transparent huge pages), and the scalar floating-point
// rate of independent fused multiply-adds. A phase that moves B bytes,
// does F flops and touches P fresh pages cannot run faster than
// max(B / triad, F / rate) + P × page cost.
//
//   bench_floors [MiB per triad array=256] [repetitions=5]

#include "bench_support.hpp"

#include <sys/mman.h>

#include <cstdint>
#include <cstdio>
#include <fstream>
#include <memory>
#include <string>
#include <thread>
#include <vector>

namespace {

using dec::bench::Clock;
using dec::bench::seconds;

// a = b + s c over [begin, end): 24 bytes per element as STREAM counts them
// (32 with the write-allocate of a).
void triad(double* a, const double* b, const double* c, double s, std::size_t begin, std::size_t end) {
  for (std::size_t i = begin; i < end; ++i) a[i] = b[i] + s * c[i];
}

double triad_bandwidth(std::size_t n, int threads, int repetitions) {
  std::vector<double> a(n, 0.0), b(n, 1.0), c(n, 2.0);  // touched here, not in the timing
  double best = 1e300;
  for (int r = 0; r < repetitions; ++r) {
    const auto t0 = Clock::now();
    std::vector<std::thread> pool;
    for (int t = 0; t < threads; ++t)
      pool.emplace_back(triad, a.data(), b.data(), c.data(), 3.0, n * t / threads, n * (t + 1) / threads);
    for (std::thread& t : pool) t.join();
    best = std::min(best, seconds(t0));
  }
  if (a[n / 2] != 7.0) std::printf("triad: wrong result\n");
  return 24.0 * static_cast<double>(n) / best;
}

// Seconds per fresh page: map `bytes` anonymous, advise, write one byte per
// `stride`, unmap.
// AnonHugePages of this process (/proc/self/smaps_rollup), KiB.
long anon_huge_kib() {
  std::ifstream f("/proc/self/smaps_rollup");
  std::string key;
  long value = 0;
  while (f >> key) {
    if (key == "AnonHugePages:" && f >> value) return value;
    f.ignore(1 << 20, '\n');
  }
  return -1;
}

double first_touch(std::size_t bytes, std::size_t stride, int advice, long* huge_kib = nullptr) {
  void* p = mmap(nullptr, bytes, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  if (p == MAP_FAILED) return -1;
  if (advice >= 0) madvise(p, bytes, advice);
  volatile char* q = static_cast<char*>(p);
  const auto t0 = Clock::now();
  for (std::size_t i = 0; i < bytes; i += stride) q[i] = 1;
  const double s = seconds(t0);
  if (huge_kib) *huge_kib = anon_huge_kib();
  munmap(p, bytes);
  return s / static_cast<double>(bytes / stride);
}

// Flops per second of 8 independent chains of fused multiply-adds (the
// scalar peak a per-simplex kernel could reach without SIMD).
double scalar_rate() {
  double x[8] = {1.0, 1.1, 1.2, 1.3, 1.4, 1.5, 1.6, 1.7};
  const double a = 0.999999, b = 1e-7;
  const long steps = 100'000'000;
  const auto t0 = Clock::now();
  for (long i = 0; i < steps; ++i)
    for (double& v : x) v = v * a + b;
  const double s = seconds(t0);
  double sum = 0;
  for (double v : x) sum += v;
  if (sum == 0) std::printf("scalar: %g\n", sum);
  return 2.0 * 8 * static_cast<double>(steps) / s;
}

std::string huge_page_mode() {
  std::ifstream f("/sys/kernel/mm/transparent_hugepage/enabled");
  std::string line;
  std::getline(f, line);
  return line.empty() ? "unknown" : line;
}

}  // namespace

int main(int argc, char** argv) {
  const dec::bench::Arguments args(argc, argv, "bench_floors [MiB=256 (16..4096)] [REPS=5 (1..100)]");
  args.at_most(2);
  const std::size_t mib = static_cast<std::size_t>(args.integer(1, 256, 16, 4096));
  const int reps = static_cast<int>(args.integer(2, 5, 1, 100));
  const std::size_t n = mib * (1u << 20) / sizeof(double);
  const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
  std::printf("triad a = b + s c, 3 x %zu MiB, best of %d: 1 thread %.1f GB/s", mib, reps,
              triad_bandwidth(n, 1, reps) / 1e9);
  if (cores > 1) std::printf(", %u threads %.1f GB/s", cores, triad_bandwidth(n, static_cast<int>(cores), reps) / 1e9);
  std::printf(" (24 bytes per element)\n");
  const std::size_t gib = std::size_t(1) << 30;
  // Twice: the second mapping gets pages the kernel has just had back (on a
  // virtual machine the first may also pay the host's faults).
  const double first = first_touch(gib, 4096, MADV_NOHUGEPAGE), again = first_touch(gib, 4096, MADV_NOHUGEPAGE);
  std::printf("first touch of fresh anonymous memory (1 GiB), per 4 KiB page: %.2f us without huge pages (again: %.2f us)",
              1e6 * first, 1e6 * again);
  // Every 4 KiB touched in both: with huge pages a fault maps 2 MiB at once.
  long huge_kib = 0;
  const double advised = first_touch(gib, 4096, MADV_HUGEPAGE, &huge_kib);
  std::printf("; with MADV_HUGEPAGE: %.3f us, %ld MiB of it on huge pages (transparent_hugepage: %s)\n", 1e6 * advised,
              huge_kib / 1024, huge_page_mode().c_str());
  std::printf("scalar rate, 8 independent fused multiply-add chains, one thread: %.2f Gflop/s\n", scalar_rate() / 1e9);
  return 0;
}
