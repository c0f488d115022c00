// merge_coincident_vertices: exact merging by value (−0 = 0), tolerance
// merging relative to the bounding box (transitive), first-appearance
// order, any ambient dimension.

#include <dec/io/merge.hpp>

#include "test_support.hpp"

#include <gtest/gtest.h>

#include <random>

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

TEST(Merge, ToleranceMatchesABruteForceSearchIn4D) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0, 1);
  const int n = 400;
  PositionMatrix x(n, 4);
  for (int i = 0; i < n; ++i)
    for (int c = 0; c < 4; ++c) x(i, c) = std::round(u(rng) * 6) / 6 + (u(rng) - 0.5) * 1e-3;
  const double tolerance = 1e-3, radius = tolerance * (x.colwise().maxCoeff() - x.colwise().minCoeff()).norm();
  // Brute force: components of the "closer than radius" graph.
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
        if (component[b] < 0 && (x.row(a) - x.row(b)).squaredNorm() < radius * radius) {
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
  EXPECT_EQ(report.vertices_after, components);
  for (int a = 0; a < n; ++a)
    for (int b = 0; b < n; ++b) EXPECT_EQ(component[a] == component[b], points(a, 0) == points(b, 0));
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
