// The cone / cocone homotopy operator on the unit box (Example 42 split):
// time to find the matching and to apply H once in every degree, against
// a baseline in the same run (one product with d_k = ∂_{k+1}ᵀ, the same
// O(nnz ∂) work in Eigen's SpMV); residuals and the longest gradient path;
// and the growth of the explicit cone operator's nnz with N.
//
//   bench_homotopy [N=56] [repetitions=3]

#include <dec/complex.hpp>
#include <dec/generators.hpp>
#include <dec/homotopy.hpp>

#include "bench_support.hpp"

#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <random>

namespace {
using Clock = std::chrono::steady_clock;
double seconds(Clock::time_point a) { return std::chrono::duration<double>(Clock::now() - a).count(); }
long peak_rss() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss * 1024L;
}
double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}
Eigen::VectorXd random_vector(dec::Index size, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1, 1);
  Eigen::VectorXd v(size);
  for (dec::Index i = 0; i < size; ++i) v[i] = u(rng);
  return v;
}
}  // namespace

int main(int argc, char** argv) {
  const dec::bench::Arguments args(argc, argv, "bench_homotopy [N=56 (1..400)] [REPS=3 (1..1000)]");
  args.at_most(2);
  const int n = static_cast<int>(args.integer(1, 56, 1, 400));
  const int reps = static_cast<int>(args.integer(2, 3, 1, 1000));
  const dec::Mesh mesh = dec::box(n);
  const dec::SimplicialComplex K = mesh.complex();
  for (int k = 1; k <= 3; ++k) K.boundary(k);
  const double T = static_cast<double>(K.num_top_simplices());
  const long rss_complex = peak_rss();

  std::vector<double> match_times;
  for (int r = 0; r < reps; ++r) {
    const auto t0 = Clock::now();
    const dec::HomotopyOperator H(K);
    match_times.push_back(seconds(t0));
  }
  const dec::HomotopyOperator H(K);
  const long rss_homotopy = peak_rss();
  std::printf("box n=%d: %.0f tetrahedra; root %d; critical cells per degree:", n, T, H.root());
  for (const auto& c : H.critical()) std::printf(" %zu", c.size());
  std::printf("; Betti:");
  for (int b : H.betti_numbers()) std::printf(" %d", b);
  std::printf("\nmatching (median of %d): %.3f s; peak RSS %.0f bytes/tet with the complex, %.0f with the matching\n",
              reps, median(match_times), rss_complex / T, rss_homotopy / T);

  std::mt19937 rng(1);
  for (int k = 0; k < 3; ++k) {
    const Eigen::VectorXd a = random_vector(K.num_simplices(k + 1), rng);
    std::vector<double> sweep, spmv;
    Eigen::VectorXd h, y;
    for (int r = 0; r < reps; ++r) {
      auto t0 = Clock::now();
      h = H.cocone(k, a);
      sweep.push_back(seconds(t0));
      t0 = Clock::now();
      y = K.coboundary(k) * h;
      spmv.push_back(seconds(t0));
    }
    // Residuals: Hd + dH − I on random α, and dHα − α on α = dγ.
    const Eigen::VectorXd g = random_vector(K.num_simplices(k), rng);
    Eigen::VectorXd hd = H.cocone(k, K.coboundary(k) * g);
    if (k > 0) hd += K.coboundary(k - 1) * H.cocone(k - 1, g);
    if (k == 0) hd.array() += g[H.root()];
    const double homotopy = (hd - g).cwiseAbs().maxCoeff() / g.cwiseAbs().maxCoeff();
    const Eigen::VectorXd closed = K.coboundary(k) * g;
    const double exact =
        (K.coboundary(k) * H.cocone(k, closed) - closed).cwiseAbs().maxCoeff() / closed.cwiseAbs().maxCoeff();
    std::printf("H on %d-cochains: sweep %.3f s, d_%d SpMV %.3f s (ratio %.2f); L = %d; |Ha|/|a| = %.1f;"
                " |(Hd+dH-I)g|/|g| = %.2e; |dHa-a|/|a| = %.2e\n",
                k + 1, median(sweep), k, median(spmv), median(sweep) / median(spmv), H.longest_path(k),
                h.cwiseAbs().maxCoeff() / a.cwiseAbs().maxCoeff(), homotopy, exact);
  }

  // How the residuals grow with the mesh and the root: L and the worst
  // relative residual of dHα − α over degrees, centre root against corner.
  std::printf("residual growth: N, root, longest path L per degree, max_k |dHa-a|/|a|, max_k |(Hd+dH-I)g|/|g|\n");
  for (int m : {8, 16, 32, n}) {
    const dec::SimplicialComplex S = dec::box(m).complex();
    for (int corner = 0; corner < 2; ++corner) {
      dec::MatchingOptions o;
      if (corner) o.root = 0;
      const dec::HomotopyOperator G(S, o);
      double exact = 0, homotopy = 0;
      for (int k = 0; k < 3; ++k) {
        const Eigen::VectorXd g = random_vector(S.num_simplices(k), rng);
        const Eigen::VectorXd closed = S.coboundary(k) * g;
        exact = std::max(exact, (S.coboundary(k) * G.cocone(k, closed) - closed).cwiseAbs().maxCoeff() /
                                    closed.cwiseAbs().maxCoeff());
        Eigen::VectorXd hd = G.cocone(k, closed);
        if (k > 0) hd += S.coboundary(k - 1) * G.cocone(k - 1, g);
        if (k == 0) hd.array() += g[G.root()];
        homotopy = std::max(homotopy, (hd - g).cwiseAbs().maxCoeff() / g.cwiseAbs().maxCoeff());
      }
      std::printf("  N=%2d %-6s L = %3d %3d %3d  %.2e  %.2e\n", m, corner ? "corner" : "centre", G.longest_path(0),
                  G.longest_path(1), G.longest_path(2), exact, homotopy);
    }
  }

  std::printf("explicit cone operator p_k = H_{k+1}^T: nnz against nnz of d_k\n");
  for (int m : {2, 4, 8, 12}) {
    const dec::SimplicialComplex S = dec::box(m).complex();
    const dec::HomotopyOperator G(S);
    std::printf("  n=%2d:", m);
    for (int k = 0; k < 3; ++k)
      std::printf("  p_%d %ld (d_%d %ld)", k, static_cast<long>(G.cocone_matrix(k).nonZeros()), k,
                  static_cast<long>(S.boundary(k + 1).nonZeros()));
    std::printf("\n");
  }
  return 0;
}
