// All circumcentric Hodge stars ⋆0..⋆n of the unit box (Example 42 split),
// against building the complex with all d_k in the same run; with JOB = 1
// instead the assembly job of a Poisson solve, alone in its process: a
// fresh complex, its weak Laplacian d0ᵀ⋆1d0 and ⋆0 (docs/performance.md).
//
//   bench_geometry [N=56] [repetitions=4] [JOB=0]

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
  const dec::bench::Arguments args(argc, argv, "bench_geometry [N=56 (1..400)] [REPS=4 (2..1000)] [JOB=0 (0..1)]");
  args.at_most(3);
  const int n = static_cast<int>(args.integer(1, 56, 1, 400));
  const int reps = static_cast<int>(args.integer(2, 4, 2, 1000));
  const bool laplacian_job = args.integer(3, 0, 0, 1) == 1;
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
      const dec::SimplicialComplex K = mesh.complex();
      const dec::Geometry G(K);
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
    const dec::SimplicialComplex K = mesh.complex();
    for (int k = 1; k <= K.dimension(); ++k) K.boundary(k);
    build.push_back(seconds(t0));
    rss_complex = std::max(rss_complex, peak_rss());
    T = static_cast<double>(K.num_top_simplices());
    t0 = Clock::now();
    const dec::Geometry G(K);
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
  return 0;
}
