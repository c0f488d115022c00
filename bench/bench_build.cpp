// Building a complex and all its boundary operators d_k = ∂_{k+1}ᵀ for a
// box of about 10^6 tetrahedra (Example 42 split), against a baseline in
// the same run: std::sort of as many 64-bit face keys as the build
// enumerates (6 edges + 4 triangles + 1 tetrahedron per tetrahedron).
//
//   bench_build [N=56] [repetitions=5]
//
// Reports
// - cold: the first build in a fresh process (fresh pages are slow on
//   these machines: build notes), and that process's peak resident memory
//   per tetrahedron, total and above the generated input mesh;
// - warm: median of repeated builds in one process whose allocator keeps
//   freed memory (M_MMAP_THRESHOLD / M_TRIM_THRESHOLD raised), interleaved
//   with the baseline sort on a pre-allocated array.

#include <dec/complex.hpp>
#include <dec/generators.hpp>

#include "bench_support.hpp"

#include <malloc.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <vector>

namespace {

using Clock = std::chrono::steady_clock;

double seconds(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double>(b - a).count(); }

long peak_rss_bytes() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss * 1024L;
}

long current_rss_bytes() {
  long pages = 0, resident = 0;
  if (FILE* f = std::fopen("/proc/self/statm", "r")) {
    if (std::fscanf(f, "%ld %ld", &pages, &resident) != 2) resident = 0;
    std::fclose(f);
  }
  return resident * sysconf(_SC_PAGESIZE);
}

// Build + every boundary operator; returns a checksum so nothing is elided.
long long build_all(const dec::Mesh& mesh) {
  const dec::SimplicialComplex K(mesh.simplices.cast<int>(), mesh.vertices);
  long long nnz = 0;
  for (int k = 1; k <= K.dimension(); ++k) nnz += K.boundary(k).nonZeros();
  return nnz;
}

// The baseline's keys: every edge, triangle and tetrahedron occurrence of
// the mesh, packed (21 bits per vertex; tetrahedra fold their fourth
// vertex in), in generation order, as a face enumeration would see them.
std::vector<std::uint64_t> face_keys(const dec::Mesh& mesh) {
  std::vector<std::uint64_t> keys;
  keys.reserve(static_cast<std::size_t>(mesh.simplices.rows()) * 11);
  for (dec::Index t = 0; t < mesh.simplices.rows(); ++t) {
    std::uint64_t v[4];
    for (int i = 0; i < 4; ++i) v[i] = static_cast<std::uint64_t>(mesh.simplices(t, i));
    std::sort(v, v + 4);
    for (int a = 0; a < 4; ++a)
      for (int b = a + 1; b < 4; ++b) keys.push_back(v[a] << 42 | v[b] << 21);
    for (int skip = 0; skip < 4; ++skip) {
      std::uint64_t key = 0;
      for (int i = 0; i < 4; ++i)
        if (i != skip) key = key << 21 | v[i];
      keys.push_back(key);
    }
    keys.push_back(((v[0] << 21 | v[1]) << 21 | v[2]) * 0x9E3779B97F4A7C15ULL ^ v[3]);
  }
  return keys;
}

struct ColdResult {
  double generate_s, build_s;
  long rss_after_mesh, peak_rss;
};

ColdResult cold_run(int n) {
  int fds[2];
  if (pipe(fds) != 0) std::exit(2);
  const pid_t pid = fork();
  if (pid == 0) {
    close(fds[0]);
    ColdResult r{};
    const auto t0 = Clock::now();
    const dec::Mesh mesh = dec::box(n, dec::CubeSplit::example42);
    const auto t1 = Clock::now();
    r.rss_after_mesh = current_rss_bytes();
    const long long check = build_all(mesh);
    const auto t2 = Clock::now();
    r.generate_s = seconds(t0, t1);
    r.build_s = seconds(t1, t2);
    r.peak_rss = peak_rss_bytes();
    if (check <= 0) std::exit(3);
    if (write(fds[1], &r, sizeof r) != static_cast<ssize_t>(sizeof r)) std::_Exit(4);
    std::_Exit(0);
  }
  close(fds[1]);
  ColdResult r{};
  if (read(fds[0], &r, sizeof r) != static_cast<ssize_t>(sizeof r)) std::exit(5);
  int status = 0;
  waitpid(pid, &status, 0);
  return r;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  const dec::bench::Arguments args(argc, argv, "bench_build [N=56 (1..400)] [REPS=5 (1..1000)]");
  args.at_most(2);
  const int n = static_cast<int>(args.integer(1, 56, 1, 400));
  const int reps = static_cast<int>(args.integer(2, 5, 1, 1000));

  const ColdResult cold = cold_run(n);

  mallopt(M_MMAP_THRESHOLD, 1 << 30);
  mallopt(M_TRIM_THRESHOLD, -1);
  const dec::Mesh mesh = dec::box(n, dec::CubeSplit::example42);
  const double T = static_cast<double>(mesh.simplices.rows());
  const std::vector<std::uint64_t> keys = face_keys(mesh);
  std::vector<std::uint64_t> work(keys.size());
  std::vector<double> build_times, sort_times;
  build_all(mesh);  // warm the heap
  for (int r = 0; r < reps; ++r) {
    auto t0 = Clock::now();
    const long long check = build_all(mesh);
    auto t1 = Clock::now();
    build_times.push_back(seconds(t0, t1));
    std::copy(keys.begin(), keys.end(), work.begin());
    t0 = Clock::now();
    std::sort(work.begin(), work.end());
    t1 = Clock::now();
    sort_times.push_back(seconds(t0, t1));
    if (check <= 0 || work.front() > work.back()) return 3;
  }
  const double build = median(build_times), sort = median(sort_times);
  std::printf("box n=%d (Example 42 split): %.0f tetrahedra, %.0f vertices\n", n, T,
              static_cast<double>(mesh.vertices.rows()));
  std::printf("cold (fresh process): generate %.3f s, build + all d_k %.3f s\n", cold.generate_s, cold.build_s);
  std::printf("peak resident memory: %.0f bytes/tet in all, %.0f bytes/tet above the input mesh\n",
              cold.peak_rss / T, (cold.peak_rss - cold.rss_after_mesh) / T);
  std::printf("warm, median of %d: build + all d_k %.3f s; baseline std::sort of %zu keys %.3f s\n", reps, build,
              keys.size(), sort);
  std::printf("ratio build / baseline: %.2f\n", build / sort);
  return 0;
}
