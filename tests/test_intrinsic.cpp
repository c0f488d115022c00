// The intrinsic Delaunay triangulation (intrinsic.hpp): Delaunay after the
// flips on every sample and real surface, the metric unchanged, and the
// cochain transfer exact on common chains and commuting with d.

#include <dec/cochain.hpp>
#include <dec/examples.hpp>
#include <dec/inner_product.hpp>
#include <dec/intrinsic.hpp>
#include <dec/io/mesh_io.hpp>
#include <dec/whitney.hpp>

#include "test_support.hpp"

#include <Eigen/SparseCholesky>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <optional>
#include <random>
#include <string>
#include <vector>

namespace dec {
namespace {

// The surfaces users bring: the sample surfaces in meshes/ and the real
// scans and models in DEC_REAL_MESHES (when that folder exists here).
std::vector<std::string> surface_files() {
  std::vector<std::string> files = {std::string(DEC_SOURCE_DIR) + "/meshes/sphere.obj",
                                    std::string(DEC_SOURCE_DIR) + "/meshes/torus.ply",
                                    std::string(DEC_SOURCE_DIR) + "/meshes/disk.off"};
  const std::filesystem::path real(DEC_REAL_MESHES);
  if (std::filesystem::is_directory(real))
    for (const auto& entry : std::filesystem::directory_iterator(real))
      if (entry.path().extension() == ".obj") files.push_back(entry.path().string());
  std::sort(files.begin() + 3, files.end());
  return files;
}

// A planar quad abcd (a, b on the x-axis, c above, d below) whose diagonal
// ab is not Delaunay: the angles at c and d are obtuse.
Mesh flat_quad() {
  Mesh mesh;
  mesh.vertices.resize(4, 3);
  mesh.vertices << 0, 0, 0,  //
      4, 0, 0,               //
      1.5, 0.6, 0,           //
      2.5, -0.5, 0;
  mesh.simplices.resize(2, 3);
  mesh.simplices << 0, 1, 2,  //
      1, 0, 3;
  return mesh;
}

// Only flips: no boundary edge split.
IntrinsicDelaunayOptions flips_only() {
  IntrinsicDelaunayOptions options;
  options.max_boundary_splits = 0;
  return options;
}

// The de Rham map of the constant 1-form 2dx − 3dy, and the integrals of
// dx∧dy over the triangles in their sorted orientation: what Whitney forms
// reproduce on a flat mesh.
Eigen::VectorXd constant_form(const SimplicialComplex& C) {
  Eigen::VectorXd values(C.num_simplices(1));
  const auto edges = C.simplices(1);
  for (Index e = 0; e < edges.rows(); ++e) {
    const Eigen::RowVectorXd t = C.positions().row(edges(e, 1)) - C.positions().row(edges(e, 0));
    values[e] = 2 * t[0] - 3 * t[1];
  }
  return values;
}

Eigen::VectorXd signed_areas(const SimplicialComplex& C) {
  Eigen::VectorXd values(C.num_top_simplices());
  const auto tri = C.simplices(2);
  for (Index t = 0; t < tri.rows(); ++t) {
    const Eigen::RowVectorXd u = C.positions().row(tri(t, 1)) - C.positions().row(tri(t, 0));
    const Eigen::RowVectorXd v = C.positions().row(tri(t, 2)) - C.positions().row(tri(t, 0));
    values[t] = 0.5 * (u[0] * v[1] - u[1] * v[0]);
  }
  return values;
}

TEST(IntrinsicDelaunay, FlipsTheNonDelaunayDiagonalOfAFlatQuad) {
  const SimplicialComplex K = flat_quad().complex();
  const IntrinsicTriangulation T(K, flips_only());
  EXPECT_EQ(T.report().input_non_delaunay, 1);
  EXPECT_EQ(T.report().flips, 1);
  const SimplicialComplex& I = T.complex();
  EXPECT_EQ(I.find_simplex({0, 1}), -1);
  const Index cd = I.find_simplex({2, 3});
  ASSERT_GE(cd, 0);
  // In the plane the new edge is the straight segment between c and d.
  EXPECT_NEAR(T.edge_lengths()[cd], (K.positions().row(2) - K.positions().row(3)).norm(), 1e-14 * 4);
  EXPECT_EQ(T.input_edge()[cd], -1);
  EXPECT_GE(T.geometry().hodge_star(1)[cd], 0);
  // The metric is unchanged: the total area is the quad's.
  EXPECT_NEAR(T.geometry().volume(2).sum(), Geometry(K).volume(2).sum(), 1e-14 * 4);
}

TEST(IntrinsicDelaunay, TransferIsExactForAConstantFormOnAFlatQuad) {
  // The de Rham map of the constant 1-form 2dx − 3dy: Whitney forms
  // reproduce constant forms, so the transfer onto the new edge is its
  // exact integral, and the 2-form dx∧dy's integrals are the new areas.
  const SimplicialComplex K = flat_quad().complex();
  const IntrinsicTriangulation T(K, flips_only());
  const Eigen::VectorXd moved = T.transfer(1, constant_form(K));
  const Eigen::VectorXd direct = constant_form(T.complex());
  EXPECT_LT((moved - direct).lpNorm<Eigen::Infinity>(), 1e-14 * 10);

  const Eigen::VectorXd areas = T.transfer(2, signed_areas(K));
  EXPECT_LT((areas - signed_areas(T.complex())).lpNorm<Eigen::Infinity>(), 1e-14 * 10);
}

TEST(IntrinsicDelaunay, SplitsBoundaryEdgesOppositeObtuseAnglesUntilEveryWeightIsPositive) {
  // The flat quad's boundary has obtuse angles opposite some of its edges
  // after the flip: splits make every weight and dual area positive, keep
  // the input vertices first, and the transfer stays exact on constant forms.
  const SimplicialComplex K = flat_quad().complex();
  const IntrinsicTriangulation T(K);
  const IntrinsicDelaunayReport& r = T.report();
  EXPECT_GT(r.boundary_splits, 0);
  EXPECT_EQ(r.negative_boundary_edges, 0);
  const SimplicialComplex& I = T.complex();
  ASSERT_EQ(I.num_vertices(), 4 + r.boundary_splits);
  EXPECT_EQ(I.positions().topRows(4), K.positions());
  EXPECT_GT(T.geometry().hodge_star(1).minCoeff(), 0);
  EXPECT_GT(T.geometry().hodge_star(0).minCoeff(), 0);
  // The split vertices lie on the quad's boundary: the total area is kept.
  EXPECT_NEAR(T.geometry().volume(2).sum(), Geometry(K).volume(2).sum(), 1e-13);
  Eigen::VectorXd x_in = K.positions().col(0), x_moved = T.transfer(0, x_in);
  EXPECT_LT((x_moved - I.positions().col(0)).lpNorm<Eigen::Infinity>(), 1e-14 * 8);  // linear functions are kept
  const Eigen::VectorXd dx = K.coboundary(0) * x_in;
  EXPECT_LT((T.transfer(1, dx) - I.coboundary(0) * I.positions().col(0)).lpNorm<Eigen::Infinity>(), 1e-14 * 8);
  // Lengths: the intrinsic lengths of a flat mesh are its embedded lengths.
  const auto edges = I.simplices(1);
  for (Index e = 0; e < edges.rows(); ++e)
    EXPECT_NEAR(T.edge_lengths()[e], (I.positions().row(edges(e, 0)) - I.positions().row(edges(e, 1))).norm(), 1e-14 * 8);
}

TEST(IntrinsicDelaunay, RefusesAFlipThatWouldNotBeSimplicial) {
  // The boundary of a flattened tetrahedron: every pair of vertices is
  // already an edge, so no flip is simplicial, while the edges opposite the
  // flattened apex's obtuse angles are not Delaunay.
  Mesh mesh;
  mesh.vertices.resize(4, 3);
  mesh.vertices << 0, 0, 0, 1, 0, 0, 0.5, 0.9, 0, 0.5, 0.3, 0.02;
  mesh.simplices.resize(4, 3);
  mesh.simplices << 0, 2, 1, 0, 1, 3, 1, 2, 3, 2, 0, 3;
  const IntrinsicTriangulation T(mesh.complex());
  EXPECT_EQ(T.report().flips, 0);
  EXPECT_GT(T.report().input_non_delaunay, 0);
  EXPECT_EQ(T.report().refused_flips, T.report().input_non_delaunay);
  ASSERT_GE(T.report().refused_edge, 0);
  EXPECT_LT(T.geometry().hodge_star(1)[T.report().refused_edge], 0);
}

TEST(IntrinsicDelaunay, RejectsWhatIsNotATriangleSurface) {
  Eigen::MatrixXi tetrahedron(1, 4);
  tetrahedron << 0, 1, 2, 3;
  test::expect_input_error([&] { IntrinsicTriangulation T{SimplicialComplex(tetrahedron)}; }, {"triangle surface"});
  const SimplicialComplex K = flat_quad().complex();
  Eigen::VectorXd lengths = Eigen::VectorXd::Ones(K.num_simplices(1));
  lengths[2] = 0;
  test::expect_input_error([&] { IntrinsicTriangulation T(K, lengths); }, {"edge 2", "length 0"});
}

// Every surface: after the flips, interior cotan weights are nonnegative
// except on refused edges, interior vertices have positive dual areas, the
// total area is unchanged, and the transfer keeps common chains and d.
TEST(IntrinsicDelaunay, BackToTheInputIsExactForConstantFormsAndKeepsCommonValues) {
  // With flips and boundary splits on the flat quad: the round trip of the
  // de Rham map of a constant 1-form (which Whitney forms reproduce) and of
  // dx∧dy is exact, vertex values come back as they were, and d commutes.
  const SimplicialComplex K = flat_quad().complex();
  const IntrinsicTriangulation T(K);
  ASSERT_GT(T.report().flips, 0);
  ASSERT_GT(T.report().boundary_splits, 0);
  const SimplicialComplex& I = T.complex();
  EXPECT_LT((T.to_input(1, constant_form(I)) - constant_form(K)).lpNorm<Eigen::Infinity>(), 1e-13);
  EXPECT_LT((T.to_input(2, signed_areas(I)) - signed_areas(K)).lpNorm<Eigen::Infinity>(), 1e-13);
  std::mt19937 rng(3);
  std::normal_distribution<double> normal;
  Eigen::VectorXd f(I.num_vertices()), beta(I.num_simplices(1));
  for (Index v = 0; v < f.size(); ++v) f[v] = normal(rng);
  for (Index e = 0; e < beta.size(); ++e) beta[e] = normal(rng);
  EXPECT_EQ(T.to_input(0, f), f.head(K.num_vertices()));
  EXPECT_LT((T.to_input(1, I.coboundary(0) * f) - K.coboundary(0) * T.to_input(0, f)).lpNorm<Eigen::Infinity>(),
            1e-13);
  EXPECT_LT((T.to_input(2, I.coboundary(1) * beta) - K.coboundary(1) * T.to_input(1, beta)).lpNorm<Eigen::Infinity>(),
            1e-13);
  dec::test::expect_input_error([&] { T.to_input(1, Eigen::VectorXd::Zero(3)); }, {"to_input", "values"});
  dec::test::expect_input_error([&] { T.to_input(3, f); }, {"to_input", "degree 3"});
}

TEST(IntrinsicDelaunay, EverySurfaceBecomesDelaunayWithItsMetricAndCochainsKept) {
  std::mt19937 rng(7);
  std::normal_distribution<double> normal;
  for (const std::string& file : surface_files()) {
    SCOPED_TRACE(file);
    const Mesh mesh = io::read_mesh(file);
    const SimplicialComplex K = mesh.complex();
    const IntrinsicTriangulation T(K);
    const IntrinsicDelaunayReport& r = T.report();
    const SimplicialComplex& I = T.complex();
    // Splits add a vertex, two edges and a triangle each; the input's
    // vertices come first, where they were.
    ASSERT_EQ(I.num_vertices(), K.num_vertices() + r.boundary_splits);
    ASSERT_EQ(I.num_simplices(1), K.num_simplices(1) + 2 * r.boundary_splits);
    ASSERT_EQ(I.num_top_simplices(), K.num_top_simplices() + r.boundary_splits);
    EXPECT_EQ(I.positions().topRows(K.num_vertices()), K.positions());
    const Geometry& G = T.geometry();

    // Interior weights: at most the refused edges negative; the scale of a
    // cotan weight is 1, so round-off is ~1e-12.
    const Eigen::VectorXd& star1 = G.hodge_star(1);
    const auto& boundary_edge = I.on_boundary(1);
    const Eigen::VectorXi& cofaces = I.coface_count(1);
    Index negative_interior = 0, negative_boundary = 0;
    for (Index e = 0; e < star1.size(); ++e) {
      if (star1[e] >= -1e-10) continue;
      if (boundary_edge[e] || cofaces[e] > 2)
        ++negative_boundary;
      else
        ++negative_interior;
    }
    EXPECT_LE(negative_interior, r.refused_flips);
    EXPECT_LE(negative_boundary, r.negative_boundary_edges + r.non_manifold_edges);
    // Every vertex, interior or on the boundary, has a positive dual area
    // (a boundary vertex once no boundary edge is opposite an obtuse angle).
    const Eigen::VectorXd& star0 = G.hodge_star(0);
    Index nonpositive_vertices = 0;
    for (Index v = 0; v < star0.size(); ++v) nonpositive_vertices += !(star0[v] > 0);
    if (r.negative_boundary_edges == 0 && r.refused_flips == 0) {
      EXPECT_EQ(nonpositive_vertices, 0);
      // Then no entry of either star is negative (zeros remain where four
      // vertices are cocircular, e.g. the diagonals of a torus grid's
      // isosceles trapezoids: flipping cannot change a zero weight) and ⋆0
      // is an inner product.
      EXPECT_EQ(G.star_report(0).negative, 0);
      EXPECT_EQ(G.star_report(1).negative, 0);
      EXPECT_EQ(nonpositive_star_entries(G, 0).count, 0);
    }
    const Geometry input(K);
    const double area = input.volume(2).sum();
    EXPECT_NEAR(G.volume(2).sum(), area, 1e-12 * area);

    // A random 1-cochain keeps its value on every edge common to both
    // complexes: the pairing with any chain of common edges is preserved.
    Eigen::VectorXd alpha(K.num_simplices(1));
    for (Index e = 0; e < alpha.size(); ++e) alpha[e] = normal(rng);
    const Eigen::VectorXd moved = T.transfer(1, alpha);
    Index common = 0, mismatched = 0;
    const auto edges = I.simplices(1);
    for (Index e = 0; e < I.num_simplices(1); ++e) {
      const bool input_vertices = edges(e, 1) < K.num_vertices();
      const Index input_edge = input_vertices ? K.find_simplex({edges(e, 0), edges(e, 1)}) : -1;
      EXPECT_EQ(T.input_edge()[e], input_edge);
      if (input_edge < 0) continue;
      ++common;
      mismatched += moved[e] != alpha[input_edge];
    }
    EXPECT_EQ(mismatched, 0);
    EXPECT_GT(common, 0);

    // d commutes with the transfer: T(d0 f) = d0 T(f), T(d1 α) = d1 T(α);
    // T keeps the values of the input's vertices.
    Eigen::VectorXd f(K.num_vertices());
    for (Index v = 0; v < f.size(); ++v) f[v] = normal(rng);
    const Eigen::VectorXd f_moved = T.transfer(0, f);
    EXPECT_EQ(f_moved.head(f.size()), f);
    const Eigen::VectorXd df = K.coboundary(0) * f;
    EXPECT_LT((T.transfer(1, df) - I.coboundary(0) * f_moved).lpNorm<Eigen::Infinity>(),
              1e-12 * df.lpNorm<Eigen::Infinity>() * 8);
    const Eigen::VectorXd dalpha = K.coboundary(1) * alpha;
    const Eigen::VectorXd d_moved = I.coboundary(1) * moved;
    EXPECT_LT((T.transfer(2, dalpha) - d_moved).lpNorm<Eigen::Infinity>(), 1e-12 * dalpha.lpNorm<Eigen::Infinity>() * 8);
    // Back to the input: values on common edges are kept, and d commutes.
    Eigen::VectorXd beta(I.num_simplices(1));
    for (Index e = 0; e < beta.size(); ++e) beta[e] = normal(rng);
    const Eigen::VectorXd back = T.to_input(1, beta);
    Index kept = 0, changed = 0;
    for (Index e = 0; e < I.num_simplices(1); ++e) {
      const Index input_edge = T.input_edge()[e];
      if (input_edge < 0) continue;
      ++kept;
      changed += back[input_edge] != beta[e];
    }
    EXPECT_EQ(changed, 0) << "of " << kept << " common edges";
    const Eigen::VectorXd dbeta = I.coboundary(1) * beta;
    EXPECT_LT((T.to_input(2, dbeta) - K.coboundary(1) * back).lpNorm<Eigen::Infinity>(),
              1e-12 * dbeta.lpNorm<Eigen::Infinity>() * 8);
    // A 2-cochain's integral over each component (a chain common to both
    // complexes, oriented up to its sign) is kept.
    if (K.orientation().orientable) {
      const Eigen::VectorXd moved2 = T.transfer(2, dalpha);
      const Components parts = K.top_components();
      Eigen::VectorXd total_K = Eigen::VectorXd::Zero(parts.count), total_I = total_K, size = total_K;
      const Components parts_I = I.top_components();
      for (Index t = 0; t < K.num_top_simplices(); ++t) {
        total_K[parts.label[t]] += K.orientation().sign[t] * dalpha[t];
        size[parts.label[t]] += std::abs(dalpha[t]);
      }
      for (Index t = 0; t < I.num_top_simplices(); ++t)
        total_I[parts_I.label[t]] += I.orientation().sign[t] * moved2[t];
      for (Index c = 0; c < parts.count; ++c) EXPECT_NEAR(std::abs(total_I[c]), std::abs(total_K[c]), 1e-12 * size[c]);
    }
    std::printf("%s: %d of %d input edges not Delaunay, %d flips, %d refused, %d boundary splits, %d obtuse "
                "boundary edges left, %d vertices with dual area <= 0, %.3f s\n",
                file.c_str(), r.input_non_delaunay, static_cast<int>(K.num_simplices(1)), r.flips, r.refused_flips,
                r.boundary_splits, r.negative_boundary_edges, static_cast<int>(nonpositive_vertices), r.seconds);
  }
}

}  // namespace
}  // namespace dec

namespace dec {
namespace {

// The inner product chosen per mesh (inner_product.hpp).
TEST(Discretization, KeepsTheInputsDiagonalStarsWhereTheyArePositive) {
  const SimplicialComplex K = io::read_mesh(std::string(DEC_SOURCE_DIR) + "/meshes/sphere.obj").complex();
  const Discretization D(K, InnerProduct::automatic, {0, 1});
  EXPECT_EQ(D.intrinsic(), nullptr);
  EXPECT_FALSE(D.galerkin(0));
  EXPECT_FALSE(D.galerkin(1));
  EXPECT_EQ(D.name(), "diagonal");
  EXPECT_EQ(D.complex().num_simplices(1), K.num_simplices(1));
}

TEST(Discretization, ZeroWeightsOfCocircularQuadsAreFineInAStiffnessButNotInAMass) {
  // The torus grid's isosceles trapezoids are cocircular: their diagonals
  // have ⋆1 = 0 whichever diagonal is used.
  const SimplicialComplex K = io::read_mesh(std::string(DEC_SOURCE_DIR) + "/meshes/torus.ply").complex();
  const Discretization stiffness(K, InnerProduct::automatic, {0}, {1});
  EXPECT_EQ(stiffness.intrinsic(), nullptr);
  EXPECT_EQ(stiffness.name(), "diagonal");
  const Discretization mass(K, InnerProduct::automatic, {1});
  EXPECT_GT(mass.input_failures(1), 0);
  EXPECT_TRUE(mass.galerkin(1));
  const Eigen::SimplicialLLT<SparseMatrix> llt(mass.mass_matrix(1));
  EXPECT_EQ(llt.info(), Eigen::Success);
}

TEST(Discretization, UsesTheIntrinsicDelaunayTriangulationOnARealScan) {
  const std::string file = std::string(DEC_REAL_MESHES) + "/alligator.obj";
  if (!std::filesystem::exists(file)) GTEST_SKIP() << file << " is not here: not applicable";
  const SimplicialComplex K = io::read_mesh(file).complex();
  const Discretization D(K, InnerProduct::automatic, {0, 1});
  ASSERT_NE(D.intrinsic(), nullptr);
  EXPECT_GT(D.input_failures(1), 0);  // the input's obtuse boundary triangles
  EXPECT_FALSE(D.galerkin(0));
  EXPECT_FALSE(D.galerkin(1));
  EXPECT_GT(D.geometry().hodge_star(0).minCoeff(), 0);
  EXPECT_GT(D.geometry().hodge_star(1).minCoeff(), 0);
  EXPECT_NE(D.summary().find("intrinsic Delaunay"), std::string::npos);
  // A 1-cochain moves with the triangulation's transfer.
  const Eigen::VectorXd ones = Eigen::VectorXd::Ones(K.num_simplices(1));
  EXPECT_EQ(D.transfer(1, ones), D.intrinsic()->transfer(1, ones));
}

TEST(Discretization, FallsBackToTheWhitneyMassOnTetrahedraWithNegativeStars) {
  const SimplicialComplex K = io::read_mesh(std::string(DEC_SOURCE_DIR) + "/meshes/ball.mesh").complex();
  const Discretization D(K, InnerProduct::automatic, {1});
  EXPECT_EQ(D.intrinsic(), nullptr);
  ASSERT_GT(D.input_failures(1), 0);
  EXPECT_TRUE(D.galerkin(1));
  EXPECT_EQ(D.name(), "galerkin");
  test::expect_input_error([&] { Discretization(K, InnerProduct::intrinsic, {1}); }, {"triangle surface"});
  test::expect_input_error([] { inner_product_from_name("voronoi"); }, {"automatic, diagonal, intrinsic, galerkin"});
}

// The discretization owns its copy of the input and the geometry on it: a
// move keeps the geometry's complex alive (it did not, when the copy was a
// member whose address the move changed).
TEST(Discretization, AMovedDiscretizationKeepsItsGeometry) {
  const SimplicialComplex K = io::read_mesh(std::string(DEC_SOURCE_DIR) + "/meshes/ball.mesh").complex();
  std::optional<Discretization> first;
  first.emplace(K, InnerProduct::diagonal, std::vector<int>{0});
  const Discretization moved(std::move(*first));
  first.reset();
  EXPECT_EQ(&moved.geometry().complex(), &moved.complex());
  EXPECT_EQ(Eigen::VectorXd(moved.mass_matrix(0).diagonal()), Geometry(K).hodge_star(0));
}

// One kind, one function: each kind of mass_matrix is the matrix of its
// own derivation (the diagonal of ⋆_k, the Whitney mass), automatic picks
// by the sign of ⋆_k, and material weights reach both.
TEST(MassMatrix, EachKindIsItsOwnMatrixAndAutomaticFollowsTheStarsSign) {
  const SimplicialComplex K = io::read_mesh(std::string(DEC_SOURCE_DIR) + "/meshes/ball.mesh").complex();
  const Geometry G(K);
  for (int k = 0; k <= K.dimension(); ++k) {
    const SparseMatrix diagonal = mass_matrix(G, k, InnerProduct::diagonal);
    EXPECT_EQ(Eigen::VectorXd(diagonal.diagonal()), G.hodge_star(k)) << k;
    EXPECT_EQ(diagonal.nonZeros(), K.num_simplices(k)) << k;
    const SparseMatrix galerkin = mass_matrix(G, k, InnerProduct::galerkin);
    EXPECT_EQ((galerkin - whitney_mass_matrix(G, k)).norm(), 0) << k;
    const bool positive = nonpositive_star_entries(G, k).count == 0;
    EXPECT_EQ(resolved_kind(G, k, InnerProduct::automatic), positive ? InnerProduct::diagonal : InnerProduct::galerkin);
    EXPECT_EQ((mass_matrix(G, k, InnerProduct::automatic) - (positive ? diagonal : galerkin)).norm(), 0) << k;
  }
  // ball.mesh has negative ⋆1 entries: automatic is not diagonal there.
  EXPECT_EQ(resolved_kind(G, 1, InnerProduct::automatic), InnerProduct::galerkin);
  const Eigen::VectorXd w = Eigen::VectorXd::LinSpaced(K.num_top_simplices(), 1, 3);
  EXPECT_EQ(Eigen::VectorXd(mass_matrix(G, 1, InnerProduct::diagonal, w).diagonal()), G.weighted_hodge_star(1, w));
  EXPECT_EQ((mass_matrix(G, 2, InnerProduct::galerkin, w) - whitney_mass_matrix(G, 2, w)).norm(), 0);
  test::expect_input_error([&] { mass_matrix(G, 1, InnerProduct::intrinsic); }, {"Discretization"});
  test::expect_input_error([&] { mass_matrix(G, 4, InnerProduct::diagonal); }, {"degree 4"});
}

}  // namespace
}  // namespace dec
