// The intrinsic Delaunay triangulation of a 10^6-triangle surface, against
// building the input's complex (with the edge tables it needs) in the same
// run; peak memory reported.
//
//   bench_intrinsic [subdivisions=7] [repetitions=4]
//
// The surface is dec::irregular_icosphere(s): 60·4^s triangles, a third
// of its edges not Delaunay.

#include <dec/complex.hpp>
#include <dec/examples.hpp>
#include <dec/intrinsic.hpp>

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
  const dec::bench::Arguments args(argc, argv, "bench_intrinsic [SUBDIVISIONS=7 (0..9)] [REPS=4 (2..1000)]");
  args.at_most(2);
  const int subdivisions = static_cast<int>(args.integer(1, 7, 0, 9));
  const int reps = static_cast<int>(args.integer(2, 4, 2, 1000));
  mallopt(M_MMAP_THRESHOLD, 1 << 30);
  mallopt(M_TRIM_THRESHOLD, -1);
  const dec::Mesh mesh = dec::irregular_icosphere(subdivisions);
  std::vector<double> build, flips;
  long rss_before = 0, rss_complex = 0, rss_intrinsic = 0;
  dec::IntrinsicDelaunayReport report;
  for (int r = 0; r < reps; ++r) {
    rss_before = std::max(rss_before, peak_rss());
    auto t0 = Clock::now();
    const dec::SimplicialComplex K = mesh.complex();
    K.simplices(1);
    K.top_simplex_faces(1);
    build.push_back(seconds(t0));
    rss_complex = std::max(rss_complex, peak_rss());
    t0 = Clock::now();
    const dec::IntrinsicTriangulation T(K);
    flips.push_back(seconds(t0));
    rss_intrinsic = std::max(rss_intrinsic, peak_rss());
    report = T.report();
  }
  std::printf("irregular icosphere s=%d: %ld triangles, %d of its edges not Delaunay, %d flips, %d refused\n",
              subdivisions, static_cast<long>(mesh.simplices.rows()), report.input_non_delaunay, report.flips,
              report.refused_flips);
  std::printf("cold (first repetition): complex + edge tables %.3f s; intrinsic Delaunay %.3f s (ratio %.2f)\n",
              build[0], flips[0], flips[0] / build[0]);
  build.erase(build.begin());
  flips.erase(flips.begin());
  std::printf("warm (median of %d): complex + edge tables %.3f s; intrinsic Delaunay %.3f s (ratio %.2f)\n", reps - 1,
              median(build), median(flips), median(flips) / median(build));
  std::printf("peak RSS: mesh %.0f MB, + complex %.0f MB, + intrinsic triangulation %.0f MB\n", rss_before / 1e6,
              (rss_complex - rss_before) / 1e6, (rss_intrinsic - rss_complex) / 1e6);
  return 0;
}
