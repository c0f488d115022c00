// All circumcentric Hodge stars ⋆0..⋆n of the unit box (Example 42 split),
// against building the complex with all d_k in the same run, and against
// the stars' compute floor: the same computation on boxes small enough
// for the caches (n = 6 and 8, all their arrays in L2), timed per
// tetrahedron by the difference of the two (which cancels the fixed cost
// of a Geometry) and scaled to the box's count. With JOB = 1 instead the
// assembly job of a Poisson solve, alone in its process: a fresh complex,
// its weak Laplacian d0ᵀ⋆1d0 and ⋆0 (docs/performance.md). THREADS: the
// complex's and the geometry's `threads` option (0: the hardware's).
//
//   bench_geometry [N=56] [repetitions=4] [JOB=0] [THREADS=0]

#include <dec/complex.hpp>
#include <dec/generators.hpp>
#include <dec/geometry.hpp>

#include "bench_support.hpp"

#include <malloc.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <vector>

namespace {
using dec::bench::Clock;
using dec::bench::median;
using dec::bench::peak_rss;
using dec::bench::seconds;
}  // namespace

int main(int argc, char** argv) {
  const dec::bench::Arguments args(argc, argv,
                                  "bench_geometry [N=56 (1..400)] [REPS=4 (2..1000)] [JOB=0 (0..1)] [THREADS=0 (0..64)]");
  args.at_most(4);
  const int n = static_cast<int>(args.integer(1, 56, 1, 400));
  const int reps = static_cast<int>(args.integer(2, 4, 2, 1000));
  const bool laplacian_job = args.integer(3, 0, 0, 1) == 1;
  const int threads = static_cast<int>(args.integer(4, 0, 0, 64));
  dec::BuildOptions build_options;
  build_options.threads = threads;
  dec::GeometryOptions geometry_options;
  geometry_options.threads = threads;
  // Repetitions after the first reuse the heap's pages (as a long-running
  // program would): the first is reported as cold, the median of the rest
  // as warm.
  mallopt(M_MMAP_THRESHOLD, 1 << 30);
  mallopt(M_TRIM_THRESHOLD, -1);
  const dec::Mesh mesh = dec::box(n);
  if (laplacian_job) {
    std::vector<double> job;
    double check = 0;
    for (int r = 0; r < reps; ++r) {
      const auto t0 = Clock::now();
      const dec::SimplicialComplex K(mesh.simplices, mesh.vertices, build_options);
      const dec::Geometry G(K, geometry_options);
      check += static_cast<double>(G.weak_laplacian(0).nonZeros()) + G.hodge_star(0).sum();
      job.push_back(seconds(t0));
    }
    std::printf("box n=%d: complex + weak_laplacian(0) + star0: cold %.3f s, warm (median of %d) %.3f s; peak RSS %.0f "
                "bytes/tet (checksum %.6g)\n",
                n, job[0], reps - 1, median(std::vector<double>(job.begin() + 1, job.end())),
                static_cast<double>(peak_rss()) / (6.0 * n * n * n), check);
    return 0;
  }
  std::vector<double> build, stars;
  long rss_complex = 0, rss_stars = 0;
  double T = 0, check = 0;
  for (int r = 0; r < reps; ++r) {
    auto t0 = Clock::now();
    const dec::SimplicialComplex K(mesh.simplices, mesh.vertices, build_options);
    for (int k = 1; k <= K.dimension(); ++k) K.boundary(k);
    build.push_back(seconds(t0));
    rss_complex = std::max(rss_complex, peak_rss());
    T = static_cast<double>(K.num_top_simplices());
    t0 = Clock::now();
    const dec::Geometry G(K, geometry_options);
    for (int k = 0; k <= K.dimension(); ++k) check += G.hodge_star(k).sum();
    stars.push_back(seconds(t0));
    rss_stars = std::max(rss_stars, peak_rss());
  }
  std::printf("box n=%d: %.0f tetrahedra\n", n, T);
  std::printf("cold (first repetition): complex + all d_k %.3f s; all stars %.3f s\n", build[0], stars[0]);
  build.erase(build.begin());
  stars.erase(stars.begin());
  if (build.empty()) return 0;
  std::printf("warm (median of %zu): complex + all d_k %.3f s; all stars star0..star3 (volumes and dual"
              " volumes) %.3f s; ratio stars / complex %.2f\n",
              build.size(), median(build), median(stars), median(stars) / median(build));
  std::printf("peak RSS: %.0f bytes/tet after the complex, %.0f with the stars (checksum %.6g)\n", rss_complex / T,
              rss_stars / T, check);
  // The compute floor, on one thread: all stars of a box whose arrays stay
  // in cache, repeated for at least 0.3 s; per tetrahedron from box(8)
  // minus box(6) (the fixed cost of a Geometry cancels).
  dec::GeometryOptions one_thread;
  one_thread.threads = 1;
  auto in_cache = [&](int m) {
    const dec::Mesh small = dec::box(m);
    const dec::SimplicialComplex K = small.complex();
    for (int k = 1; k <= K.dimension(); ++k) K.boundary(k);
    std::vector<double> per_run;
    for (int round = 0; round < 5; ++round) {
      long runs = 0;
      const auto t0 = Clock::now();
      do {
        const dec::Geometry G(K, one_thread);
        for (int k = 0; k <= K.dimension(); ++k) check += G.hodge_star(k)[0];
        ++runs;
      } while (seconds(t0) < 0.06);
      per_run.push_back(seconds(t0) / static_cast<double>(runs));
    }
    return std::make_pair(*std::min_element(per_run.begin(), per_run.end()),
                          static_cast<double>(K.num_top_simplices()));
  };
  const auto [t6, T6] = in_cache(6);
  const auto [t8, T8] = in_cache(8);
  const double per_tet = (t8 - t6) / (T8 - T6);
  const double floor = per_tet * T;
  std::printf("compute floor (the same stars in cache, one thread): %.1f ns/tet, %.3f s for %.0f tets; warm stars / "
              "floor %.2f (threads=%d) (checksum %.6g)\n",
              per_tet * 1e9, floor, T, median(stars) / floor, threads, check);
  return 0;
}
