// The example complexes of the Poincaré paper (Examples 26, 37, 46) and
// the closed surfaces: counts, Euler characteristics and Betti numbers,
// manifold and orientation checks (combinatorial and geometric), and the
// paper's structural claims where they can be checked.

#include <dec/examples.hpp>
#include <dec/geometry.hpp>
#include <dec/generators.hpp>

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <set>

#include "test_support.hpp"

using namespace dec;

namespace {

const double pi = 3.14159265358979323846;

using test::signed_volume_times_factorial;

double factorial(int d) {
  double f = 1;
  for (int i = 2; i <= d; ++i) f *= i;
  return f;
}

// The volume a closed triangulated surface in R^3 encloses, Σ over the
// triangles of the signed volume of [origin, a, b, c]: positive iff it is
// outward oriented.
double enclosed_volume(const Mesh& m) {
  double v = 0;
  for (Index t = 0; t < m.simplices.rows(); ++t) {
    Eigen::Matrix3d x;
    for (int i = 0; i < 3; ++i) x.row(i) = m.vertices.row(m.simplices(t, i));
    v += x.determinant() / 6;
  }
  return v;
}

// Betti numbers over the reals from dense ranks of ∂ (small complexes).
std::vector<Index> betti_numbers(const SimplicialComplex& K) {
  const int n = K.dimension();
  std::vector<Index> rank(n + 2, 0);
  for (int k = 1; k <= n; ++k) rank[k] = Eigen::FullPivLU<Eigen::MatrixXd>(Eigen::MatrixXd(K.boundary(k))).rank();
  std::vector<Index> b(n + 1);
  for (int k = 0; k <= n; ++k) b[k] = K.num_simplices(k) - rank[k] - rank[k + 1];
  return b;
}

// The checks every generated mesh must pass: no unused vertex, an
// orientable pseudomanifold whose consistent orientation is the output's.
void expect_oriented_pseudomanifold(const Mesh& m) {
  const SimplicialComplex K = m.complex();
  EXPECT_EQ(K.num_unused_input_vertices(), 0) << m.source;
  const OrientationReport& o = K.orientation();
  EXPECT_TRUE(o.pseudomanifold) << m.source << ": " << o.message;
  EXPECT_TRUE(o.orientable) << m.source << ": " << o.message;
  EXPECT_EQ(o.flipped, 0) << m.source;
  EXPECT_EQ(K.top_components().count, 1) << m.source;
}

// DPL Defs. 35–36: tries to build the complex from its first top
// simplex by one-ring cone augmentations w ◇ c_{n−1}, adding one vertex
// at a time (the smallest that works) together with every triangle it
// completes. c_{n−1} (the edges opposite w) must lie on the current
// boundary and in the one-ring of one vertex (all its edges share a
// vertex). Returns the number of vertices that could not be added (0: an
// augmentation order exists; the greedy search may miss one, but for
// the lattice it does not, and for a non-contractible complex none can
// exist, Remark 38). 2D only.
Index vertices_left_by_one_ring_augmentation(const SimplicialComplex& K) {
  const IndexMatrixView tri = K.simplices(2);
  const IndexMatrixView tri_edges = K.top_simplex_faces(1);
  const Index V = K.num_vertices();
  std::vector<std::vector<Index>> triangles_of(V);
  for (Index t = 0; t < tri.rows(); ++t)
    for (int i = 0; i < 3; ++i) triangles_of[tri(t, i)].push_back(t);
  std::vector<bool> present(V, false), added(tri.rows(), false);
  std::vector<int> edge_use(K.num_simplices(1), 0);  // present triangles per edge
  auto add_triangle = [&](Index t) {
    added[t] = true;
    for (int c = 0; c < 3; ++c) ++edge_use[tri_edges(t, c)];
  };
  for (int i = 0; i < 3; ++i) present[tri(0, i)] = true;
  add_triangle(0);
  Index left = V - 3;
  while (left > 0) {
    bool progress = false;
    for (Index w = 0; w < V && !progress; ++w) {
      if (present[w]) continue;
      std::vector<Index> cone;
      std::vector<std::array<int, 2>> base;
      for (Index t : triangles_of[w]) {
        std::vector<int> others;
        for (int i = 0; i < 3; ++i)
          if (tri(t, i) != w) others.push_back(tri(t, i));
        if (present[others[0]] && present[others[1]]) cone.push_back(t), base.push_back({others[0], others[1]});
      }
      if (cone.empty()) continue;
      bool on_boundary = true;
      for (const auto& e : base) on_boundary = on_boundary && edge_use[K.find_simplex({e[0], e[1]})] == 1;
      bool one_ring = false;
      for (int candidate : base[0]) {
        bool all = true;
        for (const auto& e : base) all = all && (e[0] == candidate || e[1] == candidate);
        one_ring = one_ring || all;
      }
      if (!on_boundary || !one_ring) continue;
      present[w] = true;
      for (Index t : cone) add_triangle(t);
      --left;
      progress = true;
    }
    if (!progress) break;
  }
  return left;
}

// DPL Def. 21 checked geometrically: for every simplex σ not containing
// the centre, the cone centre ◇ σ is a union of simplices of K, i.e. the
// (k+1)-simplices of K inside conv(centre, σ) fill its volume (simplices
// of a triangulation do not overlap). A cone that is degenerate (the
// centre in the affine hull of σ) is the zero chain. Returns the number
// of simplices whose cone is not expressible.
int cones_not_in_the_complex(const SimplicialComplex& K, Index centre) {
  const PositionMatrix& x = K.positions();
  const Eigen::VectorXd c = x.row(centre).transpose();
  int bad = 0;
  for (int k = 0; k < K.dimension(); ++k) {
    const IndexMatrixView sigma = K.simplices(k), tau = K.simplices(k + 1);
    for (Index s = 0; s < sigma.rows(); ++s) {
      bool has_centre = false;
      Eigen::MatrixXd A(x.cols(), k + 1);
      for (int i = 0; i <= k; ++i) {
        has_centre = has_centre || sigma(s, i) == centre;
        A.col(i) = x.row(sigma(s, i)).transpose() - c;
      }
      if (has_centre) continue;
      const double gram = (A.transpose() * A).determinant();
      double scale = 1;
      for (int i = 0; i <= k; ++i) scale *= A.col(i).squaredNorm();
      if (gram < 1e-12 * scale) continue;  // degenerate cone: zero
      const double cone_volume = std::sqrt(gram) / factorial(k + 1);
      double covered = 0;
      for (Index t = 0; t < tau.rows(); ++t) {
        bool inside = true;
        for (int i = 0; i <= k + 1 && inside; ++i) {
          const Eigen::VectorXd p = x.row(tau(t, i)).transpose() - c;
          const Eigen::VectorXd lambda = A.colPivHouseholderQr().solve(p);
          inside = (A * lambda - p).norm() < 1e-9 && lambda.minCoeff() > -1e-9 && lambda.sum() < 1 + 1e-9;
        }
        if (!inside) continue;
        Eigen::MatrixXd B(x.cols(), k + 1);
        for (int i = 0; i <= k; ++i) B.col(i) = (x.row(tau(t, i + 1)) - x.row(tau(t, 0))).transpose();
        covered += std::sqrt((B.transpose() * B).determinant()) / factorial(k + 1);
      }
      bad += std::abs(covered - cone_volume) > 1e-9 * cone_volume;
    }
  }
  return bad;
}

std::set<std::vector<int>> sorted_simplices(const Mesh& m) {
  std::set<std::vector<int>> out;
  for (Index t = 0; t < m.simplices.rows(); ++t) {
    std::vector<int> s(m.simplices.row(t).data(), m.simplices.row(t).data() + m.simplices.cols());
    std::sort(s.begin(), s.end());
    out.insert(s);
  }
  return out;
}

}  // namespace

// --- Example 37: the regular plane --------------------------------------------

TEST(RegularPlane, CountsEulerCharacteristicAndOrientation) {
  for (PlaneLattice lattice : {PlaneLattice::equilateral, PlaneLattice::right})
    for (int n = 1; n <= 4; ++n) {
      const Mesh m = regular_plane(n, lattice);
      ASSERT_EQ(m.vertices.cols(), 2);
      const SimplicialComplex K = m.complex();
      EXPECT_EQ(K.simplex_counts(), (std::vector<Index>{(n + 1) * (n + 1), 3 * n * n + 2 * n, 2 * n * n}));
      EXPECT_EQ(K.euler_characteristic(), 1);
      EXPECT_EQ(betti_numbers(K), (std::vector<Index>{1, 0, 0}));
      expect_oriented_pseudomanifold(m);
      double area = 0;
      for (Index t = 0; t < m.simplices.rows(); ++t) {
        const double v = signed_volume_times_factorial(m, t);
        ASSERT_GT(v, 0) << m.source << " triangle " << t;
        area += v / 2;
      }
      EXPECT_NEAR(area, lattice == PlaneLattice::right ? 1.0 : std::sqrt(3.0) / 2, 1e-14);
      const SimplicialComplex boundary = *K.boundary_complex();
      EXPECT_EQ(boundary.num_top_simplices(), 4 * n);
      EXPECT_EQ(boundary.euler_characteristic(), 0);  // one circle
      EXPECT_EQ(boundary.vertex_components().count, 1);
    }
}

TEST(RegularPlane, EquilateralLatticeHasAllEdgesOfLengthOneOverN) {
  const int n = 5;
  const SimplicialComplex K = regular_plane(n).complex();
  const IndexMatrixView e = K.simplices(1);
  for (Index i = 0; i < e.rows(); ++i)
    EXPECT_NEAR((K.positions().row(e(i, 0)) - K.positions().row(e(i, 1))).norm(), 1.0 / n, 1e-14);
}

TEST(RegularPlane, RightLatticeIsTheTraceOfExample42OnTheCubeFaces) {
  // The boundary triangles of box(n) on the face z = 0, as point sets, are
  // exactly the triangles of regular_plane(n, right).
  const int n = 3;
  auto key = [](const Eigen::RowVectorXd& p) { return std::make_pair(std::lround(p[0] * 60), std::lround(p[1] * 60)); };
  using Triangle = std::set<std::pair<long, long>>;
  std::set<Triangle> plane, face;
  const Mesh p = regular_plane(n, PlaneLattice::right);
  for (Index t = 0; t < p.simplices.rows(); ++t) {
    Triangle s;
    for (int i = 0; i < 3; ++i) s.insert(key(p.vertices.row(p.simplices(t, i))));
    plane.insert(s);
  }
  const SimplicialComplex box_boundary = *box(n).complex().boundary_complex();
  const IndexMatrixView tri = box_boundary.simplices(2);
  for (Index t = 0; t < tri.rows(); ++t) {
    bool on_face = true;
    Triangle s;
    for (int i = 0; i < 3; ++i) {
      const Eigen::RowVectorXd x = box_boundary.positions().row(tri(t, i));
      on_face = on_face && x[2] == 0;
      s.insert(key(x));
    }
    if (on_face) face.insert(s);
  }
  EXPECT_EQ(face, plane);
}

TEST(RegularPlane, IsGeneralizedStarShapedByOneRingAugmentation) {
  // DPL Example 37: the regular triangulation is obtained from one
  // triangle by successive one-ring cone augmentations (Defs. 35–36).
  for (int n = 1; n <= 6; ++n) EXPECT_EQ(vertices_left_by_one_ring_augmentation(regular_plane(n).complex()), 0) << n;
}

// --- Example 26: the star-shaped ball -------------------------------------------

TEST(StarBall, IsAPositivelyOrientedBallWithASphereAsBoundary) {
  for (SphereTriangulation sphere : {SphereTriangulation::cross_polytope, SphereTriangulation::simplex})
    for (int d = 1; d <= 4; ++d)
      for (int shells = 1; shells <= 4; ++shells) {
        const Mesh m = star_ball(d, shells, sphere);
        SCOPED_TRACE(m.source);
        ASSERT_EQ(m.vertices.cols(), d);
        const bool cross = sphere == SphereTriangulation::cross_polytope;
        const int sphere_vertices = cross ? 2 * d : d + 1, facets = cross ? 1 << d : d + 1;
        EXPECT_EQ(m.vertices.rows(), 1 + shells * sphere_vertices);
        EXPECT_EQ(m.simplices.rows(), facets * (1 + d * (shells - 1)));
        // Every vertex on its shell: v_i^k at radius k.
        for (Index v = 1; v < m.vertices.rows(); ++v)
          EXPECT_NEAR(m.vertices.row(v).norm(), 1 + (v - 1) / sphere_vertices, 1e-13);
        // Positive, and the volumes add up to the outer polytope's:
        // (2S)^d/d! for the cross-polytope, S^d · |unit-circumradius simplex|.
        double volume = 0;
        for (Index t = 0; t < m.simplices.rows(); ++t) {
          const double v = signed_volume_times_factorial(m, t);
          ASSERT_GT(v, 1e-12) << "simplex " << t;
          volume += v / factorial(d);
        }
        double unit_simplex = 0;
        for (Index t = 0; t < facets; ++t) unit_simplex += signed_volume_times_factorial(m, t) / factorial(d);
        EXPECT_NEAR(volume, unit_simplex * std::pow(shells, d), 1e-12 * volume);
        if (cross) EXPECT_NEAR(unit_simplex, std::pow(2.0, d) / factorial(d), 1e-12);
        const SimplicialComplex K = m.complex();
        EXPECT_EQ(K.euler_characteristic(), 1);
        expect_oriented_pseudomanifold(m);
        // Every facet in two top simplices, except those on the outer
        // sphere (all vertices on shell S), which are in one.
        const IndexMatrixView f = K.simplices(d - 1);
        const Eigen::VectorXi& cofaces = K.coface_count(d - 1);
        const int first_outer = 1 + (shells - 1) * sphere_vertices;
        for (Index i = 0; i < f.rows(); ++i) {
          bool outer = true;
          for (int j = 0; j < d; ++j) outer = outer && K.input_vertex()[f(i, j)] >= first_outer;
          EXPECT_EQ(cofaces[i], outer ? 1 : 2) << K.describe(d - 1, i);
        }
        if (d >= 2) {
          const SimplicialComplex S = *K.boundary_complex();  // S^{d−1}
          EXPECT_EQ(S.num_top_simplices(), facets);
          EXPECT_EQ(S.euler_characteristic(), d % 2 ? 2 : 0);
          EXPECT_FALSE(S.boundary_complex().has_value());  // closed
          EXPECT_TRUE(S.orientation().orientable);
          EXPECT_EQ(S.vertex_components().count, 1);
        }
        if (d <= 3 && shells <= 3) {
          std::vector<Index> point(d + 1, 0);  // a ball has the homology of a point
          point[0] = 1;
          EXPECT_EQ(betti_numbers(K), point);
        }
      }
}

TEST(StarBall, IsTriviallyStarShapedAboutItsCentre) {
  // DPL Example 26's claim: every cone [c, σ] is a chain of the complex.
  for (SphereTriangulation sphere : {SphereTriangulation::cross_polytope, SphereTriangulation::simplex})
    for (int d : {2, 3})
      for (int shells : {1, 2, 3, 4}) {
        const Mesh m = star_ball(d, shells, sphere);
        EXPECT_EQ(cones_not_in_the_complex(m.complex(), 0), 0) << m.source;
      }
}

TEST(StarBall, CoversTheCrossPolytopeExactlyOnce) {
  // A true tiling: random points of the outer cross-polytope |x|_1 < S lie
  // in exactly one simplex, points outside in none.
  std::mt19937 rng(7);
  for (int d : {2, 3}) {
    const int shells = 3;
    const Mesh m = star_ball(d, shells);
    std::uniform_real_distribution<double> u(-shells - 0.5, shells + 0.5);
    for (int sample = 0; sample < 300; ++sample) {
      Eigen::VectorXd p(d);
      for (int a = 0; a < d; ++a) p[a] = u(rng);
      const double l1 = p.lpNorm<1>();
      if (std::abs(l1 - shells) < 1e-6) continue;
      int count = 0;
      for (Index t = 0; t < m.simplices.rows(); ++t) {
        Eigen::MatrixXd e(d, d);
        for (int i = 0; i < d; ++i)
          e.col(i) = (m.vertices.row(m.simplices(t, i + 1)) - m.vertices.row(m.simplices(t, 0))).transpose();
        const Eigen::VectorXd b = e.lu().solve(p - m.vertices.row(m.simplices(t, 0)).transpose());
        if (b.minCoeff() > -1e-12 && b.sum() < 1 + 1e-12) ++count;
      }
      // A point on a shared face is counted by each simplex there; random
      // points avoid faces with probability 1, so demand exactness.
      EXPECT_EQ(count, l1 < shells ? 1 : 0) << "d=" << d << " point " << p.transpose();
    }
  }
}

TEST(StarBall, FollowsThePapersFillingPatternWithLeapfrogging) {
  // In 3D, for a facet [v_1, v_2, v_3] (global order), Example 26 lists
  // [v_1^0, v_1^1, v_2^1, v_3^1]; [v_1^2, v_1^1, v_2^1, v_3^1],
  // [v_1^2, v_2^2, v_2^1, v_3^1], [v_1^2, v_2^2, v_3^2, v_3^1]; and,
  // leapfrogging, [v_1^2, v_2^2, v_3^2, v_3^3], … .
  const int d = 3, m = 6;  // cross-polytope: 6 sphere vertices
  const Mesh ball = star_ball(d, 3);
  const auto simplices = sorted_simplices(ball);
  auto v = [&](int i, int k) { return k == 0 ? 0 : 1 + (k - 1) * m + i; };
  const int a = 0, b = 2, c = 4;  // +e_0, +e_1, +e_2: the facet of the positive octant
  auto has = [&](std::vector<int> s) {
    std::sort(s.begin(), s.end());
    return simplices.count(s) == 1;
  };
  EXPECT_TRUE(has({v(a, 0), v(a, 1), v(b, 1), v(c, 1)}));
  EXPECT_TRUE(has({v(a, 2), v(a, 1), v(b, 1), v(c, 1)}));
  EXPECT_TRUE(has({v(a, 2), v(b, 2), v(b, 1), v(c, 1)}));
  EXPECT_TRUE(has({v(a, 2), v(b, 2), v(c, 2), v(c, 1)}));
  EXPECT_TRUE(has({v(a, 2), v(b, 2), v(c, 2), v(c, 3)}));
  EXPECT_TRUE(has({v(a, 2), v(b, 2), v(b, 3), v(c, 3)}));
  EXPECT_TRUE(has({v(a, 2), v(a, 3), v(b, 3), v(c, 3)}));
  // The radial segments [c, v_i^S] are chains of edges: the cone of a
  // vertex is expressible in the complex (DPL Def. 21).
  const SimplicialComplex K = ball.complex();
  for (int i = 0; i < m; ++i)
    for (int k = 0; k < 3; ++k) EXPECT_GE(K.find_simplex({v(i, k), v(i, k + 1)}), 0) << i << " " << k;
}

// --- Example 46: the non-contractible augmentation --------------------------------

TEST(Example46, IsAPinchedAnnulusMadeByConingOverTwoDisjointEdges) {
  const Mesh m = example46();
  ASSERT_EQ(m.vertices.cols(), 2);
  const SimplicialComplex K = m.complex();
  EXPECT_EQ(K.simplex_counts(), (std::vector<Index>{9, 18, 9}));
  EXPECT_EQ(K.euler_characteristic(), 0);
  EXPECT_EQ(betti_numbers(K), (std::vector<Index>{1, 1, 0}));  // one hole
  expect_oriented_pseudomanifold(m);
  double area = 0;
  for (Index t = 0; t < m.simplices.rows(); ++t) {
    const double v = signed_volume_times_factorial(m, t);
    ASSERT_GT(v, 0) << t;
    area += v / 2;
  }
  EXPECT_DOUBLE_EQ(area, 16);  // the square [−2,2]² with the notch moved above it
  // K (the first 7 rows) is a fan around c = 0: trivially star-shaped, a disk.
  Mesh fan = m;
  fan.simplices = m.simplices.topRows(7);
  fan.vertices = m.vertices.topRows(8);
  for (Index t = 0; t < 7; ++t) EXPECT_EQ(fan.simplices(t, 0), 0);
  EXPECT_EQ(fan.complex().euler_characteristic(), 1);
  EXPECT_EQ(cones_not_in_the_complex(fan.complex(), 0), 0);
  EXPECT_GT(cones_not_in_the_complex(K, 0), 0);  // the cones over w's edges cross the hole
  // w = 8 lies in two triangles that share only w: its link is two
  // disjoint edges (a pinch), so the boundary is one curve through w twice.
  EXPECT_EQ(m.simplices(7, 2), 8);
  EXPECT_EQ(m.simplices(8, 2), 8);
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j) EXPECT_NE(m.simplices(7, i), m.simplices(8, j));
  const SimplicialComplex boundary = *K.boundary_complex();
  EXPECT_EQ(boundary.vertex_components().count, 1);
  EXPECT_EQ(boundary.euler_characteristic(), -1);  // two loops joined at w
  // Remark 38: no one-ring augmentation order can build it.
  EXPECT_GT(vertices_left_by_one_ring_augmentation(K), 0);
}

// --- closed surfaces ----------------------------------------------------------------

TEST(Icosphere, CountsEulerCharacteristicRadiusAndOutwardOrientation) {
  double previous_volume = 0;
  for (int s = 0; s <= 3; ++s) {
    const Mesh m = icosphere(s);
    SCOPED_TRACE(m.source);
    const Index f = 20 << (2 * s);
    const SimplicialComplex K = m.complex();
    EXPECT_EQ(K.simplex_counts(), (std::vector<Index>{f / 2 + 2, 3 * f / 2, f}));
    EXPECT_EQ(K.euler_characteristic(), 2);
    EXPECT_FALSE(K.boundary_complex().has_value());
    expect_oriented_pseudomanifold(m);
    if (s <= 1) EXPECT_EQ(betti_numbers(K), (std::vector<Index>{1, 0, 1}));
    for (Index v = 0; v < m.vertices.rows(); ++v) EXPECT_NEAR(m.vertices.row(v).norm(), 1.0, 1e-15);
    // Outward: every [origin, a, b, c] is positive (the sphere is convex
    // around the origin), and the enclosed volume approaches 4π/3 from below.
    for (Index t = 0; t < m.simplices.rows(); ++t) {
      Eigen::Matrix3d x;
      for (int i = 0; i < 3; ++i) x.row(i) = m.vertices.row(m.simplices(t, i));
      ASSERT_GT(x.determinant(), 0) << "triangle " << t;
    }
    const double volume = enclosed_volume(m);
    EXPECT_GT(volume, previous_volume);
    EXPECT_LT(volume, 4 * pi / 3);
    previous_volume = volume;
  }
  EXPECT_NEAR(previous_volume, 4 * pi / 3, 0.01 * 4 * pi / 3);  // s = 3
}

TEST(Icosphere, LevelZeroIsTheRegularIcosahedron) {
  const SimplicialComplex K = icosphere(0).complex();
  const IndexMatrixView e = K.simplices(1);
  const double edge = 4 / std::sqrt(10 + 2 * std::sqrt(5.0));  // circumradius 1
  for (Index i = 0; i < e.rows(); ++i)
    EXPECT_NEAR((K.positions().row(e(i, 0)) - K.positions().row(e(i, 1))).norm(), edge, 1e-14);
}

void expect_torus(const Mesh& m, int N, int M, double R, double r) {
  SCOPED_TRACE(m.source);
  const SimplicialComplex K = m.complex();
  EXPECT_EQ(K.simplex_counts(), (std::vector<Index>{N * M, 3 * N * M, 2 * N * M}));
  EXPECT_EQ(K.euler_characteristic(), 0);
  EXPECT_FALSE(K.boundary_complex().has_value());
  expect_oriented_pseudomanifold(m);
  if (N * M <= 32) EXPECT_EQ(betti_numbers(K), (std::vector<Index>{1, 2, 1}));
  // Each normal agrees with the smooth outward normal at its vertices
  // (the direction from the nearest point of the core circle).
  for (Index t = 0; t < m.simplices.rows(); ++t) {
    Eigen::Vector3d x[3], outward = Eigen::Vector3d::Zero();
    for (int i = 0; i < 3; ++i) {
      x[i] = m.vertices.row(m.simplices(t, i));
      const Eigen::Vector3d core = R * Eigen::Vector3d(x[i].x(), x[i].y(), 0).normalized();
      outward += (x[i] - core).normalized();
    }
    ASSERT_GT((x[1] - x[0]).cross(x[2] - x[0]).dot(outward), 0) << "triangle " << t;
  }
  const double volume = enclosed_volume(m), exact = 2 * pi * pi * R * r * r;
  EXPECT_GT(volume, 0);
  EXPECT_LT(volume, exact);
  if (N == 64) EXPECT_NEAR(volume, exact, 0.01 * exact);
}

TEST(TorusSurface, CountsEulerCharacteristicAndOutwardOrientation) {
  for (auto [N, M] : {std::pair{3, 3}, std::pair{8, 4}, std::pair{64, 32}}) expect_torus(torus_surface(N, M), N, M, 1.0, 0.4);
  for (auto [N, M] : {std::pair{3, 4}, std::pair{8, 4}, std::pair{64, 32}})
    expect_torus(torus_surface_staggered(N, M), N, M, 1.0, 0.4);
}

// The aligned grid's cells are cyclic trapezoids: ⋆1 vanishes on their
// diagonals. Staggering the rings makes every triangle acute.
TEST(TorusSurface, StaggeredRingsGiveAPositiveStar) {
  for (auto [N, M] : {std::pair{24, 12}, std::pair{48, 24}, std::pair{96, 48}}) {
    const SimplicialComplex aligned = torus_surface(N, M).complex(), staggered = torus_surface_staggered(N, M).complex();
    EXPECT_EQ(Geometry(aligned).star_report(1).zero, N * M) << "one diagonal per cell";
    const Geometry G(staggered);
    const StarReport s = G.star_report(1);
    EXPECT_EQ(s.zero, 0);
    EXPECT_EQ(s.negative, 0);
    EXPECT_GT(s.min_ratio, 0.05 * s.max_ratio) << "no near-zero entry, " << N << " x " << M;
    EXPECT_TRUE(G.well_centered());
  }
  test::expect_input_error([] { torus_surface_staggered(8, 5); }, {"torus_surface_staggered", "even"});
}

TEST(Examples, BadParametersAreRefused) {
  test::expect_input_error([] { regular_plane(0); }, {"regular_plane", "n"});
  test::expect_input_error([] { star_ball(0, 2); }, {"star_ball", "dimension"});
  test::expect_input_error([] { star_ball(2, 0); }, {"star_ball", "shell"});
  test::expect_input_error([] { icosphere(-1); }, {"icosphere"});
  test::expect_input_error([] { torus_surface(2, 5); }, {"torus_surface", "n_major"});
  test::expect_input_error([] { torus_surface(5, 5, 1.0, 1.5); }, {"torus_surface", "r < R"});
  test::expect_input_error([] { torus_surface(5, 5, 1.0, -0.1); }, {"torus_surface"});
}
