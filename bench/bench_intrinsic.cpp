// The intrinsic Delaunay triangulation of a 10^6-triangle surface, against
// building the input's complex (with the edge tables it needs) in the same
// run; peak memory reported.
//
//   bench_intrinsic [subdivisions=7] [repetitions=4]
//
// The surface is the unit icosphere with every triangle split 1-to-3 near
// the middle of an edge (as in tests/test_intrinsic_spectrum.cpp): 60·4^s
// triangles, a third of its edges not Delaunay.

#include <dec/complex.hpp>
#include <dec/examples.hpp>
#include <dec/intrinsic.hpp>

#include <malloc.h>
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <vector>

namespace {
using Clock = std::chrono::steady_clock;
double seconds(Clock::time_point a) { return std::chrono::duration<double>(Clock::now() - a).count(); }
double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}
long peak_rss() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss * 1024L;
}

dec::Mesh irregular_sphere(int subdivisions) {
  const dec::Mesh ico = dec::icosphere(subdivisions);
  dec::Mesh mesh;
  const dec::Index V = ico.vertices.rows(), T = ico.simplices.rows();
  mesh.vertices.resize(V + T, 3);
  mesh.vertices.topRows(V) = ico.vertices;
  mesh.simplices.resize(3 * T, 3);
  for (dec::Index t = 0; t < T; ++t) {
    const int a = ico.simplices(t, 0), b = ico.simplices(t, 1), c = ico.simplices(t, 2);
    const Eigen::RowVector3d p = 0.95 * 0.5 * (ico.vertices.row(a) + ico.vertices.row(b)) + 0.05 * ico.vertices.row(c);
    mesh.vertices.row(V + t) = p.normalized();
    const int q = static_cast<int>(V + t);
    mesh.simplices.row(3 * t) << a, b, q;
    mesh.simplices.row(3 * t + 1) << b, c, q;
    mesh.simplices.row(3 * t + 2) << c, a, q;
  }
  return mesh;
}
}  // namespace

int main(int argc, char** argv) {
  const int subdivisions = argc > 1 ? std::atoi(argv[1]) : 7;
  const int reps = argc > 2 ? std::max(2, std::atoi(argv[2])) : 4;
  mallopt(M_MMAP_THRESHOLD, 1 << 30);
  mallopt(M_TRIM_THRESHOLD, -1);
  const dec::Mesh mesh = irregular_sphere(subdivisions);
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
