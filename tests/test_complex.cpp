// SimplicialComplex: face enumeration, incidence, orientation, boundary,
// connectivity, laziness and bad input.

#include <dec/complex.hpp>
#include <dec/error.hpp>
#include <dec/examples.hpp>
#include <dec/generators.hpp>

#include <Eigen/LU>
#include <gtest/gtest.h>

#include "test_support.hpp"

#include <algorithm>
#include <array>
#include <map>
#include <numeric>

using namespace dec;
using dec::test::exactly_zero;
using dec::test::expect_input_error;

namespace {

long long binom(int n, int k) {
  long long r = 1;
  for (int i = 1; i <= k; ++i) r = r * (n - k + i) / i;
  return r;
}

// Every generator and random complexes in dimensions 1..4.
std::vector<SimplicialComplex> sample_complexes() {
  std::vector<SimplicialComplex> out;
  out.push_back(box(2, CubeSplit::example42).complex());
  out.push_back(box(2, CubeSplit::kuhn).complex());
  out.push_back(solid_torus(3, 1).complex());
  out.push_back(hollow_cube(3, 1, CubeSplit::kuhn).complex());
  for (int d = 1; d <= 4; ++d) out.push_back(kuhn_grid(d, 2).complex());
  std::mt19937 rng(7);
  for (int n = 1; n <= 4; ++n) out.emplace_back(test::random_simplices(n, 10, 40, rng));
  return out;
}

}  // namespace

TEST(SimplicialComplex, SingleSimplexHasBinomialFaceCounts) {
  for (int n = 0; n <= 5; ++n) {
    Eigen::MatrixXi s(1, n + 1);
    for (int i = 0; i <= n; ++i) s(0, i) = n - i;  // reversed input order
    SimplicialComplex K(s);
    for (int k = 0; k <= n; ++k) EXPECT_EQ(K.num_simplices(k), binom(n + 1, k + 1)) << "n=" << n << " k=" << k;
    EXPECT_EQ(K.euler_characteristic(), 1);
    // Reversal of n+1 items has parity floor((n+1)/2).
    EXPECT_EQ(K.input_orientation()[0], ((n + 1) / 2) % 2 ? -1 : 1);
  }
}

TEST(SimplicialComplex, FacesAreSortedUniqueAndLexicographic) {
  for (const auto& K : sample_complexes())
    for (int k = 0; k < K.dimension(); ++k) {
      const IndexMatrixView s = K.simplices(k);
      for (Index r = 0; r < s.rows(); ++r) {
        for (int i = 1; i <= k; ++i) ASSERT_LT(s(r, i - 1), s(r, i));
        if (r > 0)
          ASSERT_TRUE(std::lexicographical_compare(s.row(r - 1).data(), s.row(r - 1).data() + k + 1,
                                                   s.row(r).data(), s.row(r).data() + k + 1));
      }
    }
}

TEST(SimplicialComplex, TopFaceTableListsTheFacesOfEachTopSimplex) {
  for (const auto& K : sample_complexes()) {
    const int n = K.dimension();
    const IndexMatrixView top = K.simplices(n);
    for (int k = 0; k <= n; ++k) {
      const IndexMatrixView table = K.top_simplex_faces(k);
      const IndexMatrixView faces = K.simplices(k);
      ASSERT_EQ(table.cols(), binom(n + 1, k + 1));
      for (Index t = 0; t < top.rows(); t += 3) {
        std::vector<int> pos(k + 1);
        std::iota(pos.begin(), pos.end(), 0);
        for (Index j = 0; j < table.cols(); ++j) {
          for (int i = 0; i <= k; ++i) ASSERT_EQ(faces(table(t, j), i), top(t, pos[i]));
          int i = k;  // next subset in lexicographic order
          while (i >= 0 && pos[i] == n - k + i) --i;
          if (i < 0) break;
          ++pos[i];
          for (int m = i + 1; m <= k; ++m) pos[m] = pos[m - 1] + 1;
        }
      }
    }
  }
}

TEST(SimplicialComplex, BoundaryColumnsFollowTheAlternatingSum) {
  for (const auto& K : sample_complexes())
    for (int k = 1; k <= K.dimension(); ++k) {
      const SparseMatrix& B = K.boundary(k);
      const IndexMatrixView s = K.simplices(k);
      ASSERT_EQ(B.rows(), K.num_simplices(k - 1));
      ASSERT_EQ(B.cols(), K.num_simplices(k));
      for (Index c = 0; c < B.cols(); c += 5) {
        Eigen::VectorXd expected = Eigen::VectorXd::Zero(B.rows());
        for (int i = 0; i <= k; ++i) {
          std::vector<int> facet;
          for (int m = 0; m <= k; ++m)
            if (m != i) facet.push_back(s(c, m));
          const Index f = K.find_simplex(facet);
          ASSERT_GE(f, 0);
          expected[f] = i % 2 ? -1.0 : 1.0;
        }
        ASSERT_EQ((Eigen::VectorXd(B.col(c)) - expected).cwiseAbs().maxCoeff(), 0.0);
      }
    }
}

TEST(SimplicialComplex, CoboundarySquaresToZero) {
  for (const auto& K : sample_complexes())
    for (int k = 0; k + 2 <= K.dimension(); ++k) {
      const SparseMatrix dd = SparseMatrix(K.coboundary(k + 1)) * SparseMatrix(K.coboundary(k));
      EXPECT_TRUE(exactly_zero(dd)) << "k=" << k << " n=" << K.dimension();
      const SparseMatrix bb = K.boundary(k + 1) * K.boundary(k + 2);
      EXPECT_TRUE(exactly_zero(bb));
    }
}

TEST(SimplicialComplex, CoboundaryIsTheTransposeOfBoundary) {
  const SimplicialComplex K = box(2).complex();
  for (int k = 0; k < 3; ++k) {
    const SparseMatrix d(K.coboundary(k));
    const SparseMatrix bt(K.boundary(k + 1).transpose());
    EXPECT_EQ((d - bt).norm(), 0.0);
    EXPECT_EQ(K.coboundary(k).valuePtr(), K.boundary(k + 1).valuePtr()) << "d must share ∂'s storage";
  }
}

TEST(SimplicialComplex, FindSimplexInvertsTheNumbering) {
  for (const auto& K : sample_complexes())
    for (int k = 0; k <= K.dimension(); ++k) {
      const IndexMatrixView s = K.simplices(k);
      for (Index r = 0; r < s.rows(); ++r) {
        std::vector<int> v(s.row(r).data(), s.row(r).data() + k + 1);
        std::reverse(v.begin(), v.end());
        ASSERT_EQ(K.find_simplex(v), r);
      }
    }
  const SimplicialComplex K = box(1).complex();
  EXPECT_EQ(K.find_simplex({0, 7}), -1);  // the other cube diagonal is no edge of ex42
  EXPECT_EQ(K.find_simplex({0, 0}), -1);
  EXPECT_EQ(K.find_simplex({0, 99}), -1);
}

TEST(SimplicialComplex, ConsistentOrientationSurvivesRandomRelabelling) {
  std::mt19937 rng(11);
  for (CubeSplit split : {CubeSplit::example42, CubeSplit::kuhn}) {
    Mesh m = box(3, split);
    // Random vertex renumbering and random vertex order in every simplex.
    std::vector<int> perm(m.vertices.rows());
    std::iota(perm.begin(), perm.end(), 0);
    std::shuffle(perm.begin(), perm.end(), rng);
    PositionMatrix V(m.vertices.rows(), 3);
    for (Index v = 0; v < V.rows(); ++v) V.row(perm[v]) = m.vertices.row(v);
    Eigen::MatrixXi T(m.simplices.rows(), 4);
    for (Index t = 0; t < T.rows(); ++t) {
      std::array<int, 4> s;
      for (int i = 0; i < 4; ++i) s[i] = perm[m.simplices(t, i)];
      std::shuffle(s.begin(), s.end(), rng);
      for (int i = 0; i < 4; ++i) T(t, i) = s[i];
    }
    const SimplicialComplex K(T, V);
    const OrientationReport& o = K.orientation();
    ASSERT_TRUE(o.pseudomanifold);
    ASSERT_TRUE(o.orientable) << o.message;
    // Consistent = the same geometric sign everywhere.
    const IndexMatrixView s = K.simplices(3);
    int positive = 0;
    for (Index t = 0; t < s.rows(); ++t) {
      Eigen::Matrix3d e;
      for (int i = 0; i < 3; ++i) e.row(i) = K.positions().row(s(t, i + 1)) - K.positions().row(s(t, 0));
      positive += o.sign[t] * e.determinant() > 0;
    }
    EXPECT_TRUE(positive == 0 || positive == s.rows()) << positive << " of " << s.rows();
    // ∂ of the oriented sum is supported on the boundary only.
    const Eigen::VectorXd boundary_chain = K.boundary(3) * o.sign.cast<double>();
    const auto& on = K.on_boundary(2);
    for (Index f = 0; f < boundary_chain.size(); ++f)
      ASSERT_EQ(std::abs(boundary_chain[f]), on[f] ? 1.0 : 0.0);
  }
}

TEST(SimplicialComplex, MobiusStripIsANonOrientablePseudomanifold) {
  Eigen::MatrixXi T(5, 3);
  T << 0, 1, 2, 1, 2, 3, 2, 3, 4, 3, 4, 0, 4, 0, 1;
  const SimplicialComplex K(T);
  const OrientationReport& o = K.orientation();
  EXPECT_TRUE(o.pseudomanifold);
  EXPECT_FALSE(o.orientable);
  EXPECT_GE(o.conflict_face, 0);
  EXPECT_NE(o.message.find("not orientable"), std::string::npos);
  EXPECT_EQ(K.euler_characteristic(), 0);
}

TEST(SimplicialComplex, ThreeTrianglesOnAnEdgeAreNoPseudomanifold) {
  Eigen::MatrixXi T(3, 3);
  T << 0, 1, 2, 1, 0, 3, 0, 4, 1;
  const SimplicialComplex K(T);
  const OrientationReport& o = K.orientation();
  EXPECT_FALSE(o.pseudomanifold);
  EXPECT_FALSE(o.orientable);
  EXPECT_EQ(o.non_manifold_faces, 1);
  EXPECT_EQ(o.first_non_manifold_face, K.find_simplex({0, 1}));
  EXPECT_NE(o.message.find("edge"), std::string::npos);
  EXPECT_NE(o.message.find("[0 1]"), std::string::npos) << o.message;
}

TEST(SimplicialComplex, BoundaryOfASquareIsItsFourSides) {
  Eigen::MatrixXi T(2, 3);
  T << 0, 1, 2, 0, 2, 3;  // square 0-1-2-3 with diagonal 0-2
  const SimplicialComplex K(T);
  EXPECT_EQ(K.boundary_simplices(1).size(), 4);
  EXPECT_FALSE(K.on_boundary(1)[K.find_simplex({0, 2})]);
  EXPECT_EQ(K.boundary_simplices(0).size(), 4);
  EXPECT_EQ(K.boundary_simplices(2).size(), 0);
  const auto b = K.boundary_complex();
  ASSERT_TRUE(b.has_value());
  EXPECT_EQ(b->dimension(), 1);
  EXPECT_EQ(b->euler_characteristic(), 0);
  // Induced orientation: the boundary edges form one directed cycle.
  const Eigen::VectorXd cycle = b->boundary(1) * b->input_orientation().cast<double>();
  EXPECT_EQ(cycle.cwiseAbs().maxCoeff(), 0.0);
}

TEST(SimplicialComplex, BoundaryOfTheBoxIsItsSurface) {
  const SimplicialComplex K = box(3).complex();
  for (int k = 0; k < 3; ++k) {
    const IndexMatrixView s = K.simplices(k);
    const auto& on = K.on_boundary(k);
    for (Index r = 0; r < s.rows(); ++r) {
      bool surface = false;  // all vertices on one face of the box
      for (int a = 0; a < 3; ++a)
        for (double side : {0.0, 1.0}) {
          bool all = true;
          for (int i = 0; i <= k; ++i) all = all && K.positions()(s(r, i), a) == side;
          surface = surface || all;
        }
      ASSERT_EQ(on[r], surface) << K.describe(k, r);
    }
  }
  const auto b = K.boundary_complex();
  ASSERT_TRUE(b.has_value());
  EXPECT_EQ(b->euler_characteristic(), 2);
  EXPECT_TRUE(b->orientation().orientable);
  EXPECT_EQ(b->orientation().flipped, 0) << "induced orientation must already be consistent";
  EXPECT_EQ(b->num_top_simplices(), 6 * 2 * 9);
}

TEST(SimplicialComplex, ClosedSurfaceHasNoBoundary) {
  const SimplicialComplex K = *box(2).complex().boundary_complex();
  EXPECT_FALSE(K.boundary_complex().has_value());
  EXPECT_EQ(K.boundary_simplices(0).size(), 0);
}

TEST(SimplicialComplex, ComponentsCountVertexAndFacetConnectivity) {
  Eigen::MatrixXi T(3, 4);
  T << 0, 1, 2, 3,  //
      3, 4, 5, 6,   // shares only vertex 3 with the first
      7, 8, 9, 10;  // disjoint
  const SimplicialComplex K(T);
  EXPECT_EQ(K.vertex_components().count, 2);
  EXPECT_EQ(K.top_components().count, 3);
  EXPECT_EQ(K.vertex_components().label[10], 1);
  const SimplicialComplex H = hollow_cube(3, 1).complex();
  EXPECT_EQ(H.vertex_components().count, 1);
  EXPECT_EQ(H.top_components().count, 1);
  EXPECT_EQ(H.boundary_complex()->vertex_components().count, 2);
}

// An annulus of m quads (two triangles each) between an inner ring of
// vertices 0..m−1 and an outer ring m..2m−1.
Eigen::MatrixXi annulus_triangles(int m) {
  Eigen::MatrixXi T(2 * m, 3);
  for (int k = 0; k < m; ++k) {
    const int i0 = k, i1 = (k + 1) % m, o0 = m + k, o1 = m + (k + 1) % m;
    T.row(2 * k) << i0, o0, o1;
    T.row(2 * k + 1) << i0, o1, i1;
  }
  return T;
}

// The labels of boundary_components(): one per (n−1)-simplex, −1 exactly
// on the interior ones, numbered by first appearance in simplex order.
void expect_boundary_labelling(const SimplicialComplex& K) {
  const Components& c = K.boundary_components();
  if (K.dimension() == 0) {
    EXPECT_EQ(c.count, 0);
    return;
  }
  const auto& on = K.on_boundary(K.dimension() - 1);
  ASSERT_EQ(c.label.size(), K.num_simplices(K.dimension() - 1));
  int next = 0;
  for (Index f = 0; f < c.label.size(); ++f) {
    ASSERT_EQ(c.label[f] >= 0, on[f]) << K.describe(K.dimension() - 1, f);
    if (c.label[f] < 0) continue;
    ASSERT_LE(c.label[f], next) << "numbered by first appearance";
    if (c.label[f] == next) ++next;
  }
  EXPECT_EQ(next, c.count);
}

TEST(BoundaryComponents, AnnulusHasTwoLoopsDiskOneClosedSurfaceNone) {
  const SimplicialComplex A(annulus_triangles(6));
  const Components& loops = A.boundary_components();
  EXPECT_EQ(loops.count, 2);
  expect_boundary_labelling(A);
  // Each loop is one ring: its 6 edges, all inner or all outer.
  for (int ring = 0; ring < 2; ++ring) {
    const int first = ring == 0 ? 0 : 6;
    const int label = loops.label[A.find_simplex({first, first + 1})];
    for (int k = 0; k < 6; ++k) EXPECT_EQ(loops.label[A.find_simplex({first + k, first + (k + 1) % 6})], label);
  }
  EXPECT_EQ(loops.label[A.find_simplex({0, 1})], 0) << "the inner ring holds edge 0";
  EXPECT_EQ(A.boundary_components().count, A.boundary_complex()->vertex_components().count);

  const SimplicialComplex disk = regular_plane(4).complex();
  EXPECT_EQ(disk.boundary_components().count, 1);
  expect_boundary_labelling(disk);

  const SimplicialComplex sphere = icosphere(1).complex();
  EXPECT_EQ(sphere.boundary_components().count, 0);
  EXPECT_EQ(sphere.boundary_components().label.size(), sphere.num_simplices(1));
  EXPECT_EQ(sphere.boundary_components().label.maxCoeff(), -1);
}

TEST(BoundaryComponents, LoopsTouchingAtAPinchVertexAreOne) {
  // A bow-tie: two triangles sharing only vertex 2. Its two boundary loops
  // (triangles' outlines) share that vertex, the (n−2)-simplex they are
  // joined through: one component, of all 6 edges.
  Eigen::MatrixXi bow(2, 3);
  bow << 0, 1, 2, 2, 3, 4;
  const SimplicialComplex B(bow);
  EXPECT_EQ(B.boundary_components().count, 1);
  expect_boundary_labelling(B);
  // A square annulus (3 × 3 grid squares minus the middle one) has two
  // loops; take away a corner square as well and the hole's loop touches
  // the outer one at grid point (1, 1), a pinch vertex: one component.
  const auto grid = [](const std::vector<std::pair<int, int>>& removed) {
    std::vector<std::vector<int>> T;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) {
        if (std::find(removed.begin(), removed.end(), std::make_pair(i, j)) != removed.end()) continue;
        const int p = 4 * i + j;  // grid point (i, j) is vertex 4i + j
        T.push_back({p, p + 4, p + 5});
        T.push_back({p, p + 5, p + 1});
      }
    return SimplicialComplex::from_simplex_list(T);
  };
  EXPECT_EQ(grid({{1, 1}}).boundary_components().count, 2);
  const SimplicialComplex P = grid({{1, 1}, {0, 0}});
  EXPECT_EQ(P.orientation().non_manifold_vertices, 1);
  EXPECT_EQ(P.input_vertex()[P.orientation().first_non_manifold_vertex], 5);  // grid point (1, 1)
  EXPECT_EQ(P.boundary_components().count, 1);
  EXPECT_EQ(P.boundary_simplices(1).size(), 16);
  expect_boundary_labelling(P);
}

TEST(BoundaryComponents, VolumesHaveBoundarySurfaces) {
  const SimplicialComplex ball = box(2).complex();
  EXPECT_EQ(ball.boundary_components().count, 1);
  expect_boundary_labelling(ball);
  const SimplicialComplex hollow = hollow_cube(3, 1).complex();
  EXPECT_EQ(hollow.boundary_components().count, 2);
  expect_boundary_labelling(hollow);
  // Component 0 holds the first boundary triangle; the outer surface has
  // 6·2·9 triangles, the inner 6·2.
  std::vector<Index> size(2, 0);
  for (Index f = 0; f < hollow.boundary_components().label.size(); ++f)
    if (hollow.boundary_components().label[f] >= 0) ++size[hollow.boundary_components().label[f]];
  std::sort(size.begin(), size.end());
  EXPECT_EQ(size, (std::vector<Index>{12, 108}));
  // Two tetrahedra touching at vertex 3 only: their boundary spheres share
  // no edge, so they stay two (the boundary complex's vertex-connected
  // count joins them through the vertex).
  Eigen::MatrixXi cones(2, 4);
  cones << 0, 1, 2, 3, 3, 4, 5, 6;
  const SimplicialComplex C(cones);
  EXPECT_EQ(C.boundary_components().count, 2);
  EXPECT_EQ(C.boundary_complex()->vertex_components().count, 1);
}

TEST(BoundaryComponents, CurvesHaveAComponentPerEndAndEveryComplexIsLabelled) {
  const SimplicialComplex path = kuhn_grid(1, 3).complex();
  EXPECT_EQ(path.boundary_components().count, 2);
  for (const SimplicialComplex& K : sample_complexes()) expect_boundary_labelling(K);
  // Cached, topology only.
  const SimplicialComplex K = box(2).complex();
  const Components& first = K.boundary_components();
  EXPECT_EQ(&first, &K.boundary_components());
  const auto computed = K.computed_quantities();
  EXPECT_NE(std::find(computed.begin(), computed.end(), "boundary_components"), computed.end());
}

TEST(SimplicialComplex, SkeletonKeepsTheLowerFaces) {
  const SimplicialComplex K = box(2).complex();
  const SimplicialComplex E = K.skeleton(1);
  EXPECT_EQ(E.dimension(), 1);
  EXPECT_EQ(E.num_simplices(1), K.num_simplices(1));
  EXPECT_EQ(E.num_vertices(), K.num_vertices());
  EXPECT_EQ(E.euler_characteristic(), K.num_simplices(0) - K.num_simplices(1));
  EXPECT_EQ(SparseMatrix(E.boundary(1) - K.boundary(1)).norm(), 0.0);
}

TEST(SimplicialComplex, UnusedVerticesAreLeftOutAndMappedBack) {
  PositionMatrix V(6, 2);
  V << 9, 9, 0, 0, 1, 0, 8, 8, 0, 1, 7, 7;
  Eigen::MatrixXi T(1, 3);
  T << 4, 1, 2;
  const SimplicialComplex K(T, V);
  EXPECT_EQ(K.num_vertices(), 3);
  EXPECT_EQ(K.num_unused_input_vertices(), 3);
  EXPECT_EQ(K.input_vertex(), (Eigen::VectorXi(3) << 1, 2, 4).finished());
  EXPECT_EQ(K.vertex_of_input(), (Eigen::VectorXi(6) << -1, 0, 1, -1, 2, -1).finished());
  for (Index v = 0; v < 3; ++v) EXPECT_EQ(K.positions().row(v), V.row(K.input_vertex()[v]));
}

TEST(SimplicialComplex, FacesAreBuiltOnlyOnRequest) {
  const SimplicialComplex K = box(2).complex();
  EXPECT_TRUE(K.computed_quantities().empty());
  K.boundary(1);
  const auto names = K.computed_quantities();
  EXPECT_EQ(names, (std::vector<std::string>{"simplices(1)", "boundary(1)"}));  // vertices need no table
  const SimplicialComplex copy = K;  // shares what is built
  EXPECT_EQ(copy.computed_quantities(), names);
  EXPECT_EQ(copy.boundary(1).valuePtr(), K.boundary(1).valuePtr());
}

TEST(SimplicialComplex, CombinatorialComplexNeedsNoPositions) {
  std::mt19937 rng(3);
  const SimplicialComplex K(test::random_simplices(3, 12, 30, rng));
  EXPECT_FALSE(K.has_positions());
  EXPECT_EQ(K.ambient_dimension(), 0);
  EXPECT_GT(K.num_simplices(1), 0);
}

// --- bad input ---------------------------------------------------------------

TEST(SimplicialComplexInput, IndexOutOfRangeNamesTheSimplex) {
  PositionMatrix V = PositionMatrix::Zero(3, 2);
  Eigen::MatrixXi T(2, 3);
  T << 0, 1, 2, 0, 1, 3;
  expect_input_error([&] { SimplicialComplex K(T, V); }, {"simplex 1", "vertex index 3", "out of range 0..2"});
  T(1, 2) = -1;
  expect_input_error([&] { SimplicialComplex K(T, V); }, {"simplex 1", "vertex index -1"});
}

TEST(SimplicialComplexInput, RepeatedVertexNamesTheSimplex) {
  Eigen::MatrixXi T(2, 4);
  T << 0, 1, 2, 3, 4, 5, 4, 6;
  BuildOptions o;
  o.source = "m.mesh";
  o.element_name = "Tetrahedra";
  o.element_base = o.vertex_base = 1;
  expect_input_error([&] { SimplicialComplex K(T, -1, o); }, {"m.mesh: Tetrahedra 2", "vertex 5 appears twice"});
}

TEST(SimplicialComplexInput, DuplicateSimplicesNameBoth) {
  Eigen::MatrixXi T(3, 3);
  T << 0, 1, 2, 1, 2, 3, 2, 0, 1;  // the third is the first, reordered
  try {
    SimplicialComplex K(T);
    ADD_FAILURE();
  } catch (const InputError& e) {
    const std::string w = e.what();
    EXPECT_TRUE(w.find("simplex 2: duplicate of simplex 0") != std::string::npos) << w;
  }
}

TEST(SimplicialComplexInput, MixedDimensionsAreRefused) {
  expect_input_error([] { SimplicialComplex::from_simplex_list({{0, 1, 2}, {1, 2}, {2, 3, 4}}); },
                     {"simplex 1", "has 2 vertices", "mixed dimensions"});
}

TEST(SimplicialComplexInput, NonFiniteCoordinatesNameTheVertex) {
  PositionMatrix V = PositionMatrix::Zero(4, 3);
  Eigen::MatrixXi T(1, 4);
  T << 0, 1, 2, 3;
  V(2, 1) = std::numeric_limits<double>::quiet_NaN();
  expect_input_error([&] { SimplicialComplex K(T, V); }, {"vertex 2", "coordinate 1", "NaN"});
  V(2, 1) = 0;
  V(3, 0) = -std::numeric_limits<double>::infinity();
  expect_input_error([&] { SimplicialComplex K(T, V); }, {"vertex 3", "infinite"});
}

TEST(SimplicialComplexInput, EmptyMeshIsRefused) {
  expect_input_error([] { SimplicialComplex K(Eigen::MatrixXi(0, 4)); }, {"empty mesh"});
  expect_input_error([] { SimplicialComplex::from_simplex_list({}); }, {"empty mesh"});
}

TEST(SimplicialComplexInput, DegreeOutOfRangeIsRefused) {
  const SimplicialComplex K = kuhn_grid(2, 1).complex();
  expect_input_error([&] { K.boundary(0); }, {"boundary(0)", "1..2"});
  expect_input_error([&] { K.coboundary(2); }, {"coboundary(2)"});
  expect_input_error([&] { K.simplices(3); }, {"simplices(3)"});
}

TEST(SimplicialComplexInput, HugeVertexIndexIsRefusedWithoutOverflow) {
  Eigen::MatrixXi T(1, 2);
  T << 0, std::numeric_limits<int>::max();
  expect_input_error([&] { SimplicialComplex K(T); }, {"vertex index 2147483647", "too large"});
}

TEST(SimplicialComplex, PointCloudNumbersItsPointsAsVertices) {
  // n = 0: the 0-simplices are the vertices, in vertex order; the top
  // table maps each input row to its vertex.
  Eigen::MatrixXi S(3, 1);
  S << 2, 0, 1;
  const SimplicialComplex K(S);
  EXPECT_EQ(K.simplices(0)(0, 0), 0);
  EXPECT_EQ(K.simplices(0)(2, 0), 2);
  EXPECT_EQ(K.find_simplex({2}), 2);
  EXPECT_EQ(K.top_simplex_faces(0)(0, 0), 2);
}

TEST(SimplicialComplex, CopyOfAMovedFromComplexDoesNotCrash) {
  SimplicialComplex K = box(1).complex();
  SimplicialComplex L(std::move(K));
  const SimplicialComplex M(K);  // NOLINT: moved-from on purpose
  EXPECT_EQ(L.num_top_simplices(), 6);
}

TEST(SimplicialComplex, HighDimensionalSimplexBuildsQuickly) {
  // Local face tables rank subsets combinatorially (no quadratic search).
  Eigen::MatrixXi s(1, 17);
  for (int i = 0; i < 17; ++i) s(0, i) = i;
  const SimplicialComplex K(s);
  EXPECT_EQ(K.num_simplices(8), 24310);  // C(17, 9)
  Eigen::MatrixXi t(1, 22);
  for (int i = 0; i < 22; ++i) t(0, i) = i;
  expect_input_error([&] { SimplicialComplex L(t); }, {"dimension 21", "at most 20"});
}

// --- non-manifold vertices ----------------------------------------------------------

TEST(NonManifoldVertices, BowTiesAndTouchingConesAreFound) {
  // Two triangles sharing only vertex 2 (a bow-tie), plus a manifold fan.
  Eigen::MatrixXi bow(2, 3);
  bow << 0, 1, 2, 2, 3, 4;
  const SimplicialComplex B(bow);
  EXPECT_TRUE(B.orientation().pseudomanifold);
  EXPECT_EQ(B.orientation().non_manifold_vertices, 1);
  EXPECT_EQ(B.orientation().first_non_manifold_vertex, 2);
  EXPECT_NE(B.orientation().message.find("non-manifold vertices"), std::string::npos) << B.orientation().message;
  // Two tetrahedra touching at vertex 3 only; then a third joining them
  // through faces makes the star connected again.
  Eigen::MatrixXi cones(2, 4);
  cones << 0, 1, 2, 3, 3, 4, 5, 6;
  EXPECT_EQ(SimplicialComplex(cones).orientation().non_manifold_vertices, 1);
  Eigen::MatrixXi joined(4, 4);
  joined << 0, 1, 2, 3, 3, 4, 5, 6, 1, 2, 3, 4, 2, 3, 4, 5;
  EXPECT_EQ(SimplicialComplex(joined).orientation().non_manifold_vertices, 0);
}

TEST(NonManifoldVertices, ManifoldsHaveNone) {
  EXPECT_EQ(dec::icosphere(2).complex().orientation().non_manifold_vertices, 0);
  EXPECT_EQ(dec::box(3).complex().orientation().non_manifold_vertices, 0);
  EXPECT_EQ(dec::regular_plane(4).complex().orientation().non_manifold_vertices, 0);
  // Two squares (four triangles each) touching at one corner vertex.
  Eigen::MatrixXi two(4, 3);
  two << 0, 1, 2, 0, 2, 3, 2, 4, 5, 2, 5, 6;
  EXPECT_EQ(SimplicialComplex(two).orientation().non_manifold_vertices, 1);
}

// --- face tables against a brute-force enumeration -------------------------------

namespace {

// The k-faces of the top simplices by brute force: a sorted set of sorted
// vertex tuples, and each top simplex's local faces (lexicographic
// subsets of its sorted vertices) looked up in it.
void expect_faces_match_brute_force(const SimplicialComplex& K) {
  const int n = K.dimension();
  const IndexMatrixView top = K.simplices(n);
  for (int k = 1; k < n; ++k) {
    std::vector<std::vector<int>> subsets;  // local positions
    std::vector<int> pos(k + 1);
    std::iota(pos.begin(), pos.end(), 0);
    while (true) {
      subsets.push_back(pos);
      int i = k;
      while (i >= 0 && pos[i] == n - k + i) --i;
      if (i < 0) break;
      ++pos[i];
      for (int j = i + 1; j <= k; ++j) pos[j] = pos[j - 1] + 1;
    }
    std::map<std::vector<int>, Index> all;  // face → id, lexicographic
    for (Index t = 0; t < top.rows(); ++t)
      for (const auto& p : subsets) {
        std::vector<int> face;
        for (int i : p) face.push_back(top(t, i));
        all.emplace(face, 0);
      }
    const IndexMatrixView faces = K.simplices(k);
    ASSERT_EQ(faces.rows(), static_cast<Index>(all.size())) << "k=" << k;
    Index r = 0;
    for (auto& [face, id] : all) {
      for (int i = 0; i <= k; ++i) ASSERT_EQ(faces(r, i), face[i]) << "k=" << k << " face " << r;
      id = r++;
    }
    const IndexMatrixView table = K.top_simplex_faces(k);
    for (Index t = 0; t < top.rows(); ++t)
      for (std::size_t j = 0; j < subsets.size(); ++j) {
        std::vector<int> face;
        for (int i : subsets[j]) face.push_back(top(t, i));
        ASSERT_EQ(table(t, static_cast<Index>(j)), all.at(face)) << "k=" << k << " top " << t << " local " << j;
      }
  }
}

// The components a boundary condition cannot reach: none on a disk, the
// closed one of a disk beside a sphere, all of two spheres.
TEST(SimplicialComplex, ClosedComponentsAreTheOnesWithoutABoundaryVertex) {
  const SimplicialComplex disk = kuhn_grid(2, 2).complex();
  EXPECT_TRUE(disk.closed_components().empty());
  const SimplicialComplex sphere = icosphere(0).complex();
  EXPECT_EQ(sphere.closed_components(), std::vector<Index>{0});
  // A disk (component 0: its vertices come first) and a sphere beside it.
  const Mesh a = kuhn_grid(2, 2), b = icosphere(0);
  Mesh both;
  both.vertices = PositionMatrix::Zero(a.vertices.rows() + b.vertices.rows(), 3);
  both.vertices.topLeftCorner(a.vertices.rows(), 2) = a.vertices;
  both.vertices.bottomRows(b.vertices.rows()) = b.vertices.rowwise() + Eigen::RowVector3d(5, 0, 0);
  both.simplices.resize(a.simplices.rows() + b.simplices.rows(), 3);
  both.simplices.topRows(a.simplices.rows()) = a.simplices;
  both.simplices.bottomRows(b.simplices.rows()) = b.simplices.array() + static_cast<int>(a.vertices.rows());
  const SimplicialComplex K = both.complex();
  ASSERT_EQ(K.vertex_components().count, 2);
  EXPECT_EQ(K.closed_components(), std::vector<Index>{1});
}

}  // namespace

TEST(SimplicialComplex, FaceTablesMatchABruteForceEnumeration) {
  // Small vertex counts (32-bit keys for edges and triangles), and a
  // 5-dimensional complex on more than 2^16 vertices: 32-bit keys for
  // edges, 64-bit keys for triangles and tetrahedra, and 4-faces whose
  // keys (4 × 17 bits) do not fit in a word (the general enumeration).
  std::mt19937 rng(21);
  for (int n = 2; n <= 5; ++n) expect_faces_match_brute_force(SimplicialComplex(test::random_simplices(n, 12, 60, rng)));
  expect_faces_match_brute_force(box(3, CubeSplit::kuhn).complex());
  // 11000 disjoint 5-simplices (66000 vertices) and 600 sharing faces on
  // 30 vertices.
  const Eigen::MatrixXi shared = test::random_simplices(5, 30, 600, rng);
  Eigen::MatrixXi big(11600, 6);
  big.topRows(600) = shared;
  for (Index t = 600; t < big.rows(); ++t)
    for (int i = 0; i < 6; ++i) big(t, i) = 30 + 6 * static_cast<int>(t - 600) + (5 - i);
  const SimplicialComplex K(big);
  ASSERT_GT(K.num_vertices(), 1 << 16);
  expect_faces_match_brute_force(K);
}

TEST(SimplicialComplexInput, DuplicatesAreFoundWhateverTheKeyWidth) {
  // 800 disjoint n-simplices and, last, the first one again in another
  // vertex order. Their ids after the first pack into 32 bits (n = 2,
  // 2 × 12 bits) or 64 bits (n = 3), found by sorted keys, or do not
  // (n = 5, 5 × 13 bits), found in the lexicographic order of all rows.
  for (const int n : {2, 3, 5}) {
    Eigen::MatrixXi T(801, n + 1);
    for (Index t = 0; t < 800; ++t)
      for (int i = 0; i <= n; ++i) T(t, i) = static_cast<int>(6 * t) + i;
    for (int i = 0; i <= n; ++i) T(800, i) = n - i;
    expect_input_error([&] { SimplicialComplex K(T); }, {"simplex 800: duplicate of simplex 0"});
    T(800, 0) = 4800;  // a new vertex: no duplicate left
    EXPECT_NO_THROW(SimplicialComplex K(T)) << n;
  }
}

namespace {

// Everything the threads write: face and top-face tables, ∂_k (exactly).
void expect_same_tables(const SimplicialComplex& a, const SimplicialComplex& b, const std::string& what) {
  ASSERT_EQ(a.dimension(), b.dimension()) << what;
  EXPECT_TRUE((a.input_orientation().array() == b.input_orientation().array()).all()) << what;
  for (int k = 0; k <= a.dimension(); ++k) {
    ASSERT_EQ(a.num_simplices(k), b.num_simplices(k)) << what << ", k = " << k;
    EXPECT_TRUE(a.simplices(k) == b.simplices(k)) << what << ", simplices(" << k << ")";
    EXPECT_TRUE(a.top_simplex_faces(k) == b.top_simplex_faces(k)) << what << ", top_simplex_faces(" << k << ")";
    if (k == 0) continue;
    const SparseMatrix &A = a.boundary(k), &B = b.boundary(k);
    ASSERT_EQ(A.nonZeros(), B.nonZeros()) << what << ", boundary(" << k << ")";
    EXPECT_TRUE(std::equal(A.outerIndexPtr(), A.outerIndexPtr() + A.outerSize() + 1, B.outerIndexPtr()) &&
                std::equal(A.innerIndexPtr(), A.innerIndexPtr() + A.nonZeros(), B.innerIndexPtr()) &&
                std::equal(A.valuePtr(), A.valuePtr() + A.nonZeros(), B.valuePtr()))
        << what << ", boundary(" << k << ")";
  }
}

SimplicialComplex with_threads(const Eigen::MatrixXi& rows, int threads) {
  BuildOptions options;
  options.threads = threads;
  return SimplicialComplex(rows, -1, options);
}

}  // namespace

TEST(SimplicialComplex, TablesAreTheSameForAnyThreadCount) {
  // 162,000 tetrahedra: every per-simplex loop runs on up to 3 threads
  // (50,000 items a thread at least). The box in its generator's order,
  // then shuffled: rows in random order, each row's vertices permuted,
  // the vertices renumbered at random, and unused vertex rows among them.
  const Eigen::MatrixXi ordered = box(30).simplices.cast<int>();
  std::mt19937 rng(5);
  const int V = ordered.maxCoeff() + 1;
  std::vector<int> rename(static_cast<std::size_t>(V) + V / 10);
  std::iota(rename.begin(), rename.end(), 0);
  std::shuffle(rename.begin(), rename.end(), rng);
  std::vector<Index> order(static_cast<std::size_t>(ordered.rows()));
  std::iota(order.begin(), order.end(), 0);
  std::shuffle(order.begin(), order.end(), rng);
  Eigen::MatrixXi shuffled_rows(ordered.rows(), 4);
  for (Index t = 0; t < ordered.rows(); ++t) {
    std::array<int, 4> row;
    for (int i = 0; i < 4; ++i) row[i] = rename[static_cast<std::size_t>(ordered(order[t], i))];
    std::shuffle(row.begin(), row.end(), rng);
    for (int i = 0; i < 4; ++i) shuffled_rows(t, i) = row[i];
  }
  const Eigen::MatrixXi& shuffled = shuffled_rows;
  for (const Eigen::MatrixXi* rows : {&ordered, &shuffled}) {
    const std::string what = rows == &ordered ? "ordered box" : "shuffled box";
    const SimplicialComplex one = with_threads(*rows, 1);
    ASSERT_GT(one.num_simplices(1), 150000);
    for (const int threads : {2, 3, 0}) expect_same_tables(one, with_threads(*rows, threads), what);
  }
}

TEST(SimplicialComplexInput, ThreadsNameTheFirstBadSimplex) {
  // Bad rows in different threads' ranges: the message names the first,
  // as one thread does.
  const Eigen::MatrixXi rows = box(30).simplices.cast<int>();
  for (const int threads : {1, 2, 3}) {
    Eigen::MatrixXi bad = rows;
    bad(150000, 2) = -1;
    bad(70000, 1) = bad(70000, 3);
    expect_input_error([&] { with_threads(bad, threads); }, {"simplex 70000: vertex", "appears twice"});
    bad.row(120000) = rows.row(7).reverse();
    bad(70000, 1) = rows(70000, 1);
    expect_input_error([&] { with_threads(bad, threads); }, {"simplex 150000: vertex index -1 out of range"});
    bad(150000, 2) = rows(150000, 2);
    expect_input_error([&] { with_threads(bad, threads); }, {"simplex 120000: duplicate of simplex 7"});
  }
}
