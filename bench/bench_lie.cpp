// ♯ of a 1-form, the contraction i_X of a 1-form and of a 2-form, and one
// Lie derivative L_X of a 1-form (Cartan's: i_X d + d i_X), central and
// upwind, on the 10^6-tetrahedron box, against one product with d1 in the
// same run (docs/calculus.md, "Speed").
//
//   bench_lie [n=56] [repetitions=3]
//
// box(n) has 6n³ tetrahedra (n = 56: 1.05·10^6). One thread.

#include <dec/contraction.hpp>
#include <dec/generators.hpp>
#include <dec/geometry.hpp>
#include <dec/sharp.hpp>

#include "bench_support.hpp"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <random>
#include <vector>

namespace {
using dec::bench::Clock;
using dec::bench::median;
using dec::bench::peak_rss;
using dec::bench::seconds;
}  // namespace

int main(int argc, char** argv) {
  const dec::bench::Arguments args(argc, argv, "bench_lie [N=56 (1..400)] [REPS=3 (1..1000)]");
  args.at_most(2);
  const int n = static_cast<int>(args.integer(1, 56, 1, 400));
  const int reps = static_cast<int>(args.integer(2, 3, 1, 1000));
  const dec::SimplicialComplex K = dec::box(n, dec::CubeSplit::kuhn).complex();
  const dec::Geometry G(K);
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(-1, 1);
  Eigen::VectorXd a(K.num_simplices(1)), b(K.num_simplices(2));
  for (Eigen::Index i = 0; i < a.size(); ++i) a[i] = u(rng);
  for (Eigen::Index i = 0; i < b.size(); ++i) b[i] = u(rng);
  // A smooth rotation, one vector per vertex.
  dec::VectorField X{Eigen::MatrixXd(K.num_vertices(), 3), dec::Side::primal};
  for (Eigen::Index v = 0; v < K.num_vertices(); ++v) {
    const Eigen::RowVector3d x = K.positions().row(v);
    X.values.row(v) << -(x[1] - 0.5), x[0] - 0.5, 0.3 * (x[2] - 0.5);
  }
  const auto d1 = K.coboundary(1);
  Eigen::VectorXd sink = d1 * a;  // builds ∂2 and the face tables outside the timings
  (void)G.volume(3);
  const long rss_before = peak_rss();
  dec::ContractionOptions upwind;
  upwind.upwind = true;
  struct Timed {
    const char* name;
    std::function<Eigen::VectorXd()> run;
    std::vector<double> times;
  };
  std::vector<Timed> cases{
      {"d1 * alpha (baseline)", [&] { return Eigen::VectorXd(d1 * a); }, {}},
      {"sharp of a 1-form (least squares)", [&] { return Eigen::VectorXd(dec::least_squares_sharp(K, a).col(0)); }, {}},
      {"i_X of a 1-form", [&] { return dec::contraction(G, X, 1, a); }, {}},
      {"i_X of a 2-form", [&] { return dec::contraction(G, X, 2, b); }, {}},
      {"L_X of a 1-form (Cartan)", [&] { return dec::lie_derivative(G, X, 1, a); }, {}},
      {"L_X of a 1-form, upwind",
       [&] {
         return dec::lie_derivative(G, X, 1, a, {dec::LieRule::cartan, upwind});
       },
       {}},
  };
  double checksum = 0;
  for (int r = 0; r < reps; ++r)
    for (Timed& c : cases) {
      const auto t0 = Clock::now();
      sink = c.run();
      c.times.push_back(seconds(t0));
      checksum += sink.norm();
    }
  std::printf(
      "box(%d, kuhn): %ld tetrahedra, %ld triangles, %ld edges; %d "
      "repetitions, medians, one thread\n",
      n, static_cast<long>(K.num_top_simplices()), static_cast<long>(K.num_simplices(2)),
      static_cast<long>(K.num_simplices(1)), reps);
  const double base = median(cases.front().times);
  for (const Timed& c : cases)
    std::printf("%-36s %.4f s  ratio %.1f\n", c.name, median(c.times), median(c.times) / base);
  std::printf(
      "peak RSS %.0f MB, %.0f MB of it after the complex, its geometry "
      "and d1 (checksum %.6g)\n",
      peak_rss() / 1048576.0, (peak_rss() - rss_before) / 1048576.0, checksum);
  return 0;
}
