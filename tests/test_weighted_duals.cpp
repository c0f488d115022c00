// Weighted (orthogonal, power) duals: GeometryOptions::vertex_weights.
// Constant weights are the circumcentric dual; support volumes still tile
// the complex; ⋆ against power centres solved here from their defining
// equations; and the property the weights exist for: on a regular
// triangulation no interior power-dual volume is negative, where the
// circumcentric ones of the same mesh are (Mullen et al. 2011, "HOT", §3;
// de Goes et al. 2014, "Weighted Triangulations for Geometry Processing",
// §2–3).

#include <dec/examples.hpp>
#include <dec/generators.hpp>
#include <dec/geometry.hpp>

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <gtest/gtest.h>

#include "test_support.hpp"

#include <cmath>
#include <limits>
#include <memory>
#include <random>

using namespace dec;

namespace {

// Longest edge of the complex: the length scale of tolerances.
double longest_edge(const Geometry& G) { return G.volume(1).maxCoeff(); }

GeometryOptions with_weights(Eigen::VectorXd w) {
  GeometryOptions o;
  o.vertex_weights = std::move(w);
  return o;
}

// Random weights uniform in [−s², s²], s = `fraction` × the longest edge.
Eigen::VectorXd random_weights(const Geometry& G, double fraction, std::mt19937& rng) {
  const double s = fraction * longest_edge(G);
  std::uniform_real_distribution<double> u(-s * s, s * s);
  Eigen::VectorXd w(G.complex().num_vertices());
  for (Index v = 0; v < w.size(); ++v) w[v] = u(rng);
  return w;
}

// A jittered n × n grid of the unit-spaced square, each cell split by its
// locally Delaunay diagonal (the one whose opposite angles sum to less
// than π); across cell sides the opposite angles stay near π/2 for jitter
// ≤ 0.15, so the triangulation is Delaunay (the tests check it: every
// interior circumcentric ⋆1 ≥ 0).
SimplicialComplex jittered_delaunay_grid(int n, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> jitter(-0.15, 0.15);
  PositionMatrix X((n + 1) * (n + 1), 2);
  auto id = [&](int i, int j) { return i * (n + 1) + j; };
  for (int i = 0; i <= n; ++i)
    for (int j = 0; j <= n; ++j) X.row(id(i, j)) << i + jitter(rng), j + jitter(rng);
  auto angle = [&](int apex, int a, int b) {
    const Eigen::Vector2d u = (X.row(a) - X.row(apex)).transpose(), w = (X.row(b) - X.row(apex)).transpose();
    return std::atan2(std::abs(u.x() * w.y() - u.y() * w.x()), u.dot(w));
  };
  IndexMatrix T(2 * n * n, 3);
  int t = 0;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const int a = id(i, j), b = id(i + 1, j), c = id(i + 1, j + 1), d = id(i, j + 1);
      // Diagonal ac is locally Delaunay iff the angles at b and d sum to ≤ π.
      if (angle(b, a, c) + angle(d, a, c) <= M_PI) {
        T.row(t++) << a, b, c;
        T.row(t++) << a, c, d;
      } else {
        T.row(t++) << a, b, d;
        T.row(t++) << b, c, d;
      }
    }
  return SimplicialComplex(T, X);
}

// Power centre of the points P (rows) with weights w, in their affine
// hull, from its definition: |c − p_i|² − w_i = |c − p_0|² − w_0, i.e.
// 2 (p_i − p_0)·(c − p_0) = |p_i − p_0|² − (w_i − w_0), plus c − p_0 in
// the span of the edges (a full-dimensional 2×2 or 3×3 system when the
// points span the space; otherwise the constraint rows are added).
Eigen::VectorXd power_centre(const Eigen::MatrixXd& P, const Eigen::VectorXd& w) {
  const Index k = P.rows() - 1, N = P.cols();
  Eigen::MatrixXd E(N, k);
  for (Index i = 0; i < k; ++i) E.col(i) = (P.row(i + 1) - P.row(0)).transpose();
  Eigen::VectorXd b(k);
  for (Index i = 0; i < k; ++i) b[i] = E.col(i).squaredNorm() - (w[i + 1] - w[0]);
  if (k == N) return P.row(0).transpose() + (2 * E.transpose()).lu().solve(b);
  // A triangle in R^3: the third row asks c − p_0 ⟂ the normal.
  EXPECT_TRUE(k == 2 && N == 3) << "power_centre: only full-dimensional simplices and triangles in R^3";
  Eigen::Matrix3d A;
  A.topRows(2) = 2 * E.transpose();
  const Eigen::Vector3d e0 = E.col(0), e1 = E.col(1);
  A.row(2) = e0.cross(e1).transpose();
  const Eigen::Vector3d rhs(b[0], b[1], 0);
  return P.row(0).transpose() + A.lu().solve(rhs);
}

// ⋆1 of a triangle mesh (in R^2 or R^3), independently of the library:
// per edge, Σ over its triangles of the signed distance from the
// triangle's power centre to the edge's line (positive towards the
// opposite vertex), over |e|.
Eigen::VectorXd star1_from_power_centres(const SimplicialComplex& K, const Eigen::VectorXd& w) {
  const IndexMatrixView tri = K.simplices(2), edges = K.top_simplex_faces(1);
  const PositionMatrix& X = K.positions();
  Eigen::VectorXd dual = Eigen::VectorXd::Zero(K.num_simplices(1)), length(K.num_simplices(1));
  // Local edges of a sorted triangle: 01, 02, 12; opposite vertices 2, 1, 0.
  const int ends[3][3] = {{0, 1, 2}, {0, 2, 1}, {1, 2, 0}};
  for (Index t = 0; t < tri.rows(); ++t) {
    Eigen::MatrixXd P(3, X.cols());
    Eigen::VectorXd wt(3);
    for (int i = 0; i < 3; ++i) P.row(i) = X.row(tri(t, i)), wt[i] = w[tri(t, i)];
    const Eigen::VectorXd c = power_centre(P, wt);
    for (int e = 0; e < 3; ++e) {
      const Eigen::VectorXd a = P.row(ends[e][0]).transpose(), b = P.row(ends[e][1]).transpose();
      const Eigen::VectorXd o = P.row(ends[e][2]).transpose();
      const Eigen::VectorXd u = (b - a).normalized();
      // Components orthogonal to the edge, in the triangle's plane.
      const Eigen::VectorXd to_c = (c - a) - (c - a).dot(u) * u, to_o = (o - a) - (o - a).dot(u) * u;
      const double h = to_c.dot(to_o.normalized());
      dual[edges(t, e)] += h;
      length[edges(t, e)] = (b - a).norm();
    }
  }
  return dual.cwiseQuotient(length);
}

// ⋆_{n−1} of a tetrahedral mesh from explicit power centres: per
// triangle, Σ over its tetrahedra of the signed distance from the
// tetrahedron's power centre to the triangle's plane (positive towards
// the opposite vertex), over |f|.
Eigen::VectorXd star2_from_power_centres(const SimplicialComplex& K, const Eigen::VectorXd& w) {
  const IndexMatrixView tet = K.simplices(3), faces = K.top_simplex_faces(2);
  const PositionMatrix& X = K.positions();
  Eigen::VectorXd dual = Eigen::VectorXd::Zero(K.num_simplices(2)), area(K.num_simplices(2));
  // Local triangles of a sorted tetrahedron (lexicographic): 012 013 023 123.
  const int corners[4][4] = {{0, 1, 2, 3}, {0, 1, 3, 2}, {0, 2, 3, 1}, {1, 2, 3, 0}};
  for (Index t = 0; t < tet.rows(); ++t) {
    Eigen::MatrixXd P(4, 3);
    Eigen::VectorXd wt(4);
    for (int i = 0; i < 4; ++i) P.row(i) = X.row(tet(t, i)), wt[i] = w[tet(t, i)];
    const Eigen::Vector3d c = power_centre(P, wt);
    for (int f = 0; f < 4; ++f) {
      const Eigen::Vector3d a = P.row(corners[f][0]), b = P.row(corners[f][1]), d = P.row(corners[f][2]);
      const Eigen::Vector3d o = P.row(corners[f][3]);
      Eigen::Vector3d normal = (b - a).cross(d - a);
      area[faces(t, f)] = normal.norm() / 2;
      normal.normalize();
      if (normal.dot(o - a) < 0) normal = -normal;
      dual[faces(t, f)] += normal.dot(c - a);
    }
  }
  return dual.cwiseQuotient(area);
}

// The meshes of the reproduction tests: a 2D patch, surfaces in R^3 (the
// irregular sphere's slim triangles take the recursion, not the closed
// forms), 3D Kuhn and Example-42 boxes.
std::vector<Mesh> test_meshes() {
  return {regular_plane(5, PlaneLattice::right), icosphere(2), irregular_icosphere(1), box(3, CubeSplit::kuhn),
          box(3)};
}

}  // namespace

TEST(WeightedDuals, ConstantWeightsGiveTheCircumcentricDualsBitForBit) {
  for (const Mesh& mesh : test_meshes()) {
    const SimplicialComplex K = mesh.complex();
    const Geometry plain(K);
    const double h = longest_edge(plain);
    for (const double c : {0.0, 0.37 * h * h, -2.5 * h * h}) {
      const Geometry weighted(K, with_weights(Eigen::VectorXd::Constant(K.num_vertices(), c)));
      EXPECT_TRUE(weighted.power_dual());
      for (int k = 0; k <= K.dimension(); ++k) {
        EXPECT_TRUE(weighted.circumcenter_barycentric(k) == plain.circumcenter_barycentric(k)) << mesh.source;
        EXPECT_TRUE(weighted.dual_volume(k) == plain.dual_volume(k)) << mesh.source << " degree " << k;
        EXPECT_TRUE(weighted.hodge_star(k) == plain.hodge_star(k)) << mesh.source << " degree " << k;
      }
    }
  }
}

TEST(WeightedDuals, TinyWeightsTakeTheGeneralPathAndAgreeWithTheClosedForms) {
  // Weights of 1e-14 h² differ between the vertices of every simplex, so
  // every top simplex takes the frame recursion with the power-centre
  // right-hand side; the circumcentric run takes the closed forms where
  // simplices are well shaped. They agree to round-off.
  std::mt19937 rng(7);
  for (const Mesh& mesh : test_meshes()) {
    const SimplicialComplex K = mesh.complex();
    const Geometry plain(K);
    const double h = longest_edge(plain);
    const Geometry weighted(K, with_weights(random_weights(plain, 1e-7, rng)));
    for (int k = 0; k <= K.dimension(); ++k) {
      const double scale = std::pow(h, K.dimension() - k) / (k == 0 ? 1.0 : plain.volume(k).minCoeff());
      EXPECT_LT((weighted.hodge_star(k) - plain.hodge_star(k)).lpNorm<Eigen::Infinity>(), 1e-11 * scale)
          << mesh.source << " degree " << k;
    }
  }
}

TEST(WeightedDuals, AddingAConstantToTheWeightsChangesNothing) {
  std::mt19937 rng(11);
  for (const Mesh& mesh : test_meshes()) {
    const SimplicialComplex K = mesh.complex();
    const Geometry plain(K);
    const double h = longest_edge(plain);
    const Eigen::VectorXd w = random_weights(plain, 0.3, rng);
    const Geometry a(K, with_weights(w)), b(K, with_weights(w.array() + 3 * h * h));
    for (int k = 0; k <= K.dimension(); ++k) {
      const double scale = a.hodge_star(k).lpNorm<Eigen::Infinity>();
      EXPECT_LT((a.hodge_star(k) - b.hodge_star(k)).lpNorm<Eigen::Infinity>(), 1e-12 * scale)
          << mesh.source << " degree " << k;
    }
  }
}

TEST(WeightedDuals, SupportVolumesSumToTheVolumeWithRandomWeights) {
  std::mt19937 rng(3);
  std::vector<SimplicialComplex> complexes;
  complexes.push_back(jittered_delaunay_grid(8, 1));
  complexes.push_back(icosphere(2).complex());
  complexes.push_back(box(3, CubeSplit::kuhn).complex());
  complexes.push_back(box(3).complex());
  for (const SimplicialComplex& K : complexes) {
    const int n = K.dimension();
    const Geometry plain(K);
    const Geometry G(K, with_weights(random_weights(plain, 0.7, rng)));
    const double total = G.volume(n).sum();
    Index negative = 0;
    for (int k = 0; k <= n; ++k) {
      EXPECT_NEAR(G.support_volume(k).sum(), total, 1e-12 * total) << "degree " << k;
      negative += G.star_report(k).negative;
    }
    // Random weights of this size make the triangulation far from
    // regular: the sums hold with signed pieces, not trivially.
    EXPECT_GT(negative, 0) << "complex " << &K - complexes.data();
  }
}

TEST(WeightedDuals, StarOneIsTheSumOfPowerCentreDistancesOverTheEdge) {
  std::mt19937 rng(5);
  std::vector<SimplicialComplex> complexes;
  complexes.push_back(jittered_delaunay_grid(6, 2));      // R^2: 2×2 systems
  complexes.push_back(irregular_icosphere(1).complex());  // R^3: 3×3 systems
  for (const SimplicialComplex& K : complexes) {
    const Geometry plain(K);
    const Eigen::VectorXd w = random_weights(plain, 0.3, rng);
    const Geometry G(K, with_weights(w));
    const Eigen::VectorXd expected = star1_from_power_centres(K, w);
    EXPECT_LT((G.hodge_star(1) - expected).lpNorm<Eigen::Infinity>(), 1e-10 * expected.lpNorm<Eigen::Infinity>());
    // The same check of the circumcentric star, with zero weights.
    const Eigen::VectorXd circumcentric = star1_from_power_centres(K, Eigen::VectorXd::Zero(K.num_vertices()));
    EXPECT_LT((plain.hodge_star(1) - circumcentric).lpNorm<Eigen::Infinity>(),
              1e-10 * circumcentric.lpNorm<Eigen::Infinity>());
    EXPECT_GT((expected - circumcentric).lpNorm<Eigen::Infinity>(), 1e-3 * circumcentric.lpNorm<Eigen::Infinity>());
  }
}

TEST(WeightedDuals, StarTwoOfTetrahedraIsTheSumOfPowerCentreDistancesOverTheFace) {
  std::mt19937 rng(6);
  const SimplicialComplex K = box(3).complex();
  const Geometry plain(K);
  const Eigen::VectorXd w = random_weights(plain, 0.3, rng);
  const Geometry G(K, with_weights(w));
  const Eigen::VectorXd expected = star2_from_power_centres(K, w);
  EXPECT_LT((G.hodge_star(2) - expected).lpNorm<Eigen::Infinity>(), 1e-10 * expected.lpNorm<Eigen::Infinity>());
}

TEST(WeightedDuals, EdgeLengthsAndWeightsGiveThePositionsPowerDuals) {
  std::mt19937 rng(9);
  for (const Mesh& mesh : test_meshes()) {
    const SimplicialComplex K = mesh.complex();
    const Geometry plain(K);
    const GeometryOptions options = with_weights(random_weights(plain, 0.3, rng));
    const Geometry from_positions(K, options), from_lengths(K, plain.volume(1), options);
    for (int k = 0; k <= K.dimension(); ++k) {
      const double scale = from_positions.hodge_star(k).lpNorm<Eigen::Infinity>();
      EXPECT_LT((from_positions.hodge_star(k) - from_lengths.hodge_star(k)).lpNorm<Eigen::Infinity>(), 1e-9 * scale)
          << mesh.source << " degree " << k;
    }
    const std::vector<std::string> built = from_lengths.computed_quantities();
    EXPECT_NE(std::find(built.begin(), built.end(), "power_center(1)"), built.end());
  }
}

// The key property. A triangulation of points x_i is Delaunay iff it is
// the projection of the lower convex hull of the lifted points
// (x_i, |x_i|²); it is regular for points y_i with weights w_i iff it is
// the projection of the lower hull of (y_i, |y_i|² − w_i). With y = A x
// (A invertible, det A > 0) and w_i = |y_i|² − |x_i|², the second lift is
// (A x_i, |x_i|²): the first one mapped by (x, z) ↦ (A x, z), an
// invertible linear map that keeps the vertical direction, so it maps
// lower facets to lower facets. The Delaunay triangulation of x is
// therefore a regular triangulation of (y, w), lifted by the convex
// quadratic |A⁻¹ y|². Moreover the power of p with respect to (y_i, w_i)
// is |p|² − 2 (Aᵀp)·x_i + |x_i|²: the power diagram of (y, w) is the
// Voronoi diagram of x mapped by A⁻ᵀ, and an interior dual cell ⋆σ maps to
// ⋆σ with its (n−k)-volume scaled by |y_σ| / (|x_σ| det A) (the normal
// k-frame of the cell is σ's; a flat of codimension k scales by
// |det M| · |M⁻ᵀ (σ's frame)|, M = A⁻ᵀ): ⋆_k(y, w) = ⋆_k(x) / det A on
// interior simplices, exactly.
namespace {

struct RegularScene {
  std::unique_ptr<SimplicialComplex> delaunay, stretched;
  std::unique_ptr<Geometry> voronoi, circumcentric, power;
  double det = 0;
};

RegularScene stretch(const SimplicialComplex& K, const Eigen::MatrixXd& A) {
  RegularScene s;
  // Centred: the weights are then O(|y| h) rather than O((|y| + offset) h),
  // and the power centre's right-hand side |r|² − (w_i − w_0) cancels
  // fewer digits (about log10(|y|/h), the comparison's 1e-10).
  const PositionMatrix X = K.positions().rowwise() - K.positions().colwise().mean();
  const PositionMatrix Y = X * A.transpose();
  Eigen::VectorXd w(K.num_vertices());
  for (Index v = 0; v < w.size(); ++v) w[v] = Y.row(v).squaredNorm() - X.row(v).squaredNorm();
  s.delaunay = std::make_unique<SimplicialComplex>(K.simplices(K.dimension()), X);
  s.stretched = std::make_unique<SimplicialComplex>(K.simplices(K.dimension()), Y);
  s.voronoi = std::make_unique<Geometry>(*s.delaunay);
  s.circumcentric = std::make_unique<Geometry>(*s.stretched);
  s.power = std::make_unique<Geometry>(*s.stretched, with_weights(w));
  s.det = A.determinant();
  return s;
}

// Every claim above, on one scene; returns the circumcentric negative
// interior entries of ⋆_{n−1} on the stretched points.
Index check_regular(const RegularScene& s) {
  const int n = s.delaunay->dimension();
  for (int k = 0; k < n; ++k) {
    EXPECT_EQ(star_signs(*s.voronoi, k).negative_interior, 0) << "the unstretched mesh is not Delaunay, degree " << k;
    EXPECT_EQ(star_signs(*s.power, k).negative_interior, 0) << "power dual, interior, degree " << k;
    const Eigen::VectorXd& power = s.power->hodge_star(k);
    const Eigen::VectorXd& voronoi = s.voronoi->hodge_star(k);
    const auto& boundary = s.stretched->on_boundary(k);
    const double scale = voronoi.lpNorm<Eigen::Infinity>() / s.det;
    for (Index f = 0; f < power.size(); ++f)
      if (!boundary[f]) EXPECT_NEAR(power[f], voronoi[f] / s.det, 1e-10 * scale) << "degree " << k << " simplex " << f;
  }
  return star_signs(*s.circumcentric, n - 1).negative_interior;
}

}  // namespace

TEST(WeightedDuals, RegularTriangulationHasNoNegativeInteriorPowerDualIn2D) {
  const SimplicialComplex K = jittered_delaunay_grid(12, 4);
  Eigen::Matrix2d A;
  A << 8, 3, 0, 1;  // stretch 8× in x, shear
  const RegularScene s = stretch(K, A);
  const Index interior_edges = K.num_simplices(1) - K.boundary_simplices(1).size();
  const Index circumcentric_negative = check_regular(s);
  // Stretched, most interior cotan weights are negative (measured: see
  // the message), and the interior vertex areas some too.
  EXPECT_GT(circumcentric_negative, interior_edges / 4) << circumcentric_negative << " of " << interior_edges;
  EXPECT_GT(star_signs(*s.circumcentric, 0).negative_interior, 0);
  EXPECT_FALSE(s.circumcentric->delaunay());
}

TEST(WeightedDuals, RegularTriangulationHasNoNegativeInteriorPowerDualIn3D) {
  // The Kuhn box: Delaunay (degenerately: each cube's 8 corners are
  // cospherical, so some entries are zero, and stay zero).
  const SimplicialComplex K = box(4, CubeSplit::kuhn).complex();
  Eigen::Matrix3d A;
  A << 8, 2, 1, 0, 1, 0.5, 0, 0, 1;
  const RegularScene s = stretch(K, A);
  const Index interior_faces = K.num_simplices(2) - K.boundary_simplices(2).size();
  const Index circumcentric_negative = check_regular(s);
  EXPECT_GT(circumcentric_negative, interior_faces / 10) << circumcentric_negative << " of " << interior_faces;
  EXPECT_GT(star_signs(*s.circumcentric, 1).negative_interior, 0);
  EXPECT_FALSE(s.circumcentric->delaunay());
}

TEST(WeightedDuals, BadWeightsAreRefusedNamingTheVertex) {
  const SimplicialComplex K = regular_plane(2).complex();
  const Eigen::VectorXd lengths = Geometry(K).volume(1);
  using test::expect_input_error;
  expect_input_error([&] { Geometry G(K, with_weights(Eigen::VectorXd::Zero(3))); }, {"3 vertex weights", "9 vertices"});
  expect_input_error([&] { Geometry G(K, lengths, with_weights(Eigen::VectorXd::Zero(10))); },
                     {"10 vertex weights", "9 vertices"});
  for (const double bad : {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
    Eigen::VectorXd w = Eigen::VectorXd::Zero(9);
    w[4] = bad;
    expect_input_error([&] { Geometry G(K, with_weights(w)); }, {K.describe(0, 4), "finite"});
    expect_input_error([&] { Geometry G(K, lengths, with_weights(w)); }, {K.describe(0, 4), "finite"});
  }
}

TEST(WeightedDuals, StarSignsSplitTheStarReportsCounts) {
  std::mt19937 rng(13);
  for (const Mesh& mesh : test_meshes()) {
    const SimplicialComplex K = mesh.complex();
    const Geometry plain(K);
    const Geometry G(K, with_weights(random_weights(plain, 0.7, rng)));
    for (const Geometry* g : {&plain, &G})
      for (int k = 0; k <= K.dimension(); ++k) {
        const StarSigns s = star_signs(*g, k);
        const StarReport r = g->star_report(k);
        EXPECT_EQ(s.negative_interior + s.negative_boundary, r.negative) << mesh.source << " degree " << k;
        EXPECT_EQ(s.zero_interior + s.zero_boundary, r.zero) << mesh.source << " degree " << k;
      }
  }
}
