// Cochains under simplicial maps (flows.hpp): d commutes with the
// pull-back exactly, pull-back and push-forward are adjoint, and the
// wedge is natural under an inclusion and a renumbering. Under
// piecewise-linear maps (every degree through the target's Whitney
// forms): d commutes to round-off, the identity and constant forms come
// back, mass is kept, reversal negates, and images leaving are refused.

#include <dec/flows.hpp>
#include <dec/generators.hpp>
#include <dec/geometry.hpp>
#include <dec/wedge.hpp>

#include "test_support.hpp"

#include <Eigen/Geometry>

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
  test::expect_input_error([&] { f.pull_back(3, Eigen::VectorXd::Zero(4)); }, {"degree 3 is outside 0..2"});
  test::expect_input_error([&] { f.pull_back(2, Eigen::VectorXd::Zero(3)); }, {"2-cochain has 3 values"});
}

// A target that is no embedding: an inner vertex moved past its neighbours
// (the triangles around it fold over), or onto one (two triangles flat).
TEST(PiecewiseLinearMap, RefusesAFoldedOrFlatTarget) {
  Mesh grid = kuhn_grid(2, 3);
  ASSERT_NEAR(grid.vertices(5, 0), 1.0 / 3, 1e-15);
  ASSERT_NEAR(grid.vertices(5, 1), 1.0 / 3, 1e-15);
  Mesh folded = grid;
  folded.vertices.row(5) << 0.95, 0.9;
  const SimplicialComplex F = folded.complex();
  test::expect_input_error([&] { PiecewiseLinearMap(F, F, F.positions()); }, {"folds over itself", "triangle"});
  Mesh flat = grid;
  flat.vertices.row(5) = grid.vertices.row(6);
  const SimplicialComplex Z = flat.complex();
  test::expect_input_error([&] { PiecewiseLinearMap(Z, Z, Z.positions()); }, {"zero volume", "triangle"});
}

// --- PiecewiseLinearMap in degrees 2 and 3 ----------------------------------

// A smooth map of the unit box into its interior, neither affine nor
// orientation-reversing: a rotation by 0.2 and a shear about the centre,
// squeezed by 0.7, plus a wave of amplitude 0.02.
Eigen::MatrixXd rotated_and_sheared(const SimplicialComplex& K) {
  const int n = K.ambient_dimension();
  Eigen::MatrixXd A = Eigen::MatrixXd::Identity(n, n);
  A(0, 0) = A(1, 1) = std::cos(0.2), A(0, 1) = -std::sin(0.2), A(1, 0) = std::sin(0.2);
  Eigen::MatrixXd shear = Eigen::MatrixXd::Identity(n, n);
  shear(0, n - 1) = 0.15;
  A = 0.7 * A * shear;
  Eigen::MatrixXd images(K.num_vertices(), n);
  for (Index v = 0; v < K.num_vertices(); ++v) {
    const Eigen::VectorXd x = K.positions().row(v).transpose();
    Eigen::VectorXd y = Eigen::VectorXd::Constant(n, 0.5) + A * (x - Eigen::VectorXd::Constant(n, 0.5));
    for (int c = 0; c < n; ++c) y[c] += 0.02 * std::sin(2 * M_PI * x[(c + 1) % n] + c);
    images.row(v) = y.transpose();
  }
  return images;
}

// A smooth bijection of the unit box onto itself, fixing its boundary: x +
// a bump vanishing on the faces (the PL image of the source is the box).
Eigen::MatrixXd bumped(const SimplicialComplex& K) {
  const int n = K.ambient_dimension();
  Eigen::MatrixXd images = K.positions();
  for (Index v = 0; v < K.num_vertices(); ++v) {
    double bump = 0.8;
    for (int c = 0; c < n; ++c) bump *= images(v, c) * (1 - images(v, c)) * 4;
    for (int c = 0; c < n; ++c) images(v, c) += 0.1 * bump * (c == 0 ? 1.0 : -0.6);
  }
  return images;
}

// n! × the signed volume of each top simplex of the mapped source, its
// reference (sorted) order: the de Rham map of the volume form, pulled back.
Eigen::VectorXd image_determinants(const SimplicialComplex& K, const Eigen::MatrixXd& images) {
  const int n = K.dimension();
  const IndexMatrixView top = K.simplices(n);
  Eigen::VectorXd det(top.rows());
  for (Index t = 0; t < top.rows(); ++t) {
    Eigen::MatrixXd E(n, n);
    for (int j = 1; j <= n; ++j) E.col(j - 1) = (images.row(top(t, j)) - images.row(top(t, 0))).transpose();
    det[t] = E.determinant();
  }
  return det;
}

struct Pair {
  Pair(int n, int fine, int coarse)
      : L(test::jittered(kuhn_grid(n, fine), 1.0 / fine, 3).complex()),
        K(test::jittered(kuhn_grid(n, coarse), 1.0 / coarse, 5).complex()) {}
  SimplicialComplex L, K;
};

double max_abs(const Eigen::VectorXd& x) { return x.cwiseAbs().maxCoeff(); }

// Stokes on each image simplex: ∫_{f(σ)} W dα = ∫_{∂f(σ)} W α, since W d = d W
// and Whitney forms have continuous traces across the target's facets.
TEST(PiecewiseLinearMap, CommutesWithDInDegreesOneAndTwo) {
  for (int n = 2; n <= 3; ++n) {
    const Pair p(n, n == 2 ? 12 : 5, n == 2 ? 7 : 3);
    const PiecewiseLinearMap f(p.K, p.L, rotated_and_sheared(p.K));
    for (int k = 1; k < n; ++k) {
      const Eigen::VectorXd alpha = test::random_cochain(p.L, k, 20 + k);
      const Eigen::VectorXd left = f.pull_back(k + 1, p.L.coboundary(k) * alpha);
      const Eigen::VectorXd right = p.K.coboundary(k) * f.pull_back(k, alpha);
      EXPECT_LT(max_abs(left - right), 1e-13 * max_abs(right)) << n << " " << k;
    }
  }
}

TEST(PiecewiseLinearMap, TheIdentityGivesEveryDegreeBack) {
  for (int n = 2; n <= 3; ++n) {
    const SimplicialComplex L = test::jittered(kuhn_grid(n, n == 2 ? 6 : 3), 1.0 / (n == 2 ? 6 : 3), 7).complex();
    const PiecewiseLinearMap identity(L, L, L.positions());
    for (int k = 2; k <= n; ++k) {
      const Eigen::VectorXd a = test::random_cochain(L, k, 30 + k);
      EXPECT_LT(max_abs(identity.pull_back(k, a) - a), 1e-13 * max_abs(a)) << n << " " << k;
    }
  }
}

// The worst case for the clipping: a grid inside one twice as coarse (the
// Kuhn triangulation refines into itself), so images lie in the target's
// facets, run along its edges and through its vertices, on its boundary
// too. Each piece must be counted once: d commutes, the mass is kept, the
// refinement's simplices sum to the coarse ones'.
TEST(PiecewiseLinearMap, ARefinementInsideTheTargetCountsEveryPieceOnce) {
  for (int n = 2; n <= 3; ++n) {
    const SimplicialComplex L = kuhn_grid(n, n == 2 ? 4 : 2).complex(), K = kuhn_grid(n, n == 2 ? 8 : 4).complex();
    const PiecewiseLinearMap f(K, L, K.positions());
    for (int k = 1; k < n; ++k) {
      const Eigen::VectorXd alpha = test::random_cochain(L, k, 70 + k);
      const Eigen::VectorXd left = f.pull_back(k + 1, L.coboundary(k) * alpha);
      const Eigen::VectorXd right = K.coboundary(k) * f.pull_back(k, alpha);
      EXPECT_LT(max_abs(left - right), 1e-13 * max_abs(right)) << n << " " << k;
    }
    const Eigen::VectorXd to_sign = image_determinants(L, L.positions()).cwiseSign();
    const Eigen::VectorXd from_sign = image_determinants(K, K.positions()).cwiseSign();
    const Eigen::VectorXd rho = test::random_cochain(L, n, 80);
    EXPECT_NEAR(from_sign.dot(f.pull_back(n, rho)), to_sign.dot(rho), 1e-13 * rho.cwiseAbs().sum()) << n;
  }
}

// W R ω = ω for constant ω on flat simplices: the pulled-back de Rham map
// is the de Rham map on the images, (f*Rω)(σ) = ω(F_1, …, F_k)/k!.
TEST(PiecewiseLinearMap, ConstantTwoFormsAndTheVolumeFormAreExact) {
  for (int n = 2; n <= 3; ++n) {
    const Pair p(n, n == 2 ? 12 : 5, n == 2 ? 7 : 3);
    const Eigen::MatrixXd images = rotated_and_sheared(p.K);
    const PiecewiseLinearMap f(p.K, p.L, images);
    const Eigen::VectorXd volume = image_determinants(p.L, p.L.positions()) / (n == 2 ? 2 : 6);
    const Eigen::VectorXd expected = image_determinants(p.K, images) / (n == 2 ? 2 : 6);
    EXPECT_LT(max_abs(f.pull_back(n, volume) - expected), 1e-13 * max_abs(expected)) << n;
    if (n == 3) {
      // ω = B · (u × v): B_x dy∧dz + B_y dz∧dx + B_z dx∧dy.
      const Eigen::Vector3d B(0.3, -1.1, 0.7);
      const auto of = [&](const SimplicialComplex& C, const Eigen::MatrixXd& x) {
        const IndexMatrixView tri = C.simplices(2);
        Eigen::VectorXd r(tri.rows());
        for (Index i = 0; i < tri.rows(); ++i) {
          const Eigen::Vector3d u = (x.row(tri(i, 1)) - x.row(tri(i, 0))).transpose();
          const Eigen::Vector3d v = (x.row(tri(i, 2)) - x.row(tri(i, 0))).transpose();
          r[i] = B.dot(u.cross(v)) / 2;
        }
        return r;
      };
      const Eigen::VectorXd want = of(p.K, images);
      EXPECT_LT(max_abs(f.pull_back(2, of(p.L, p.L.positions())) - want), 1e-13 * max_abs(want));
    }
  }
}

// Under a bijection of the box onto itself, the oriented sum of f*ρ is that
// of ρ for every top-degree cochain ρ (the pieces tile the box once); for
// the volume form, the box's volume 1. Under the reflection x_0 ↦ 1 − x_0 it
// is −1.
TEST(PiecewiseLinearMap, TotalMassIsTheImagesVolumeAndAReflectionNegatesIt) {
  for (int n = 2; n <= 3; ++n) {
    const Pair p(n, n == 2 ? 12 : 5, n == 2 ? 7 : 3);
    const Eigen::VectorXd volume = image_determinants(p.L, p.L.positions()) / (n == 2 ? 2 : 6);
    const Eigen::VectorXd to_sign = volume.cwiseSign();
    const Eigen::VectorXd from_sign = image_determinants(p.K, p.K.positions()).cwiseSign();
    const PiecewiseLinearMap f(p.K, p.L, bumped(p.K));
    EXPECT_NEAR(from_sign.dot(f.pull_back(n, volume)), 1.0, 1e-13) << n;
    const Eigen::VectorXd rho = test::random_cochain(p.L, n, 40);
    const double mass = to_sign.dot(rho);
    EXPECT_NEAR(from_sign.dot(f.pull_back(n, rho)), mass, 1e-13 * rho.cwiseAbs().sum()) << n;
    Eigen::MatrixXd reflected = p.K.positions();
    reflected.col(0) = 1 - reflected.col(0).array();
    const PiecewiseLinearMap r(p.K, p.L, reflected);
    EXPECT_NEAR(from_sign.dot(r.pull_back(n, volume)), -1.0, 1e-13) << n;
  }
}

// One source simplex mapped twice, the second time with two vertex images
// swapped (an orientation-reversing map): every degree from 2 up negates;
// a degenerate image gives 0.
TEST(PiecewiseLinearMap, AReversedImageNegatesAndADegenerateOneIsZero) {
  for (int n = 2; n <= 3; ++n) {
    const Pair p(n, n == 2 ? 12 : 5, n == 2 ? 7 : 3);
    Mesh simplex;
    simplex.vertices = Eigen::MatrixXd::Identity(n + 1, n + 1).rightCols(n);
    simplex.simplices = Eigen::RowVectorXi::LinSpaced(n + 1, 0, n);
    const SimplicialComplex K = simplex.complex();
    Eigen::MatrixXd images(n + 1, n);
    for (int v = 0; v <= n; ++v)
      for (int c = 0; c < n; ++c) images(v, c) = 0.1 + 0.8 * std::fmod(0.37 * (v + 1) * (c + 2) + 0.11 * v * v, 1.0);
    Eigen::MatrixXd swapped = images;
    swapped.row(1).swap(swapped.row(2));
    const PiecewiseLinearMap f(K, p.L, images), g(K, p.L, swapped);
    for (int k = 2; k <= n; ++k) {
      const Eigen::VectorXd alpha = test::random_cochain(p.L, k, 50 + k);
      const Eigen::VectorXd a = f.pull_back(k, alpha), b = g.pull_back(k, alpha);
      const IndexMatrixView s = K.simplices(k);
      for (Index i = 0; i < s.rows(); ++i) {
        // The swap reverses the faces through both vertices 1 and 2 in place
        // and exchanges the others pairwise; compare against the image.
        std::vector<int> w;
        for (int j = 0; j <= k; ++j) w.push_back(s(i, j) == 1 ? 2 : s(i, j) == 2 ? 1 : s(i, j));
        int sign = 1;
        for (int x = 0; x <= k; ++x)
          for (int y = x + 1; y <= k; ++y)
            if (w[x] > w[y]) sign = -sign;
        const Index j = K.find_simplex(w);
        EXPECT_NEAR(b[j], sign * a[i], 1e-13 * max_abs(a)) << n << " " << k << " " << i;
        if (sign < 0 && j == i) EXPECT_GT(std::abs(a[i]), 1e-3 * max_abs(a)) << "a zero would pass the negation";
      }
    }
    // All images on one line (n = 2) or plane (n = 3): the top degree is 0.
    Eigen::MatrixXd flat = images;
    flat.col(n - 1).setConstant(0.43);
    const PiecewiseLinearMap h(K, p.L, flat);
    EXPECT_EQ(h.pull_back(n, test::random_cochain(p.L, n, 60))[0], 0.0) << n;
  }
}

// An L-shaped target (the grid without its upper corner quadrant or
// octant): a simplex whose vertex images are in it but whose image crosses
// the notch is refused, named.
TEST(PiecewiseLinearMap, SaysWhichSimplexsImageLeavesTheTarget) {
  for (int n = 2; n <= 3; ++n) {
    const Mesh grid = kuhn_grid(n, 4);
    Mesh notched = grid;
    std::vector<Index> rows;
    for (Index t = 0; t < grid.simplices.rows(); ++t) {
      bool corner = true;
      for (int c = 0; c < n; ++c) {
        double centre = 0;
        for (int j = 0; j <= n; ++j) centre += grid.vertices(grid.simplices(t, j), c) / (n + 1);
        corner = corner && centre > 0.5;
      }
      if (!corner) rows.push_back(t);
    }
    notched.simplices.resize(static_cast<Index>(rows.size()), n + 1);
    for (std::size_t i = 0; i < rows.size(); ++i)
      notched.simplices.row(static_cast<Index>(i)) = grid.simplices.row(rows[i]);
    const SimplicialComplex L = notched.complex();
    Mesh simplex;
    simplex.vertices = Eigen::MatrixXd::Identity(n + 1, n + 1).rightCols(n);
    simplex.simplices = Eigen::RowVectorXi::LinSpaced(n + 1, 0, n);
    const SimplicialComplex K = simplex.complex();
    Eigen::MatrixXd images(n + 1, n);
    if (n == 2)
      images << 0.2, 0.95, 0.95, 0.2, 0.3, 0.3;
    else
      images << 0.95, 0.95, 0.2, 0.95, 0.2, 0.95, 0.2, 0.95, 0.95, 0.3, 0.3, 0.3;
    const PiecewiseLinearMap f(K, L, images);
    test::expect_input_error([&] { f.pull_back(n, Eigen::VectorXd::Zero(L.num_simplices(n))); },
                             {"pull_back", n == 2 ? "triangle 0" : "tetrahedron 0", "leaves the target"});
    test::expect_input_error([&] { f.pull_back(2, Eigen::VectorXd::Zero(L.num_simplices(2))); },
                             {"triangle 0", "leaves the target"});
  }
}

}  // namespace
}  // namespace dec
