// Wedges of dual cochains (wedge.hpp): the dual–dual and the general
// primal–dual wedge, on Kuhn grids in 2, 3 and 4 dimensions (plain, where
// the Kuhn simplices of a cube share its centre, and jittered), against
// the exact values of constant forms computed here from the de Rham map
// and the Hodge star of R^n; and Definition 8.2 of the DEC paper as
// printed, whose inconsistency is why the library does not use it.

#include <dec/de_rham.hpp>
#include <dec/generators.hpp>
#include <dec/geometry.hpp>
#include <dec/wedge.hpp>

#include "surfaces_support.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <Eigen/LU>

#include <random>
#include <vector>

namespace dec {
namespace {

using test::jittered;
using test::random_cochain;

// Constant forms on R^n in the lexicographic basis dx^I of de_rham.hpp.
struct Forms {
  int n;
  std::vector<std::vector<std::vector<int>>> basis;  // [m]: the multi-indices i1 < … < im
  explicit Forms(int dimension) : n(dimension), basis(static_cast<std::size_t>(dimension + 1)) {
    for (unsigned mask = 0; mask < (1u << n); ++mask) {
      std::vector<int> I;
      for (int i = 0; i < n; ++i)
        if (mask >> i & 1u) I.push_back(i);
      basis[I.size()].push_back(I);
    }
    for (auto& list : basis) std::sort(list.begin(), list.end());
  }
  int index(int m, const std::vector<int>& I) const {
    const auto& list = basis[static_cast<std::size_t>(m)];
    return static_cast<int>(std::find(list.begin(), list.end(), I) - list.begin());
  }
  static int parity(std::vector<int> p) {  // the sign of the permutation sorting p
    int sign = 1;
    for (std::size_t i = 0; i < p.size(); ++i)
      for (std::size_t j = i + 1; j < p.size(); ++j)
        if (p[i] > p[j]) sign = -sign;
    return sign;
  }
  // ⋆ of R^n with its standard orientation: ⋆dx^I = sign(I, I^c) dx^{I^c}.
  Eigen::VectorXd star(int m, const Eigen::VectorXd& a) const {
    Eigen::VectorXd out = Eigen::VectorXd::Zero(static_cast<Index>(basis[static_cast<std::size_t>(n - m)].size()));
    for (std::size_t c = 0; c < basis[static_cast<std::size_t>(m)].size(); ++c) {
      std::vector<int> I = basis[static_cast<std::size_t>(m)][c], J;
      for (int i = 0; i < n; ++i)
        if (std::find(I.begin(), I.end(), i) == I.end()) J.push_back(i);
      std::vector<int> IJ = I;
      IJ.insert(IJ.end(), J.begin(), J.end());
      out[index(n - m, J)] = parity(IJ) * a[static_cast<Index>(c)];
    }
    return out;
  }
  Eigen::VectorXd inverse_star(int m, const Eigen::VectorXd& a) const {  // on m-forms
    return ((m * (n - m)) % 2 == 0 ? 1.0 : -1.0) * star(n - m, a);
  }
  Eigen::VectorXd wedge(int k, const Eigen::VectorXd& a, int l, const Eigen::VectorXd& b) const {
    Eigen::VectorXd out = Eigen::VectorXd::Zero(static_cast<Index>(basis[static_cast<std::size_t>(k + l)].size()));
    for (std::size_t i = 0; i < basis[static_cast<std::size_t>(k)].size(); ++i)
      for (std::size_t j = 0; j < basis[static_cast<std::size_t>(l)].size(); ++j) {
        std::vector<int> IJ = basis[static_cast<std::size_t>(k)][i];
        const auto& J = basis[static_cast<std::size_t>(l)][j];
        IJ.insert(IJ.end(), J.begin(), J.end());
        std::vector<int> K = IJ;
        std::sort(K.begin(), K.end());
        if (std::adjacent_find(K.begin(), K.end()) != K.end()) continue;
        out[index(k + l, K)] += parity(IJ) * a[static_cast<Index>(i)] * b[static_cast<Index>(j)];
      }
    return out;
  }
  Eigen::VectorXd random(int m, unsigned seed) const {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(-1, 1);
    Eigen::VectorXd a(static_cast<Index>(basis[static_cast<std::size_t>(m)].size()));
    for (Index i = 0; i < a.size(); ++i) a[i] = u(rng);
    return a;
  }
};

// R(q) of a constant m-form.
Eigen::VectorXd de_rham_of(const SimplicialComplex& K, int m, const Eigen::VectorXd& q) {
  return de_rham(
             K, m, [&](const Eigen::VectorXd&) { return q; }, 0)
      .values();
}

// The dual cochain ⋆_{n−k} R(q) of the constant (n−k)-form q: the dual
// k-form ⋆_o q.
Eigen::VectorXd dual_of(const Geometry& G, int r, const Eigen::VectorXd& q) {
  return G.hodge_star(r).cwiseProduct(de_rham_of(G.complex(), r, q));
}

// The orientation o of the complex against R^n's: its consistent
// orientation on the first top simplex against the sign of det[v_i − v_0].
double orientation_of(const SimplicialComplex& K) {
  const int n = K.dimension();
  const IndexMatrixView t = K.simplices(n);
  Eigen::MatrixXd E(n, n);
  for (int j = 0; j < n; ++j) E.col(j) = (K.positions().row(t(0, j + 1)) - K.positions().row(t(0, 0))).transpose();
  return K.orientation().sign[0] * (E.determinant() < 0 ? -1.0 : 1.0);
}

double scale_of(const Eigen::VectorXd& x) { return std::max(1e-300, x.cwiseAbs().maxCoeff()); }

std::vector<Mesh> flat_meshes(int n) {
  const int cells = n == 4 ? 2 : 3;
  return {kuhn_grid(n, cells), jittered(kuhn_grid(n, cells), 1.0 / cells, 40 + n)};
}

// α̂ = ⋆R(⋆_o⁻¹ a) and β̂ = ⋆R(⋆_o⁻¹ b) for constant a, b: α̂ ∧ β̂ is
// ⋆R(⋆_o⁻¹ (a ∧ b)) to round-off, in every degree, where the Kuhn
// simplices share circumcentres and where the jitter puts them outside.
TEST(DualDualWedge, IsExactOnConstantFormsOfFlatMeshes) {
  for (int n = 2; n <= 4; ++n) {
    const Forms F(n);
    for (const Mesh& mesh : flat_meshes(n)) {
      const SimplicialComplex K = mesh.complex();
      const Geometry G(K);
      const double o = orientation_of(K);
      for (int k = 0; k <= n; ++k)
        for (int l = 0; k + l <= n; ++l) {
          const Eigen::VectorXd a = F.random(k, 3 + k), b = F.random(l, 11 + l);
          const Eigen::VectorXd alpha = dual_of(G, n - k, o * F.inverse_star(k, a));
          const Eigen::VectorXd beta = dual_of(G, n - l, o * F.inverse_star(l, b));
          const Eigen::VectorXd expected = dual_of(G, n - k - l, o * F.inverse_star(k + l, F.wedge(k, a, l, b)));
          const Eigen::VectorXd got = dual_dual_wedge(G, k, alpha, l, beta);
          EXPECT_LT((got - expected).cwiseAbs().maxCoeff(), 1e-12 * scale_of(expected))
              << "n = " << n << ", k = " << k << ", l = " << l;
        }
    }
  }
}

TEST(PrimalDualWedge, IsExactOnConstantFormsInEveryDegree) {
  for (int n = 2; n <= 4; ++n) {
    const Forms F(n);
    for (const Mesh& mesh : flat_meshes(n)) {
      const SimplicialComplex K = mesh.complex();
      const Geometry G(K);
      const double o = orientation_of(K);
      for (int k = 0; k <= n; ++k)
        for (int l = 0; k + l <= n; ++l) {
          const Eigen::VectorXd a = F.random(k, 5 + k), b = F.random(l, 13 + l);
          const Eigen::VectorXd alpha = de_rham_of(K, k, a);
          const Eigen::VectorXd beta = dual_of(G, n - l, o * F.inverse_star(l, b));
          const Eigen::VectorXd expected = dual_of(G, n - k - l, o * F.inverse_star(k + l, F.wedge(k, a, l, b)));
          const Eigen::VectorXd got = primal_dual_wedge(G, k, alpha, l, beta);
          EXPECT_LT((got - expected).cwiseAbs().maxCoeff(), 1e-12 * scale_of(expected))
              << "n = " << n << ", k = " << k << ", l = " << l;
        }
    }
  }
}

TEST(DualDualWedge, IsGradedAnticommutativeBitForBit) {
  for (int n = 2; n <= 4; ++n) {
    const SimplicialComplex K = jittered(kuhn_grid(n, 2), 0.5, 7 + n).complex();
    const Geometry G(K);
    for (int k = 0; k <= n; ++k)
      for (int l = 0; k + l <= n; ++l) {
        const Eigen::VectorXd a = random_cochain(K, n - k, 17 + k), b = random_cochain(K, n - l, 19 + l);
        const Eigen::VectorXd ab = dual_dual_wedge(G, k, a, l, b), ba = dual_dual_wedge(G, l, b, k, a);
        const Eigen::VectorXd expected = (k * l) % 2 == 0 ? ab : Eigen::VectorXd(-ab);
        EXPECT_TRUE(ba == expected) << "n = " << n << ", k = " << k << ", l = " << l;
        if (k == l && k % 2 == 1) {
          EXPECT_EQ(dual_dual_wedge(G, k, a, k, a).cwiseAbs().maxCoeff(), 0.0) << n << " " << k;
        }
      }
  }
}

// Renumbering the vertices reorients simplices, and with them their dual
// cells; the cochains move with their signs and so does the product.
TEST(DualDualWedge, IsIndependentOfTheVertexNumbering) {
  const Mesh m = jittered(kuhn_grid(3, 2), 0.5, 23);
  const SimplicialComplex K = m.complex();
  const test::Reversed reversed(m);
  const Geometry GK(K), GR(reversed.complex);
  for (int k = 0; k <= 3; ++k)
    for (int l = 0; k + l <= 3; ++l) {
      const Eigen::VectorXd a = random_cochain(K, 3 - k, 29 + k), b = random_cochain(K, 3 - l, 31 + l);
      const Eigen::VectorXd here = reversed.move(K, 3 - k - l, dual_dual_wedge(GK, k, a, l, b));
      const Eigen::VectorXd there = dual_dual_wedge(GR, k, reversed.move(K, 3 - k, a), l, reversed.move(K, 3 - l, b));
      // (Round-off relative to the largest value: the jittered cells' stars span three decades.)
      EXPECT_LT((here - there).cwiseAbs().maxCoeff(), 1e-10 * scale_of(here)) << k << " " << l;
      const Eigen::VectorXd p = random_cochain(K, k, 37 + k);
      const Eigen::VectorXd mixed_here = reversed.move(K, 3 - k - l, primal_dual_wedge(GK, k, p, l, b));
      const Eigen::VectorXd mixed_there =
          primal_dual_wedge(GR, k, reversed.move(K, k, p), l, reversed.move(K, 3 - l, b));
      EXPECT_LT((mixed_here - mixed_there).cwiseAbs().maxCoeff(), 1e-10 * scale_of(mixed_here)) << k << " " << l;
    }
}

// Smooth forms: a(x) = (sin x cos y, x y²) · dx, b(x) = (cos(x + y), e^{x/2}) ·
// dx on the unit square, dual 1-forms ⋆R(⋆⁻¹ a) and ⋆R(⋆⁻¹ b); α̂ ∧ β̂
// against ⋆R(⋆⁻¹ (a ∧ b)) on Kuhn grids of 4 … 64 squares a side, plain
// and jittered. The error of the densities on the dual 2-cells (inner
// vertices), in L² relative to the exact values', falls at first order.
TEST(DualDualWedge, ConvergesOnSmoothForms) {
  const auto a = [](const Eigen::VectorXd& x) {
    return Eigen::Vector2d(std::sin(x[0]) * std::cos(x[1]), x[0] * x[1] * x[1]);
  };
  const auto b = [](const Eigen::VectorXd& x) { return Eigen::Vector2d(std::cos(x[0] + x[1]), std::exp(x[0] / 2)); };
  for (double jitter : {0.0, 0.1, 0.3}) {
    std::vector<double> errors;
    for (int cells : {4, 8, 16, 32, 64}) {
      const SimplicialComplex K = jittered(kuhn_grid(2, cells), 1.0 / cells, 3, jitter).complex();
      const Geometry G(K);
      const double o = orientation_of(K);
      // ⋆⁻¹ of a 1-form in R² (⋆dx = dy, ⋆dy = −dx, ⋆⁻¹ = −⋆): (a_x, a_y) → (a_y, −a_x).
      const auto primal_of = [&](auto form) {
        return de_rham(K, 1,
                       [&, form](const Eigen::VectorXd& x) {
                         const Eigen::Vector2d v = form(x);
                         return Eigen::VectorXd(o * Eigen::Vector2d(v[1], -v[0]));
                       })
            .values();
      };
      const Eigen::VectorXd alpha = G.hodge_star(1).cwiseProduct(primal_of(a));
      const Eigen::VectorXd beta = G.hodge_star(1).cwiseProduct(primal_of(b));
      // ⋆⁻¹ (a ∧ b) = (a_x b_y − a_y b_x) as a function: its values at the vertices.
      Eigen::VectorXd expected(K.num_vertices());
      for (Index v = 0; v < K.num_vertices(); ++v) {
        const Eigen::VectorXd x = K.positions().row(v).transpose();
        const Eigen::Vector2d p = a(x), q = b(x);
        expected[v] = o * (p[0] * q[1] - p[1] * q[0]) * G.hodge_star(0)[v];
      }
      const Eigen::VectorXd got = dual_dual_wedge(G, 1, alpha, 1, beta);
      // Vertices inside only (a boundary vertex's dual cell is cut off); the
      // densities value / |⋆v|, in the L² norm of the dual cells.
      double error2 = 0, norm2 = 0;
      for (Index v = 0; v < K.num_vertices(); ++v) {
        if (K.on_boundary(0)[v]) continue;
        const double area = G.hodge_star(0)[v], e = (got[v] - expected[v]) / area, x = expected[v] / area;
        error2 += area * e * e, norm2 += area * x * x;
      }
      errors.push_back(std::sqrt(error2 / norm2));
    }
    // Measured (docs/calculus.md): L² orders 1.6–1.8 on the plain grid,
    // about 1 jittered by 0.1 and 0.3 of the spacing, where the largest
    // error per vertex stops falling (far circumcentres of obtuse triangles).
    const double order = std::log2(errors.front() / errors.back()) / (errors.size() - 1);
    EXPECT_GT(order, 0.8) << "jitter " << jitter;
    std::printf("dual-dual wedge, smooth 1-forms, jitter %.1f: L2 relative errors", jitter);
    for (double e : errors) std::printf(" %.3g", e);
    std::printf(" (mean order %.2f)\n", order);
  }
}

// Definition 8.2 as printed, for n = 2 and k = l = 1: per triangle
// [v_0, v_1, v_2] around the dual 2-cell of a vertex (taken as v_2),
// α̂(⋆[v_0 v_2]) β̂(⋆[v_1 v_2]) − α̂(⋆[v_1 v_2]) β̂(⋆[v_0 v_2]), with the
// orientation signs of the faces. Whole dual cells enter with no metric
// weight, so on constant forms the result is off by a factor that varies
// from vertex to vertex: not consistent. The library's product is exact on
// the same input (IsExactOnConstantFormsOfFlatMeshes).
TEST(DualDualWedge, DefinitionEightTwoAsPrintedIsNotConsistent) {
  const SimplicialComplex K = jittered(kuhn_grid(2, 6), 1.0 / 6, 5).complex();
  const Geometry G(K);
  const Forms F(2);
  const double o = orientation_of(K);
  const Eigen::VectorXd a = F.random(1, 1), b = F.random(1, 2);
  const Eigen::VectorXd alpha = dual_of(G, 1, o * F.inverse_star(1, a));
  const Eigen::VectorXd beta = dual_of(G, 1, o * F.inverse_star(1, b));
  const Eigen::VectorXd expected = dual_of(G, 0, o * F.inverse_star(2, F.wedge(1, a, 1, b)));
  Eigen::VectorXd printed = Eigen::VectorXd::Zero(K.num_vertices());
  const IndexMatrixView t = K.simplices(2);
  for (Index i = 0; i < t.rows(); ++i)
    for (int c = 0; c < 3; ++c) {
      // σ^n = [v_0, v_1, v_2] with v_2 = t(i, c): the permutation's sign against t's order.
      const int v0 = t(i, (c + 1) % 3), v1 = t(i, (c + 2) % 3), v2 = t(i, c);
      const double sign = K.orientation().sign[i];  // [v0 v1 v2] is an even permutation of t's order
      const auto edge = [&](int x, int y) {         // the value on ⋆[x y] with [x y]'s order against ascending
        const Index e = K.find_simplex({std::min(x, y), std::max(x, y)});
        return std::pair<Index, double>{e, x < y ? 1.0 : -1.0};
      };
      const auto [e02, s02] = edge(v0, v2);
      const auto [e12, s12] = edge(v1, v2);
      printed[v2] += sign * (s02 * alpha[e02] * s12 * beta[e12] - s12 * alpha[e12] * s02 * beta[e02]);
    }
  double low = 1e300, high = -1e300;
  for (Index v = 0; v < K.num_vertices(); ++v) {
    if (K.on_boundary(0)[v]) continue;
    const double ratio = printed[v] / expected[v];
    low = std::min(low, ratio), high = std::max(high, ratio);
  }
  std::printf("Definition 8.2 as printed / exact on constant 1-forms (jittered Kuhn grid): %.3f .. %.3f\n", low, high);
  EXPECT_GT(high - low, 0.1);  // no single factor makes it right
}

TEST(DualDualWedge, BadInputIsRefusedByName) {
  const SimplicialComplex K = kuhn_grid(2, 2).complex();
  const Geometry G(K);
  const Eigen::VectorXd edges = Eigen::VectorXd::Zero(K.num_simplices(1));
  test::expect_input_error([&] { dual_dual_wedge(G, 2, Eigen::VectorXd::Zero(K.num_vertices()), 1, edges); },
                           {"dual_dual_wedge", "k + l <= n"});
  test::expect_input_error([&] { dual_dual_wedge(G, 1, edges, 1, Eigen::VectorXd::Zero(3)); },
                           {"dual_dual_wedge", "dual 1-cochain beta has 3 values"});
  test::expect_input_error([&] { primal_dual_wedge(G, 1, Eigen::VectorXd::Zero(2), 1, edges); },
                           {"primal_dual_wedge", "primal 1-cochain alpha"});
  // A Möbius strip has no orientation to turn the product of twisted forms back into a twisted one.
  const test::Triangles strip = test::mobius_strip(6, 2);
  Eigen::MatrixXi T(static_cast<Index>(strip.size()), 3);
  for (std::size_t i = 0; i < strip.size(); ++i)
    for (int j = 0; j < 3; ++j) T(static_cast<Index>(i), j) = strip[i][static_cast<std::size_t>(j)];
  const int V = T.maxCoeff() + 1;
  Eigen::MatrixXd X(V, 3);
  for (int v = 0; v < V; ++v) {  // a twisted band in R³
    const int i = v % 6, j = v / 6;
    const double phi = 2 * M_PI * i / 6, s = j - 1.0, twist = phi / 2;
    X.row(v) << (2 + s * std::cos(twist)) * std::cos(phi), (2 + s * std::cos(twist)) * std::sin(phi),
        s * std::sin(twist);
  }
  const SimplicialComplex M(T, X);
  const Geometry GM(M);
  test::expect_input_error(
      [&] {
        dual_dual_wedge(GM, 1, Eigen::VectorXd::Zero(M.num_simplices(1)), 1, Eigen::VectorXd::Zero(M.num_simplices(1)));
      },
      {"dual_dual_wedge", "orientable"});
  const Geometry intrinsic(K, Eigen::VectorXd::Ones(K.num_simplices(1)));
  test::expect_input_error([&] { dual_dual_wedge(intrinsic, 1, edges, 1, edges); }, {"positions"});
}

}  // namespace
}  // namespace dec
