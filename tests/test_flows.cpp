// Cochains under simplicial maps (flows.hpp): d commutes with the
// pull-back exactly, pull-back and push-forward are adjoint, and the
// wedge is natural under an inclusion and a renumbering.

#include <dec/flows.hpp>
#include <dec/generators.hpp>
#include <dec/geometry.hpp>
#include <dec/wedge.hpp>

#include "test_support.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace dec {
namespace {

Eigen::VectorXd integers(Index size, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> u(-9, 9);
  Eigen::VectorXd x(size);
  for (Index i = 0; i < x.size(); ++i) x[i] = u(rng);
  return x;
}

// The complex vertex of `to` at each vertex position of `from` mapped by `f`.
template <class F>
Eigen::VectorXi by_position(const SimplicialComplex& from, const SimplicialComplex& to, F f) {
  Eigen::VectorXi vertex(from.num_vertices());
  for (Index v = 0; v < from.num_vertices(); ++v) {
    const Eigen::RowVectorXd p = f(Eigen::RowVectorXd(from.positions().row(v)));
    Index best = 0;
    for (Index w = 1; w < to.num_vertices(); ++w)
      if ((to.positions().row(w) - p).norm() < (to.positions().row(best) - p).norm()) best = w;
    vertex[v] = static_cast<int>(best);
  }
  return vertex;
}

// The square grid collapsed onto its x axis: triangles go to edges (degenerate).
TEST(SimplicialMap, PullBackCommutesWithDAndIsAdjointToPushForward) {
  const SimplicialComplex square = kuhn_grid(2, 4).complex(), path = kuhn_grid(1, 4).complex();
  const SimplicialMap f(square, path, by_position(square, path, [](const Eigen::RowVectorXd& p) {
                          return Eigen::RowVectorXd::Constant(1, p[0]);
                        }));
  const Eigen::VectorXd a = integers(path.num_vertices(), 1);
  EXPECT_EQ(square.coboundary(0) * f.pull_back(0, a), f.pull_back(1, path.coboundary(0) * a));
  for (int k = 0; k <= 1; ++k) {
    const Eigen::VectorXd alpha = integers(path.num_simplices(k), 2 + k), c = integers(square.num_simplices(k), 4 + k);
    EXPECT_EQ(f.pull_back(k, alpha).dot(c), alpha.dot(f.push_forward(k, c))) << k;
  }
  // The push-forward of the bottom row's edges is the whole path.
  const SparseMatrix P = f.pull_back_matrix(1);
  EXPECT_EQ(P.nonZeros(), square.num_simplices(1) - 4 * 5) << "the 20 vertical edges are degenerate";
}

// A sub-mesh (the grid's lower half, numbered on its own) included in the
// grid: the wedge of the pulled-back forms is the pulled-back wedge, and
// d commutes in both degrees.
TEST(SimplicialMap, TheWedgeIsNaturalUnderAnInclusionAndARenumbering) {
  const Mesh grid = kuhn_grid(2, 4);
  Mesh half = grid;
  std::vector<Index> rows;
  for (Index t = 0; t < grid.simplices.rows(); ++t) {
    double y = 0;
    for (int j = 0; j < 3; ++j) y += grid.vertices(grid.simplices(t, j), 1) / 3;
    if (y < 0.5) rows.push_back(t);
  }
  half.simplices.resize(static_cast<Index>(rows.size()), 3);
  for (std::size_t i = 0; i < rows.size(); ++i) half.simplices.row(static_cast<Index>(i)) = grid.simplices.row(rows[i]);
  // Renumbered: vertex rows reversed, so the inclusion reverses orders.
  const Index V = half.vertices.rows();
  Mesh reversed = half;
  for (Index v = 0; v < V; ++v) reversed.vertices.row(V - 1 - v) = half.vertices.row(v);
  reversed.simplices = (V - 1) - half.simplices.array();
  const SimplicialComplex L = grid.complex();
  const Geometry GL(L);
  for (const Mesh* sub : {&half, &reversed}) {
    const SimplicialComplex K = sub->complex();
    const Geometry GK(K);
    const SimplicialMap f(K, L, by_position(K, L, [](const Eigen::RowVectorXd& p) { return p; }));
    const Eigen::VectorXd a = integers(L.num_simplices(1), 7), b = integers(L.num_simplices(1), 8);
    const Eigen::VectorXd pulled = f.pull_back(2, wedge_product(GL, 1, a, 1, b));
    const Eigen::VectorXd wedged = wedge_product(GK, 1, f.pull_back(1, a), 1, f.pull_back(1, b));
    EXPECT_LT((pulled - wedged).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LT((f.pull_back(2, wedge_product(L, 1, a, 1, b)) - wedge_product(K, 1, f.pull_back(1, a), 1, f.pull_back(1, b)))
                  .cwiseAbs()
                  .maxCoeff(),
              1e-12);
    EXPECT_EQ(K.coboundary(1) * f.pull_back(1, a), f.pull_back(2, L.coboundary(1) * a));
  }
}

// The Kuhn cube grid projected onto the Kuhn square grid, (x, y, z) →
// (x, y): a simplicial map that collapses every tetrahedron to a
// triangle. The barycentric wedge (Castrillón-López's, DEC Definition
// 13.8: the weights 1/(k+l+1)) is natural under it, degenerate simplices
// included; Definition 8.1's circumcentric one is not, as §13 says, once
// the cube grid is jittered (on the plain grids every triangle that maps
// onto a triangle is right-angled at the same vertex, and a right
// triangle's shares are (½, ¼, ¼) whatever its legs).
TEST(SimplicialMap, TheBarycentricWedgeIsNaturalUnderACollapseAndTheCircumcentricOneIsNot) {
  const Mesh cubes = kuhn_grid(3, 3);
  const SimplicialComplex L = kuhn_grid(2, 3).complex();
  const SimplicialComplex K = test::jittered(cubes, 1.0 / 3, 21, 0.1).complex();
  const SimplicialComplex plain = cubes.complex();  // the map by the unjittered positions
  const Geometry GK(K), GL(L);
  const SimplicialMap f(K, L, by_position(plain, L, [](const Eigen::RowVectorXd& p) { return Eigen::RowVectorXd(p.head(2)); }));
  for (int k = 0; k <= 2; ++k)
    for (int l = 0; k + l <= 2; ++l) {
      const Eigen::VectorXd a = integers(L.num_simplices(k), 11 + k), b = integers(L.num_simplices(l), 13 + l);
      const Eigen::VectorXd pulled = f.pull_back(k + l, wedge_product(L, k, a, l, b));
      const Eigen::VectorXd wedged = wedge_product(K, k, f.pull_back(k, a), l, f.pull_back(l, b));
      EXPECT_LT((pulled - wedged).cwiseAbs().maxCoeff(), 1e-12 * std::max(1.0, pulled.cwiseAbs().maxCoeff())) << k << l;
    }
  const Eigen::VectorXd a = integers(L.num_simplices(1), 17), b = integers(L.num_simplices(1), 19);
  const Eigen::VectorXd pulled = f.pull_back(2, wedge_product(GL, 1, a, 1, b));
  const Eigen::VectorXd wedged = wedge_product(GK, 1, f.pull_back(1, a), 1, f.pull_back(1, b));
  EXPECT_GT((pulled - wedged).cwiseAbs().maxCoeff(), 0.1 * pulled.cwiseAbs().maxCoeff());
}

TEST(SimplicialMap, AMapThatIsNotSimplicialIsRefusedNamingTheSimplex) {
  const SimplicialComplex square = kuhn_grid(2, 2).complex();
  Eigen::VectorXi swap = Eigen::VectorXi::LinSpaced(square.num_vertices(), 0, square.num_vertices() - 1);
  std::swap(swap[0], swap[8]);  // two opposite corners: their triangles leave the complex
  test::expect_input_error([&] { SimplicialMap(square, square, swap); }, {"SimplicialMap", "span no simplex of the target"});
  test::expect_input_error([&] { SimplicialMap(square, square, Eigen::VectorXi::Zero(3)); }, {"3 vertex images for 9"});
  const SimplicialMap identity(square, square, Eigen::VectorXi::LinSpaced(9, 0, 8));
  test::expect_input_error([&] { identity.pull_back(1, Eigen::VectorXd::Zero(2)); }, {"pull_back", "2 values"});
}

// A piecewise-linear map off the target's vertices (PiecewiseLinearMap):
// the source is a coarser grid squeezed into the target's interior and
// jittered, so its edges cross many of the target's simplices.
TEST(PiecewiseLinearMap, CommutesWithDAndIsExactOnAffineData) {
  for (int n = 2; n <= 3; ++n) {
    const SimplicialComplex L = test::jittered(kuhn_grid(n, n == 2 ? 9 : 5), 1.0 / (n == 2 ? 9 : 5), 3).complex();
    const Mesh source = test::jittered(kuhn_grid(n, n == 2 ? 6 : 3), 1.0 / (n == 2 ? 6 : 3), 5);
    const SimplicialComplex K = source.complex();
    Eigen::MatrixXd images(K.num_vertices(), n);
    for (Index v = 0; v < K.num_vertices(); ++v)
      images.row(v) = 0.05 + 0.9 * K.positions().row(v).array();  // inside the unit box
    const PiecewiseLinearMap f(K, L, images);
    // f* d = d f* on 0-cochains (W d = d W and the fundamental theorem).
    const Eigen::VectorXd g = test::random_cochain(L, 0, 11);
    const Eigen::VectorXd left = f.pull_back(1, L.coboundary(0) * g);
    const Eigen::VectorXd right = K.coboundary(0) * f.pull_back(0, g);
    EXPECT_LT((left - right).cwiseAbs().maxCoeff(), 1e-12 * right.cwiseAbs().maxCoeff()) << n;
    // An affine function and a constant 1-form come back exactly.
    Eigen::VectorXd c(n);
    for (int i = 0; i < n; ++i) c[i] = 0.7 - 0.4 * i;
    Eigen::VectorXd affine(L.num_vertices());
    for (Index v = 0; v < L.num_vertices(); ++v) affine[v] = c.dot(L.positions().row(v).transpose()) + 0.25;
    const Eigen::VectorXd pulled = f.pull_back(0, affine);
    const Eigen::VectorXd one_form = f.pull_back(1, L.coboundary(0) * affine);  // the constant form c·dx
    const IndexMatrixView e = K.simplices(1);
    for (Index v = 0; v < K.num_vertices(); ++v)
      EXPECT_NEAR(pulled[v], c.dot(images.row(v).transpose()) + 0.25, 1e-13) << n;
    for (Index i = 0; i < e.rows(); ++i)
      EXPECT_NEAR(one_form[i], c.dot((images.row(e(i, 1)) - images.row(e(i, 0))).transpose()), 1e-13) << n;
    // The identity map of the target gives every cochain back.
    const PiecewiseLinearMap identity(L, L, L.positions());
    const Eigen::VectorXd a = test::random_cochain(L, 1, 13);
    EXPECT_LT((identity.pull_back(1, a) - a).cwiseAbs().maxCoeff(), 1e-12) << n;
    EXPECT_LT((identity.pull_back(0, g) - g).cwiseAbs().maxCoeff(), 1e-14) << n;
  }
}

TEST(PiecewiseLinearMap, SaysWhereAnImageLeavesTheTarget) {
  const SimplicialComplex L = kuhn_grid(2, 3).complex();
  Eigen::MatrixXd images = L.positions();
  images(4, 0) = 1.5;
  test::expect_input_error([&] { PiecewiseLinearMap f(L, L, images); }, {"vertex 4", "outside the target"});
  const PiecewiseLinearMap f(L, L, L.positions());
  test::expect_input_error([&] { f.pull_back(2, Eigen::VectorXd::Zero(L.num_simplices(2))); }, {"0- and 1-cochains"});
}

}  // namespace
}  // namespace dec
