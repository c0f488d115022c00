// ♭ of vector fields (flat.hpp): the per-top-simplex dual pieces against
// Geometry's dual volumes (another derivation of the same numbers), and
// both flats exact on constant fields and convergent on smooth ones.

#include <dec/calculus.hpp>
#include <dec/de_rham.hpp>
#include <dec/flat.hpp>
#include <dec/generators.hpp>
#include <dec/geometry.hpp>
#include <dec/sharp.hpp>

#include "test_support.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <array>
#include <cmath>
#include <random>

namespace dec {
namespace {

using test::jittered;

// Σ_t |⋆σ ∩ t| = |⋆σ|: the cone recursion over circumcentres against the
// flag sums of Geometry::dual_volume, every degree, n = 1..4, obtuse
// simplices (negative pieces) included.
TEST(DualPieces, SumToTheDualVolumesInEveryDegreeAndDimension) {
  for (int n = 1; n <= 4; ++n) {
    const SimplicialComplex K = jittered(kuhn_grid(n, 3), 1.0 / 3, 3).complex();
    const Geometry G(K);
    for (int k = 0; k <= n; ++k) {
      const Eigen::MatrixXd pieces = dual_pieces(G, k);
      const IndexMatrixView faces = K.top_simplex_faces(k);
      Eigen::VectorXd sum = Eigen::VectorXd::Zero(K.num_simplices(k));
      for (Index t = 0; t < faces.rows(); ++t)
        for (Index j = 0; j < faces.cols(); ++j) sum[faces(t, j)] += pieces(t, j);
      const Eigen::VectorXd& dual = G.dual_volume(k);
      EXPECT_LT((sum - dual).cwiseAbs().maxCoeff(), 1e-12 * dual.cwiseAbs().maxCoeff()) << "n " << n << " k " << k;
    }
  }
}

TEST(Flat, IsTheDeRhamMapOfConstantFields) {
  for (int n = 2; n <= 4; ++n)
    for (bool jitter : {false, true}) {  // unjittered: zero dual cells on the cube diagonals
      const Mesh m = kuhn_grid(n, 3);
      const SimplicialComplex K = (jitter ? jittered(m, 1.0 / 3, 5) : m).complex();
      const Geometry G(K);
      Eigen::RowVectorXd X(n);
      for (int c = 0; c < n; ++c) X[c] = 1 - 0.7 * c;
      const IndexMatrixView e = K.simplices(1);
      Eigen::VectorXd exact(e.rows());
      for (Index i = 0; i < e.rows(); ++i) exact[i] = X.dot(K.positions().row(e(i, 1)) - K.positions().row(e(i, 0)));
      const Eigen::VectorXd dual = flat_of_dual_field(G, X.replicate(K.num_top_simplices(), 1));
      const Eigen::VectorXd barycentric =
          flat_of_dual_field(G, X.replicate(K.num_top_simplices(), 1), DualShares::barycentric);
      EXPECT_LT((barycentric - exact).cwiseAbs().maxCoeff(), 1e-13) << n << jitter;
      const Eigen::VectorXd primal = flat_of_primal_field(K, X.replicate(K.num_vertices(), 1));
      EXPECT_LT((dual - exact).cwiseAbs().maxCoeff(), 1e-13) << n << jitter;
      EXPECT_LT((primal - exact).cwiseAbs().maxCoeff(), 1e-14) << n << jitter;
      // ♯ ∘ ♭ gives the field back.
      EXPECT_LT((least_squares_sharp(K, dual).rowwise() - X).cwiseAbs().maxCoeff(), 1e-12) << n << jitter;
    }
}

// Smooth fields: X = (sin y, x²) on the unit square, the error of each
// edge value relative to the edge's length. The primal flat (the trapezoid
// rule) is second order; the dual flat of the field at each triangle's
// centroid first order with convex (barycentric) shares on the jittered
// grids, and with the circumcentric shares of Definition 7.3 on the
// unjittered Kuhn grid (all shares in [0, 1]). On the jittered grids the
// circumcentric shares leave [0, 1] without bound and the error grows
// with refinement (measured, docs/calculus.md).
TEST(Flat, ConvergesOnSmoothFieldsWhereTheSharesAreConvex) {
  const auto form = [](const double* x, double* c) { c[0] = std::sin(x[1]), c[1] = x[0] * x[0]; };
  const auto errors = [&](int n, bool jitter) {
    const Mesh m = kuhn_grid(2, n);
    const SimplicialComplex K = (jitter ? jittered(m, 1.0 / n, 9) : m).complex();
    const Geometry G(K);
    const Eigen::VectorXd exact = de_rham(K, 1, form, 8).values();
    Eigen::MatrixXd at_vertices(K.num_vertices(), 2), at_cells(K.num_top_simplices(), 2);
    double value[2];
    for (Index v = 0; v < K.num_vertices(); ++v) {
      const double x[2] = {K.positions()(v, 0), K.positions()(v, 1)};
      form(x, value);
      at_vertices.row(v) << value[0], value[1];
    }
    const IndexMatrixView t = K.simplices(2);
    for (Index i = 0; i < t.rows(); ++i) {
      double c[2];
      for (int a = 0; a < 2; ++a)
        c[a] = (K.positions()(t(i, 0), a) + K.positions()(t(i, 1), a) + K.positions()(t(i, 2), a)) / 3;
      form(c, value);
      at_cells.row(i) << value[0], value[1];
    }
    const Eigen::VectorXd& length = G.volume(1);
    const auto worst = [&](const Eigen::VectorXd& flat) {
      return (flat - exact).cwiseQuotient(length).cwiseAbs().maxCoeff();
    };
    return std::array<double, 3>{worst(flat_of_primal_field(K, at_vertices)), worst(flat_of_dual_field(G, at_cells)),
                                 worst(flat_of_dual_field(G, at_cells, DualShares::barycentric))};
  };
  const auto order = [](double coarse, double fine) { return std::log2(coarse / fine); };
  const auto j16 = errors(16, true), j32 = errors(32, true), k16 = errors(16, false), k32 = errors(32, false);
  EXPECT_GT(order(j16[0], j32[0]), 1.8) << j16[0] << " " << j32[0];
  EXPECT_GT(order(j16[2], j32[2]), 0.8) << j16[2] << " " << j32[2];
  EXPECT_GT(order(k16[1], k32[1]), 0.9) << k16[1] << " " << k32[1];
  EXPECT_GT(j32[1], 10 * j32[2]);  // the circumcentric shares on the jittered grid: no convergence
}

TEST(Flat, WrongShapesAreRefused) {
  const SimplicialComplex K = kuhn_grid(2, 2).complex();
  const Geometry G(K);
  test::expect_input_error([&] { flat_of_dual_field(G, Eigen::MatrixXd::Zero(3, 2)); },
                           {"flat_of_dual_field", "3 x 2", "one vector per top simplex"});
  test::expect_input_error([&] { flat_of_primal_field(K, Eigen::MatrixXd::Zero(K.num_vertices(), 3)); },
                           {"flat_of_primal_field", "x 3", "per vertex"});
  test::expect_input_error([&] { dual_pieces(G, 3); }, {"dual_pieces", "degree 3"});
}

// ♯ to the vertices (sharp.hpp, vertex_sharp): each simplex's exact
// vector averaged with shares that sum to 1, so constant fields come back
// to round-off at every vertex, jittered meshes (negative circumcentric
// shares) included; on a smooth field the interior vertices converge.
TEST(VertexSharp, IsExactOnConstantFieldsAndConvergesOnSmoothOnes) {
  for (int n = 2; n <= 3; ++n) {
    const SimplicialComplex K = jittered(kuhn_grid(n, 3), 1.0 / 3, 8).complex();
    const Geometry G(K);
    Eigen::RowVectorXd X(n);
    for (int c = 0; c < n; ++c) X[c] = 0.4 - 0.9 * c;
    const Eigen::VectorXd alpha = flat_of_primal_field(K, X.replicate(K.num_vertices(), 1));
    for (DualShares shares : {DualShares::barycentric, DualShares::circumcentric})
      EXPECT_LT((vertex_sharp(G, alpha, shares).rowwise() - X).cwiseAbs().maxCoeff(), 1e-12) << n;
    // The Cochain layer: the same field, on the side asked for.
    const VectorField primal = sharp(G, Cochain(K, 1, alpha), Side::primal);
    EXPECT_EQ(primal.side, Side::primal);
    EXPECT_EQ(primal.values.rows(), K.num_vertices());
    EXPECT_EQ(sharp(G, Cochain(K, 1, alpha), Side::dual).values.rows(), K.num_top_simplices());
  }
  const auto form = [](const double* x, double* c) { c[0] = std::sin(x[1]), c[1] = x[0] * x[0]; };
  // The largest error at the interior vertices over n = 8, 16, 32: on the
  // Kuhn grids and on grids jittered afresh at each level (no smooth
  // family: the fitted order scatters, 0.79 measured).
  for (double jitter : {0.0, 0.2}) {
    std::vector<double> errors;
    for (int n : {8, 16, 32}) {
      const Mesh m = kuhn_grid(2, n);
      const SimplicialComplex K = (jitter > 0 ? jittered(m, 1.0 / n, 4, jitter) : m).complex();
      const Geometry G(K);
      const Eigen::MatrixXd field = vertex_sharp(G, de_rham(K, 1, form, 6).values());
      double worst = 0;
      for (Index v = 0; v < K.num_vertices(); ++v) {
        if (K.on_boundary(0)[v]) continue;
        const double x = K.positions()(v, 0), y = K.positions()(v, 1);
        worst = std::max(worst, std::hypot(field(v, 0) - std::sin(y), field(v, 1) - x * x));
      }
      errors.push_back(worst);
    }
    RecordProperty(jitter > 0 ? "jittered_errors" : "kuhn_errors",
                   std::to_string(errors[0]) + " " + std::to_string(errors[1]) + " " + std::to_string(errors[2]));
    EXPECT_GT(std::log2(errors.front() / errors.back()) / 2, jitter > 0 ? 0.7 : 0.9)
        << errors[0] << " " << errors[1] << " " << errors[2];
  }
}

// The dual ♭ and ♯ (Hirani's dual rows): exact for constant fields on
// flat meshes, plain Kuhn grids (their simplices share circumcentres)
// included, and in a tilted plane in R³ (the frames of n < N); on smooth
// fields the ♯ of the ♭ converges.
TEST(DualSharp, InvertsTheDualFlatOfConstantFieldsAndConvergesOnSmoothOnes) {
  for (int n = 2; n <= 3; ++n)
    for (double jitter : {0.0, 0.3}) {
      const Mesh m = kuhn_grid(n, 3);
      const SimplicialComplex K = (jitter > 0 ? jittered(m, 1.0 / 3, 9, jitter) : m).complex();
      const Geometry G(K);
      Eigen::RowVectorXd X(n);
      for (int c = 0; c < n; ++c) X[c] = 0.7 - 0.6 * c;
      const Eigen::VectorXd dual = dual_flat_of_dual_field(G, X.replicate(K.num_top_simplices(), 1));
      EXPECT_LT((dual_sharp(G, dual).rowwise() - X).cwiseAbs().maxCoeff(), 1e-12) << n << " " << jitter;
      EXPECT_LT((dual_vertex_sharp(G, dual).rowwise() - X).cwiseAbs().maxCoeff(), 1e-12) << n << " " << jitter;
      // ⋆_{n−1} R(⋆⁻¹ X·dx): in R² ⋆⁻¹(a dx + b dy) = b dx − a dy; in R³ ⋆⁻¹ = ⋆,
      // ⋆(a dx + b dy + c dz) = c dx∧dy − b dx∧dz + a dy∧dz (lexicographic).
      const double o = K.orientation().sign[0] * [&] {
        const IndexMatrixView t = K.simplices(n);
        Eigen::MatrixXd E(n, n);
        for (int j = 0; j < n; ++j)
          E.col(j) = (K.positions().row(t(0, j + 1)) - K.positions().row(t(0, 0))).transpose();
        return E.determinant() < 0 ? -1.0 : 1.0;
      }();
      Eigen::VectorXd q(n == 2 ? 2 : 3);
      if (n == 2)
        q << X[1], -X[0];
      else
        q << X[2], -X[1], X[0];
      const Eigen::VectorXd expected = G.hodge_star(n - 1).cwiseProduct(
          de_rham(
              K, n - 1, [&](const Eigen::VectorXd&) { return Eigen::VectorXd(o * q); }, 0)
              .values());
      EXPECT_LT((dual - expected).cwiseAbs().maxCoeff(), 1e-12) << n << " " << jitter;
    }
  // A tilted plane in R³: the Kuhn square mapped by an orthonormal pair.
  {
    const Mesh square = jittered(kuhn_grid(2, 4), 0.25, 12);
    Mesh tilted = square;
    const Eigen::Vector3d u = Eigen::Vector3d(1, 2, 2) / 3, w = Eigen::Vector3d(2, 1, -2) / 3;
    tilted.vertices.resize(square.vertices.rows(), 3);
    for (Index v = 0; v < square.vertices.rows(); ++v)
      tilted.vertices.row(v) = (square.vertices(v, 0) * u + square.vertices(v, 1) * w).transpose();
    const SimplicialComplex K = tilted.complex();
    const Geometry G(K);
    const Eigen::RowVector3d X = (0.3 * u - 1.1 * w).transpose(), normal = u.cross(w).transpose();
    const Eigen::VectorXd dual = dual_flat_of_dual_field(G, (X + 5 * normal).replicate(K.num_top_simplices(), 1));
    EXPECT_LT((dual_sharp(G, dual).rowwise() - X).cwiseAbs().maxCoeff(), 1e-12);  // the tangential part
  }
  // X = (sin y, x²) at the vertices, its dual ♭ and back to the top
  // simplices, against X at their barycentres (interior simplices).
  for (double jitter : {0.0, 0.2}) {
    std::vector<double> errors;
    for (int n : {8, 16, 32}) {
      const Mesh m = kuhn_grid(2, n);
      const SimplicialComplex K = (jitter > 0 ? jittered(m, 1.0 / n, 4, jitter) : m).complex();
      const Geometry G(K);
      Eigen::MatrixXd field(K.num_vertices(), 2);
      for (Index v = 0; v < K.num_vertices(); ++v)
        field.row(v) << std::sin(K.positions()(v, 1)), K.positions()(v, 0) * K.positions()(v, 0);
      const Eigen::MatrixXd back = dual_sharp(G, dual_flat_of_primal_field(G, field));
      const IndexMatrixView t = K.simplices(2);
      double worst = 0;
      for (Index i = 0; i < t.rows(); ++i) {
        bool inside = true;
        for (int j = 0; j < 3; ++j) inside = inside && !K.on_boundary(0)[t(i, j)];
        if (!inside) continue;
        const Eigen::RowVectorXd x =
            (K.positions().row(t(i, 0)) + K.positions().row(t(i, 1)) + K.positions().row(t(i, 2))) / 3;
        worst = std::max(worst, std::hypot(back(i, 0) - std::sin(x[1]), back(i, 1) - x[0] * x[0]));
      }
      errors.push_back(worst);
    }
    RecordProperty(jitter > 0 ? "jittered_errors" : "kuhn_errors",
                   std::to_string(errors[0]) + " " + std::to_string(errors[1]) + " " + std::to_string(errors[2]));
    std::printf("dual sharp of dual flat, X = (sin y, x^2), jitter %.1f: largest error %.3g %.3g %.3g\n", jitter,
                errors[0], errors[1], errors[2]);
    EXPECT_GT(std::log2(errors.front() / errors.back()) / 2, 0.7) << errors[0] << " " << errors[1] << " " << errors[2];
  }
}

}  // namespace
}  // namespace dec
