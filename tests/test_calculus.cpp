// The Cochain layer (calculus.hpp): the operators compose as the
// mathematics says, and a cochain of the wrong degree, side or complex is
// refused naming what it is.

#include <dec/calculus.hpp>
#include <dec/generators.hpp>
#include <dec/wedge.hpp>

#include "test_support.hpp"

#include <gtest/gtest.h>

#include <random>

namespace dec {
namespace {

Cochain random(const SimplicialComplex& K, int k, unsigned seed, Side side = Side::primal) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  Eigen::VectorXd x(cell_count(K, k, side));
  for (Index i = 0; i < x.size(); ++i) x[i] = u(rng);
  return Cochain(K, k, x, side);
}

TEST(Calculus, StarTwiceIsTheSignAndTheOperatorsCompose) {
  for (int n = 2; n <= 3; ++n) {
    // Jittered: no zero star entry (the regular grid's diagonals have
    // them), so every degree goes there and back, the sign −1 included.
    const SimplicialComplex K = test::jittered(kuhn_grid(n, 3), 1.0 / 3, 7, 0.24).complex();
    const SimplicialComplex plain = kuhn_grid(n, 3).complex();
    const Geometry G(K);
    int round_trips = 0;
    for (int k = 0; k <= n; ++k) {
      const Cochain a = random(K, k, 3 + k);
      const Cochain dual = star(G, a);
      EXPECT_EQ(dual.side(), Side::dual);
      EXPECT_EQ(dual.degree(), n - k);
      if (G.zero_star_entries(k).size()) {  // boundary diagonals keep zero dual cells: no way back, and it says so
        test::expect_input_error([&] { star(G, dual); }, {"zero"});
        continue;
      }
      const Cochain back = star(G, dual);
      const double sign = (k * (n - k)) % 2 ? -1.0 : 1.0;
      EXPECT_LT((back.values() - sign * a.values()).cwiseAbs().maxCoeff(), 1e-12) << n << " " << k;
      ++round_trips;
    }
    if (n == 2) EXPECT_EQ(round_trips, 3);  // k = 1 among them: the sign −1
    EXPECT_GE(round_trips, 2);
    // d ∘ d = 0 through the layer, and wedge/cup agree with the functions.
    const Cochain f = random(K, 0, 1), g = random(K, 0, 2);
    EXPECT_LT(d(K, d(K, f)).values().cwiseAbs().maxCoeff(), 1e-15);
    const Cochain df = d(K, f), dg = d(K, g);
    EXPECT_EQ(wedge(G, df, dg).values(), wedge_product(G, 1, df.values(), 1, dg.values()));
    EXPECT_EQ(cup(K, df, dg).values(), cup_product(K, 1, df.values(), 1, dg.values()));
    // ♯ ∘ ♭ of a constant dual field.
    Eigen::RowVectorXd X = Eigen::RowVectorXd::LinSpaced(n, 1, 2);
    const VectorField field{X.replicate(K.num_top_simplices(), 1), Side::dual};
    const VectorField back = sharp(K, flat(G, field));
    EXPECT_EQ(back.side, Side::dual);
    EXPECT_LT((back.values.rowwise() - X).cwiseAbs().maxCoeff(), 1e-11);
    const VectorField primal{X.replicate(K.num_vertices(), 1), Side::primal};
    EXPECT_LT((flat(G, primal).values() - flat(G, field).values()).cwiseAbs().maxCoeff(), 1e-13);
    // The same to dual 1-cochains and back (Hirani's dual ♭ and ♯), from
    // a dual and from a primal field; on the plain grid too, where Kuhn
    // simplices share circumcentres.
    for (const SimplicialComplex* L : {&K, &plain}) {
      const Geometry H(*L);
      const VectorField on_top{X.replicate(L->num_top_simplices(), 1), Side::dual};
      const VectorField on_vertices{X.replicate(L->num_vertices(), 1), Side::primal};
      const Cochain dual_flat = flat(H, on_top, Side::dual);
      EXPECT_EQ(dual_flat.side(), Side::dual);
      EXPECT_EQ(dual_flat.degree(), 1);
      EXPECT_LT((flat(H, on_vertices, Side::dual).values() - dual_flat.values()).cwiseAbs().maxCoeff(), 1e-13);
      const VectorField there = sharp(H, dual_flat, Side::dual), at_vertices = sharp(H, dual_flat, Side::primal);
      EXPECT_EQ(there.side, Side::dual);
      EXPECT_LT((there.values.rowwise() - X).cwiseAbs().maxCoeff(), 1e-12);
      EXPECT_LT((at_vertices.values.rowwise() - X).cwiseAbs().maxCoeff(), 1e-12);
    }
    // Mixed wedges: dual ∧ primal = (−1)^{kl} primal ∧ dual, a dual cochain.
    for (int k = 0; k <= n; ++k)
      for (int l = 0; k + l <= n; ++l) {
        const Cochain p = random(K, k, 41 + k), q = random(K, l, 43 + l, Side::dual);
        const Cochain pq = wedge(G, p, q), qp = wedge(G, q, p);
        EXPECT_EQ(pq.side(), Side::dual);
        EXPECT_EQ(pq.degree(), k + l);
        EXPECT_TRUE(qp.values() == ((k * l) % 2 ? Eigen::VectorXd(-pq.values()) : pq.values())) << k << " " << l;
        if (2 * l <= n) EXPECT_EQ(wedge(G, q, q).values(), dual_dual_wedge(G, l, q.values(), l, q.values()));
      }
  }
}

TEST(Calculus, TheWrongDegreeSideOrComplexIsNamed) {
  const SimplicialComplex K = kuhn_grid(2, 2).complex(), other = kuhn_grid(2, 3).complex();
  const Geometry G(K);
  const Cochain a = random(K, 1, 1), dual = random(K, 1, 2, Side::dual), foreign = random(other, 1, 3);
  test::expect_input_error([&] { wedge(G, a, random(K, 2, 6, Side::dual)); },
                           {"wedge", "primal 1-cochain", "dual 2-cochain", "beyond the dimension 2"});
  test::expect_input_error([&] { sharp(G, random(K, 2, 7, Side::dual), Side::dual); }, {"sharp", "dual 2-cochain"});
  test::expect_input_error([&] { sharp(K, dual); }, {"sharp", "dual 1-cochain", "needs the geometry"});
  test::expect_input_error([&] { sharp(K, random(K, 2, 4)); }, {"sharp", "primal 2-cochain", "primal 1-cochain"});
  test::expect_input_error([&] { d(K, foreign); },
                           {"d:", "primal 1-cochain of " + std::to_string(foreign.size()), "does not belong"});
  test::expect_input_error([&] { star(G, foreign); }, {"star", "does not belong"});
  test::expect_input_error([&] { cup(K, a, random(K, 2, 5)); }, {"cup_product", "k + l <= n = 2"});
}

}  // namespace
}  // namespace dec
