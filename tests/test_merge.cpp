// merge_coincident_vertices: exact merging by value (−0 = 0), tolerance
// merging relative to the bounding box (transitive), first-appearance
// order, any ambient dimension.

#include <dec/io/merge.hpp>

#include "test_support.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <random>
#include <vector>

namespace {

using dec::IndexMatrix;
using dec::PositionMatrix;
using dec::io::merge_coincident_vertices;

TEST(Merge, ExactlyEqualPositionsMergeInOrderOfFirstAppearance) {
  PositionMatrix x(6, 3);
  x << 0, 0, 0,   //
      1, 0, 0,    //
      -0.0, 0, 0, // equals row 0
      0, 1, 0,    //
      1, 0, 0,    // equals row 1
      0, 1, 1e-300;  // not equal to row 3
  IndexMatrix t(2, 3);
  t << 0, 1, 3, 2, 4, 5;
  Eigen::VectorXi first;
  const auto report = merge_coincident_vertices(x, t, 0, &first);
  EXPECT_EQ(report.vertices_before, 6);
  EXPECT_EQ(report.vertices_after, 4);
  EXPECT_EQ(report.merged_within_tolerance, 0);
  IndexMatrix expected(2, 3);
  expected << 0, 1, 2, 0, 1, 3;
  EXPECT_EQ(t, expected);
  EXPECT_EQ(first, (Eigen::VectorXi(4) << 0, 1, 3, 5).finished());
  EXPECT_EQ(x(3, 2), 1e-300);
}

TEST(Merge, ToleranceIsRelativeToTheBoundingBoxAndTransitive) {
  // A chain 0 — 0.4e-3 — 0.8e-3 on a box of diagonal ~1: with tolerance
  // 5e-4 each neighbour pair is closer than the radius, the ends are not,
  // and all three merge.
  for (const double scale : {1e-6, 1.0, 1e8}) {
    PositionMatrix x(4, 2);
    x << 0, 0, 0.4e-3, 0, 0.8e-3, 0, 1, 0;
    x *= scale;
    IndexMatrix edges(3, 2);
    edges << 0, 3, 1, 3, 2, 3;
    const auto report = merge_coincident_vertices(x, edges, 5e-4);
    EXPECT_EQ(report.vertices_after, 2) << "scale " << scale;
    EXPECT_EQ(report.merged_within_tolerance, 2);
    EXPECT_EQ(edges.col(0), Eigen::VectorXi::Zero(3));
  }
}

// Components of the "closer than tolerance × diagonal" graph by brute
// force, compared with the merge: same partition, numbered by first row.
void expect_merge_matches_brute_force(const PositionMatrix& x, double tolerance) {
  const int n = static_cast<int>(x.rows());
  const double radius = tolerance * (x.colwise().maxCoeff() - x.colwise().minCoeff()).norm();
  const auto close = [&](int a, int b) {  // in units of the radius, which may be 1e-300
    double sum = 0;
    for (Eigen::Index c = 0; c < x.cols(); ++c) sum += std::pow((x(a, c) - x(b, c)) / radius, 2);
    return sum < 1;
  };
  std::vector<int> component(n, -1);
  int components = 0;
  for (int s = 0; s < n; ++s) {
    if (component[s] >= 0) continue;
    std::vector<int> stack{s};
    component[s] = components;
    while (!stack.empty()) {
      const int a = stack.back();
      stack.pop_back();
      for (int b = 0; b < n; ++b)
        if (component[b] < 0 && (x.row(a) == x.row(b) || close(a, b))) {
          component[b] = components;
          stack.push_back(b);
        }
    }
    ++components;
  }
  IndexMatrix points(n, 1);
  for (int i = 0; i < n; ++i) points(i, 0) = i;
  PositionMatrix merged = x;
  const auto report = merge_coincident_vertices(merged, points, tolerance);
  EXPECT_EQ(report.vertices_after, components) << x.cols() << "D";
  for (int a = 0; a < n; ++a) EXPECT_EQ(points(a, 0), component[a]) << "row " << a << ", " << x.cols() << "D";
}

TEST(Merge, ToleranceMatchesABruteForceSearchInDimensions1To6) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0, 1);
  for (const int dimension : {1, 2, 3, 4, 5, 6}) {
    // Points near the nodes of a coarse lattice, so that clusters, chains
    // and pairs just beyond the radius all occur.
    const int n = 400;
    PositionMatrix x(n, dimension);
    for (int i = 0; i < n; ++i)
      for (int c = 0; c < dimension; ++c) x(i, c) = std::round(u(rng) * 6) / 6 + (u(rng) - 0.5) * 1e-3;
    expect_merge_matches_brute_force(x, 1e-3);
  }
}

TEST(Merge, ToleranceFarBelowTheResolutionOfTheCoordinatesIsFast) {
  // 1e-300 × a diagonal of ~1: cell coordinates would overflow any integer;
  // only exactly equal positions, and positions closer than 1e-300, merge.
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0, 1);
  const int n = 200000;
  PositionMatrix x(n + 3, 3);
  for (int i = 0; i < n; ++i)
    for (int c = 0; c < 3; ++c) x(i, c) = u(rng);
  x.row(n) << 0, 0, 0;
  x.row(n + 1) << 1e-310, 0, 0;  // closer than 1e-300 to the origin
  x.row(n + 2) = x.row(0);
  IndexMatrix points(n + 3, 1);
  for (int i = 0; i < n + 3; ++i) points(i, 0) = i;
  const auto start = std::chrono::steady_clock::now();
  const auto report = merge_coincident_vertices(x, points, 1e-300);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_EQ(report.vertices_after, n + 1);
  EXPECT_EQ(report.merged_within_tolerance, 1);
  EXPECT_EQ(points(n + 1, 0), points(n, 0));
  EXPECT_EQ(points(n + 2, 0), 0);
  EXPECT_LT(seconds, 10.0) << "no quadratic search";  // ~0.1 s; a quadratic one takes hours
  PositionMatrix small(6, 2);
  small << 0, 0, 1, 1, 1e-310, 0, 1, 1, 0.5, 0.5, std::nextafter(0.5, 1.0), 0.5;
  expect_merge_matches_brute_force(small, 1e-300);
}

TEST(Merge, ToleranceOfOneOrMoreMergesWithinTheDiagonal) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  PositionMatrix x(1000, 3);
  for (Eigen::Index i = 0; i < x.size(); ++i) x.data()[i] = u(rng);
  for (const double tolerance : {1.5, 1e300}) {
    PositionMatrix merged = x;
    IndexMatrix points = IndexMatrix::Zero(1, 1);
    const auto report = merge_coincident_vertices(merged, points, tolerance);
    EXPECT_EQ(report.vertices_after, 1) << tolerance;
    EXPECT_EQ(merged.row(0), x.row(0));
  }
  // "Closer than": the two ends of the diagonal, exactly the diagonal apart,
  // stay apart with tolerance 1, and merge through a point between them.
  PositionMatrix ends(2, 3);
  ends << 0, 0, 0, 2, 0, 0;
  expect_merge_matches_brute_force(ends, 1.0);
  IndexMatrix none(0, 1);
  EXPECT_EQ(merge_coincident_vertices(ends, none, 1.0).vertices_after, 2);
  PositionMatrix chain(3, 3);
  chain << 0, 0, 0, 2, 0, 0, 1, 0, 0;
  EXPECT_EQ(merge_coincident_vertices(chain, none, 1.0).vertices_after, 1);
}

TEST(Merge, TinyToleranceOnCoordinatesFarApart) {
  // Two clusters 1e8 apart: the radius (~1.7e-7) is a few units in the last
  // place of the coordinates near 1e8.
  PositionMatrix x(8, 3);
  const double far = 1e8, ulp = std::nextafter(far, 2 * far) - far;  // 1.49e-8
  x << 0, 0, 0,                             //
      1e-7, 0, 0,                           // merges with row 0
      3e-7, 0, 0,                           // 2e-7 from row 1: apart
      far, far, far,                        //
      far + 8 * ulp, far, far,              // 1.2e-7: merges with row 3
      far + 8 * ulp, far + 8 * ulp, far,    // 1.2e-7 from row 4: merges
      far + 32 * ulp, far + 8 * ulp, far,   // 3.6e-7 from row 5: apart
      far, far, far + 1;                    //
  const double tolerance = 1e-15;           // × diagonal √3·1e8 + 1 ≈ 1.73e-7
  expect_merge_matches_brute_force(x, tolerance);
  PositionMatrix merged = x;
  IndexMatrix none(0, 1);
  EXPECT_EQ(merge_coincident_vertices(merged, none, tolerance).vertices_after, 5);
}

TEST(Merge, BadArgumentsAreRejected) {
  PositionMatrix x = PositionMatrix::Zero(2, 3);
  IndexMatrix t(1, 2);
  t << 0, 5;
  dec::test::expect_input_error([&] { merge_coincident_vertices(x, t); }, {"vertex index 5", "2 vertices"});
  t << 0, 1;
  dec::test::expect_input_error([&] { merge_coincident_vertices(x, t, -1); }, {"tolerance", ">= 0"});
  dec::test::expect_input_error([&] { merge_coincident_vertices(x, t, std::nan("")); }, {"tolerance"});
}

}  // namespace
