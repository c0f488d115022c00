// The wedge of two 1-forms on the 10^6-tetrahedron box (2-forms on its
// ~2.1·10^6 triangles), against one product with d1 in the same run; the
// circumcentric shares (vertex_shares) and the cup product timed apart;
// the dual–dual and primal–dual wedges of 1-forms (dual 2-forms on the
// edges' dual cells).
//
//   bench_wedge [n=56] [repetitions=3]
//
// box(n) has 6n³ tetrahedra (n = 56: 1.05·10^6).

#include <dec/generators.hpp>
#include <dec/geometry.hpp>
#include <dec/wedge.hpp>

#include "bench_support.hpp"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <vector>

namespace {
using dec::bench::Clock;
using dec::bench::median;
using dec::bench::peak_rss;
using dec::bench::seconds;
}  // namespace

int main(int argc, char** argv) {
  const dec::bench::Arguments args(argc, argv, "bench_wedge [N=56 (1..400)] [REPS=3 (1..1000)]");
  args.at_most(2);
  const int n = static_cast<int>(args.integer(1, 56, 1, 400));
  const int reps = static_cast<int>(args.integer(2, 3, 1, 1000));
  const dec::SimplicialComplex K = dec::box(n, dec::CubeSplit::kuhn).complex();
  const dec::Geometry G(K);
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(-1, 1);
  Eigen::VectorXd a(K.num_simplices(1)), b(K.num_simplices(1));
  for (Eigen::Index i = 0; i < a.size(); ++i) a[i] = u(rng), b[i] = u(rng);
  const auto d1 = K.coboundary(1);
  Eigen::VectorXd sink = d1 * a;  // builds ∂2 and the face tables outside the timings
  const long rss_before = peak_rss();
  const auto t_shares = Clock::now();
  const Eigen::MatrixXd shares = dec::vertex_shares(G, 2);
  const double shares_s = seconds(t_shares);
  // Dual 1-forms (one value per triangle's dual edge) for the dual–dual
  // and primal–dual wedges.
  Eigen::VectorXd ad(K.num_simplices(2)), bd(K.num_simplices(2));
  for (Eigen::Index i = 0; i < ad.size(); ++i) ad[i] = u(rng), bd[i] = u(rng);
  std::vector<double> product, wedge, barycentric, cup, dual_dual, primal_dual;
  for (int r = 0; r < reps; ++r) {
    auto t0 = Clock::now();
    sink = d1 * a;
    product.push_back(seconds(t0));
    t0 = Clock::now();
    sink = dec::wedge_product(G, 1, a, 1, b);
    wedge.push_back(seconds(t0));
    t0 = Clock::now();
    sink = dec::wedge_product(K, 1, a, 1, b);
    barycentric.push_back(seconds(t0));
    t0 = Clock::now();
    sink = dec::cup_product(K, 1, a, 1, b);
    cup.push_back(seconds(t0));
    t0 = Clock::now();
    sink = dec::dual_dual_wedge(G, 1, ad, 1, bd);
    dual_dual.push_back(seconds(t0));
    t0 = Clock::now();
    sink = dec::primal_dual_wedge(G, 1, a, 1, bd);
    primal_dual.push_back(seconds(t0));
  }
  std::printf("box(%d, kuhn): %ld tetrahedra, %ld triangles, %ld edges; %d repetitions, medians\n", n,
              static_cast<long>(K.num_top_simplices()), static_cast<long>(K.num_simplices(2)),
              static_cast<long>(K.num_simplices(1)), reps);
  const double base = median(product);
  std::printf("d1 * alpha            %.4f s  (baseline)\n", base);
  std::printf("wedge, circumcentric  %.4f s  ratio %.1f (shares included; the first call of vertex_shares, with\n"
              "                      the circumcentres of edges and triangles: %.4f s)\n",
              median(wedge), median(wedge) / base, shares_s);
  std::printf("wedge, barycentric    %.4f s  ratio %.1f\n", median(barycentric), median(barycentric) / base);
  std::printf("cup product           %.4f s  ratio %.1f\n", median(cup), median(cup) / base);
  std::printf("dual-dual wedge 1, 1  %.4f s  ratio %.1f\n", median(dual_dual), median(dual_dual) / base);
  std::printf("primal-dual wedge 1, 1 %.4f s ratio %.1f\n", median(primal_dual), median(primal_dual) / base);
  std::printf("peak RSS %.0f MB, %.0f MB of it after the complex, its edges and d1 (checksum %.6g)\n",
              peak_rss() / 1048576.0, (peak_rss() - rss_before) / 1048576.0, sink.norm());
  return 0;
}
