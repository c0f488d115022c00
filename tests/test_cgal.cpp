// The CGAL component: surface checks, Mesh_3 tetrahedralisation, boxes and
// Delaunay triangulations. Meshes are small (size ~0.3 on a unit sphere)
// so that the whole suite runs in well under a minute.

#include <dec/cgal/delaunay.hpp>
#include <dec/cgal/size_field.hpp>
#include <dec/cgal/surface_check.hpp>
#include <dec/cgal/tetrahedralize.hpp>
#include <dec/cgal/version.hpp>
#include <dec/complex.hpp>
#include <dec/error.hpp>
#include <dec/examples.hpp>
#include <dec/homotopy.hpp>

#include "test_support.hpp"

#include <Eigen/Geometry>

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <set>
#include <string>
#include <vector>

namespace dec {
namespace {

using cgal::MeshingOptions;
using cgal::MeshingStatistics;
using test::expect_input_error;
using test::signed_volume_times_factorial;

// The volume a closed, outward-oriented triangle surface encloses
// (divergence theorem: Σ a·(b×c)/6), computed without the library.
double polyhedron_volume(const Mesh& s) {
  double v = 0;
  for (Index f = 0; f < s.simplices.rows(); ++f) {
    const Eigen::Vector3d a = s.vertices.row(s.simplices(f, 0)), b = s.vertices.row(s.simplices(f, 1)),
                          c = s.vertices.row(s.simplices(f, 2));
    v += a.dot(b.cross(c)) / 6;
  }
  return v;
}

double surface_area(const Mesh& s) {
  double area = 0;
  for (Index f = 0; f < s.simplices.rows(); ++f) {
    const Eigen::Vector3d a = s.vertices.row(s.simplices(f, 0)), b = s.vertices.row(s.simplices(f, 1)),
                          c = s.vertices.row(s.simplices(f, 2));
    area += (b - a).cross(c - a).norm() / 2;
  }
  return area;
}

double mesh_volume(const Mesh& m) {
  double v = 0;
  for (Index t = 0; t < m.simplices.rows(); ++t) v += signed_volume_times_factorial(m, t) / 6;
  return v;
}

// `a` and `b` as one mesh (b's vertices after a's), with a's source.
Mesh merged(const Mesh& a, const Mesh& b, const std::string& source) {
  Mesh m = a;
  m.vertices.resize(a.vertices.rows() + b.vertices.rows(), 3);
  m.vertices << a.vertices, b.vertices;
  m.simplices.resize(a.simplices.rows() + b.simplices.rows(), 3);
  m.simplices << a.simplices, (b.simplices.array() + static_cast<int>(a.vertices.rows())).matrix();
  m.source = source;
  return m;
}

Mesh transformed(Mesh m, double scale, const Eigen::RowVector3d& shift, bool reverse = false) {
  m.vertices = (m.vertices * scale).rowwise() + shift;
  if (reverse) m.simplices.col(1).swap(m.simplices.col(2));
  return m;
}

// The checks every tetrahedralisation must pass: positive tetrahedra, the
// boundary block is the complex's boundary, outward, labelled; returns
// the complex.
SimplicialComplex expect_sound_tetrahedral_mesh(const Mesh& m) {
  EXPECT_EQ(m.dimension(), 3);
  EXPECT_EQ(m.vertices.cols(), 3);
  EXPECT_EQ(unused_vertex_count(m), 0);
  const double h = (m.vertices.colwise().maxCoeff() - m.vertices.colwise().minCoeff()).norm();
  for (Index t = 0; t < m.simplices.rows(); ++t)
    EXPECT_GT(signed_volume_times_factorial(m, t), 1e-14 * h * h * h) << "tetrahedron " << t;
  EXPECT_EQ(m.simplex_labels.size(), m.simplices.rows());
  EXPECT_TRUE((m.simplex_labels.array() == 1).all());
  const SimplicialComplex K = m.complex();  // locates every label block too
  EXPECT_TRUE(K.orientation().orientable);
  EXPECT_EQ(K.orientation().flipped, 0);
  [&] {
    ASSERT_EQ(m.label_blocks.size(), 1u);
    const LabelBlock& b = m.label_blocks[0];
    EXPECT_EQ(b.name, "Triangles");
    EXPECT_EQ(b.dimension, 2);
    EXPECT_EQ(b.labels.size(), b.simplices.rows());
    EXPECT_GE(b.labels.minCoeff(), 1);
    // Exactly the boundary facets of the complex, each once.
    const Eigen::VectorXi ids = locate(K, b);
    const std::set<int> located(ids.data(), ids.data() + ids.size());
    const Eigen::VectorXi boundary = K.boundary_simplices(2);
    EXPECT_EQ(located, std::set<int>(boundary.data(), boundary.data() + boundary.size()));
    EXPECT_EQ(static_cast<Index>(located.size()), b.simplices.rows());
    // Outward: the boundary triangles enclose the mesh's volume with
    // positive sign (divergence theorem).
    Mesh surface;
    surface.vertices = m.vertices;
    surface.simplices = b.simplices;
    EXPECT_NEAR(polyhedron_volume(surface), mesh_volume(m), 1e-10 * mesh_volume(m));
  }();
  return K;
}

std::vector<int> betti(const SimplicialComplex& K) { return HomotopyOperator(K).betti_numbers(); }

MeshingOptions sized(double h) {
  MeshingOptions o;
  o.size = h;
  return o;
}

// --- surface checks ---------------------------------------------------------

TEST(CgalCheckSurface, IcosphereIsClosedManifoldOutwardWithItsPolyhedronVolume) {
  const Mesh s = icosphere(2);
  const cgal::SurfaceReport r = cgal::check_surface(s);
  EXPECT_EQ(r.triangles, 320);
  EXPECT_EQ(r.vertices, 162);
  EXPECT_EQ(r.edges, 480);
  EXPECT_EQ(r.components, 1);
  EXPECT_TRUE(r.closed());
  EXPECT_TRUE(r.manifold());
  EXPECT_TRUE(r.consistently_oriented());
  EXPECT_TRUE(r.self_intersection_checked);
  EXPECT_FALSE(r.self_intersecting());
  EXPECT_TRUE(r.volume_checked);
  EXPECT_TRUE(r.outward_oriented());
  EXPECT_TRUE(r.meshable());
  EXPECT_EQ(r.first_problem(), nullptr);
  EXPECT_NEAR(r.enclosed_volume, polyhedron_volume(s), 1e-12);
  EXPECT_NO_THROW(cgal::require_closed_volume_boundary(s));
}

TEST(CgalCheckSurface, InwardSphereIsMeshableAndReportedInwardWithPositiveVolume) {
  const Mesh s = transformed(icosphere(1), 1.0, Eigen::RowVector3d::Zero(), true);
  const cgal::SurfaceReport r = cgal::check_surface(s);
  EXPECT_TRUE(r.meshable());
  EXPECT_FALSE(r.outward_oriented());
  EXPECT_EQ(r.inward_components.count, 1);
  EXPECT_EQ(r.inward_components.face, 0);
  EXPECT_NE(r.inward_components.message.find("faces into the enclosed region"), std::string::npos);
  EXPECT_NEAR(r.enclosed_volume, -polyhedron_volume(s), 1e-12);
}

TEST(CgalCheckSurface, NestedSpheresEncloseTheShellWhicheverWayTheInnerOneFaces) {
  const Mesh outer = icosphere(2);
  const double shell = polyhedron_volume(outer) - polyhedron_volume(transformed(icosphere(1), 0.5, {0, 0, 0}));
  for (bool reverse_inner : {true, false}) {
    const Mesh s = merged(outer, transformed(icosphere(1), 0.5, {0, 0, 0}, reverse_inner), "nested");
    const cgal::SurfaceReport r = cgal::check_surface(s);
    EXPECT_TRUE(r.meshable()) << reverse_inner;
    EXPECT_EQ(r.components, 2);
    EXPECT_NEAR(r.enclosed_volume, shell, 1e-12) << reverse_inner;
    // Reversed, the inner sphere's normals point into the cavity: out of
    // the shell. Not reversed, they point into the shell.
    EXPECT_EQ(r.outward_oriented(), reverse_inner);
    EXPECT_EQ(r.inward_components.count, reverse_inner ? 0 : 1);
  }
}

TEST(CgalCheckSurface, OpenSurfaceNamesSourceFaceEdgeAndReason) {
  Mesh s = icosphere(1);
  const Index removed = 5;
  IndexMatrix faces(s.simplices.rows() - 1, 3);
  faces << s.simplices.topRows(removed), s.simplices.bottomRows(s.simplices.rows() - removed - 1);
  s.simplices = faces;
  const cgal::SurfaceReport r = cgal::check_surface(s);
  EXPECT_FALSE(r.closed());
  EXPECT_EQ(r.boundary_edges.count, 3);
  ASSERT_GE(r.boundary_edges.face, 0);
  ASSERT_EQ(r.boundary_edges.vertices.size(), 2u);
  const std::string face = "triangle " + std::to_string(r.boundary_edges.face) + " [";
  const std::string edge = "edge [" + std::to_string(r.boundary_edges.vertices[0]) + " " +
                           std::to_string(r.boundary_edges.vertices[1]) + "]";
  expect_input_error([&] { cgal::require_closed_volume_boundary(s); },
                     {"icosphere(subdivisions=1): ", face, edge, "not closed", "3 boundary edges"});
  expect_input_error([&] { cgal::tetrahedralize(s, sized(0.3)); }, {"icosphere(subdivisions=1)", "not closed"});
}

TEST(CgalCheckSurface, FileNumberingIsUsedInMessages) {
  Mesh s = icosphere(1);
  s.simplices.conservativeResize(s.simplices.rows() - 1, 3);  // drop the last face
  s.index_base = 1;
  s.element_name = "Triangles";
  s.source = "ball.mesh";
  const cgal::SurfaceReport r = cgal::check_surface(s);
  ASSERT_FALSE(r.closed());
  const std::string face = "ball.mesh: Triangles " + std::to_string(r.boundary_edges.face + 1) + " [" +
                           std::to_string(s.simplices(r.boundary_edges.face, 0) + 1) + " ";
  expect_input_error([&] { cgal::require_closed_volume_boundary(s); }, {face, "not closed"});
}

TEST(CgalCheckSurface, OverlappingSpheresAreSelfIntersectingNamingAPairOfFaces) {
  const Mesh s = merged(icosphere(1), transformed(icosphere(1), 1.0, {0.5, 0.1, 0.05}), "two spheres");
  const cgal::SurfaceReport r = cgal::check_surface(s);
  EXPECT_TRUE(r.closed());
  EXPECT_TRUE(r.manifold());
  EXPECT_TRUE(r.self_intersection_checked);
  EXPECT_TRUE(r.self_intersecting());
  EXPECT_GT(r.self_intersections.count, 0);
  ASSERT_LT(r.self_intersections.face, r.self_intersections.other_face);
  EXPECT_LT(r.self_intersections.face, 80);         // one face of each sphere
  EXPECT_GE(r.self_intersections.other_face, 80);
  EXPECT_FALSE(r.volume_checked);
  expect_input_error([&] { cgal::require_closed_volume_boundary(s); },
                     {"two spheres: ", "triangle " + std::to_string(r.self_intersections.face) + " [",
                      "triangle " + std::to_string(r.self_intersections.other_face) + " [", "self-intersecting"});
}

TEST(CgalCheckSurface, FlippedFaceIsAnOrientationConflictNamingIt) {
  Mesh s = icosphere(1);
  const Index flipped = 7;
  std::swap(s.simplices(flipped, 1), s.simplices(flipped, 2));
  const cgal::SurfaceReport r = cgal::check_surface(s);
  EXPECT_TRUE(r.closed());
  EXPECT_FALSE(r.consistently_oriented());
  EXPECT_EQ(r.orientation_conflicts.count, 3);  // the three edges of the flipped face
  EXPECT_TRUE(r.orientation_conflicts.face == flipped || r.orientation_conflicts.other_face == flipped);
  EXPECT_TRUE(r.self_intersection_checked);  // on a consistently re-oriented copy
  EXPECT_FALSE(r.self_intersecting());
  expect_input_error([&] { cgal::require_closed_volume_boundary(s); },
                     {"icosphere(subdivisions=1): ", "triangle 7 [", "inconsistent orientation"});
}

TEST(CgalCheckSurface, FinOnAnEdgeIsANonManifoldEdgeNamingItsFaces) {
  Mesh s = icosphere(1);
  const int a = s.simplices(0, 0), b = s.simplices(0, 1);
  const int tip = static_cast<int>(s.vertices.rows());
  s.vertices.conservativeResize(tip + 1, 3);
  s.vertices.row(tip) << 2, 2, 2;
  s.simplices.conservativeResize(s.simplices.rows() + 1, 3);
  s.simplices.bottomRows(1) << a, b, tip;
  const cgal::SurfaceReport r = cgal::check_surface(s);
  EXPECT_EQ(r.non_manifold_edges.count, 1);
  EXPECT_EQ(r.non_manifold_edges.face, 0);
  EXPECT_FALSE(r.manifold());
  EXPECT_FALSE(r.self_intersection_checked);
  const std::string edge = "edge [" + std::to_string(std::min(a, b)) + " " + std::to_string(std::max(a, b)) + "]";
  expect_input_error([&] { cgal::require_closed_volume_boundary(s); },
                     {"icosphere(subdivisions=1): ", "triangle 0 [", edge, "lies in 3 faces", "non-manifold edge",
                      "triangle 80 ["});
}

TEST(CgalCheckSurface, SpheresTouchingAtAVertexHaveANonManifoldVertex) {
  // An icosahedron and its point reflection through its vertex `top`
  // (reversed to stay outward) touch at that vertex only; glue them there.
  const Mesh a = icosphere(0);
  const int top = 0;
  Mesh b = a;
  b.vertices = ((-a.vertices).rowwise() + 2 * a.vertices.row(top)).eval();
  b.simplices.col(1).swap(b.simplices.col(2));
  Mesh s = merged(a, b, "touching");
  const int glued = static_cast<int>(a.vertices.rows()) + top;  // b's copy of `top`, left unused
  for (Index i = 0; i < s.simplices.size(); ++i)
    if (s.simplices.data()[i] == glued) s.simplices.data()[i] = top;
  const cgal::SurfaceReport r = cgal::check_surface(s);
  EXPECT_TRUE(r.closed());
  EXPECT_EQ(r.components, 2);
  EXPECT_EQ(r.non_manifold_edges.count, 0);
  EXPECT_EQ(r.non_manifold_vertices.count, 1);
  ASSERT_EQ(r.non_manifold_vertices.vertices.size(), 1u);
  EXPECT_EQ(r.non_manifold_vertices.vertices[0], top);
  expect_input_error([&] { cgal::require_closed_volume_boundary(s); },
                     {"touching: ", "vertex 0 has 2 separate fans", "non-manifold vertex"});
}

TEST(CgalCheckSurface, CollinearCornersAreAZeroAreaFace) {
  Mesh s = icosphere(0);
  // Put the first face's third corner on the segment of its first two.
  const int a = s.simplices(0, 0), b = s.simplices(0, 1), c = s.simplices(0, 2);
  s.vertices.row(c) = 0.5 * (s.vertices.row(a) + s.vertices.row(b));
  const cgal::SurfaceReport r = cgal::check_surface(s);
  EXPECT_GE(r.degenerate_faces.count, 1);
  EXPECT_EQ(r.degenerate_faces.face, 0);
  expect_input_error([&] { cgal::require_closed_volume_boundary(s); },
                     {"icosphere(subdivisions=0): ", "triangle 0 [", "zero area"});
}

TEST(CgalCheckSurface, RefusesWhatIsNotATriangleSurfaceInR3) {
  const Mesh tets = cgal::delaunay(icosphere(0).vertices);
  expect_input_error([&] { cgal::check_surface(tets); }, {"delaunay(points)", "surface of triangles in R^3"});
}

// --- Mesh_3 -------------------------------------------------------------------

TEST(CgalTetrahedralize, IcosphereGivesABallWithASphereBoundaryAndThePolyhedronVolume) {
  const Mesh surface = icosphere(2);
  MeshingStatistics stats;
  const Mesh m = cgal::tetrahedralize(surface, sized(0.3), &stats);
  const SimplicialComplex K = expect_sound_tetrahedral_mesh(m);
  EXPECT_EQ(betti(K), (std::vector<int>{1, 0, 0, 0}));
  EXPECT_EQ(K.euler_characteristic(), 1);
  const auto boundary = K.boundary_complex();
  ASSERT_TRUE(boundary.has_value());
  EXPECT_EQ(boundary->euler_characteristic(), 2);
  EXPECT_EQ(boundary->vertex_components().count, 1);
  // Boundary vertices lie on the (convex) polyhedron, so the mesh is
  // inside it; its boundary facets lie within about facet_distance of the
  // polyhedron (Mesh_3's distance criterion), so the volume lost is at
  // most about area × facet_distance (here 4π × 0.03 ≈ 9%; measured 4%).
  const double polyhedron = polyhedron_volume(surface);
  EXPECT_LE(mesh_volume(m), polyhedron * (1 + 1e-12));
  EXPECT_NEAR(mesh_volume(m), polyhedron, surface_area(surface) * stats.options.facet_distance);
  // Statistics agree with the mesh.
  EXPECT_EQ(stats.vertices, m.vertices.rows());
  EXPECT_EQ(stats.tetrahedra, m.simplices.rows());
  EXPECT_EQ(stats.boundary_triangles, m.label_blocks[0].simplices.rows());
  EXPECT_NEAR(stats.volume, mesh_volume(m), 1e-12);
  EXPECT_GT(stats.min_dihedral_angle, 0);
  EXPECT_LT(stats.min_dihedral_angle, 70.53);  // no mesh beats the regular tetrahedron
  EXPECT_GT(stats.max_dihedral_angle, 70.53);
  EXPECT_LT(stats.max_dihedral_angle, 180);
  EXPECT_DOUBLE_EQ(stats.options.size, 0.3);
  EXPECT_DOUBLE_EQ(stats.options.facet_distance, 0.03);
  ASSERT_EQ(stats.optimisers.size(), 2u);  // perturb and exude by default
  EXPECT_EQ(stats.optimisers[0].name, "perturb");
  EXPECT_EQ(stats.optimisers[1].name, "exude");
  EXPECT_TRUE(stats.surface.meshable());
  EXPECT_EQ(stats.corners, 0);  // a smooth polyhedron at 60°: no sharp features
  EXPECT_NE(m.source.find("tetrahedralize(icosphere(subdivisions=2)"), std::string::npos);
  EXPECT_EQ(m.element_name, "Tetrahedra");
  std::printf("[ info     ] icosphere(2), size 0.3: %d vertices, %d tetrahedra, dihedral %.1f..%.1f deg, "
              "%.2f s (refine %.2f s), CGAL %s\n",
              stats.vertices, stats.tetrahedra, stats.min_dihedral_angle, stats.max_dihedral_angle,
              stats.total_seconds, stats.refine_seconds, cgal::cgal_version().c_str());
}

TEST(CgalTetrahedralize, NestedSpheresGiveAHollowBallWhicheverWayTheInnerOneFaces) {
  // Mesh_3's inside test counts ray crossings: orientation does not matter.
  const Mesh outer = icosphere(2);
  for (bool reverse_inner : {true, false}) {
    const Mesh inner = transformed(icosphere(1), 0.5, {0, 0, 0}, reverse_inner);
    MeshingStatistics stats;
    const Mesh m = cgal::tetrahedralize(merged(outer, inner, "hollow"), sized(0.25), &stats);
    const SimplicialComplex K = expect_sound_tetrahedral_mesh(m);
    EXPECT_EQ(betti(K), (std::vector<int>{1, 0, 1, 0})) << reverse_inner;
    const auto boundary = K.boundary_complex();
    ASSERT_TRUE(boundary.has_value());
    EXPECT_EQ(boundary->vertex_components().count, 2);
    EXPECT_EQ(boundary->euler_characteristic(), 4);
    // One patch per sphere.
    const Eigen::VectorXi& labels = m.label_blocks[0].labels;
    EXPECT_EQ(std::set<int>(labels.data(), labels.data() + labels.size()).size(), 2u);
    // Both spheres are approximated from inside their polyhedra: the
    // shell's volume is off by at most about area × facet_distance.
    const double shell = polyhedron_volume(outer) - std::abs(polyhedron_volume(inner));
    const double area = surface_area(outer) + surface_area(inner);
    EXPECT_NEAR(mesh_volume(m), shell, area * stats.options.facet_distance) << reverse_inner;
    std::printf("[ info     ] hollow ball (inner %s), size 0.25: %d vertices, %d tetrahedra, %.2f s\n",
                reverse_inner ? "reversed" : "outward", stats.vertices, stats.tetrahedra, stats.total_seconds);
  }
}

TEST(CgalTetrahedralize, DisjointSpheresAreAllMeshed) {
  // Mesh_3's own initial points alone (rays from the bounding box's
  // centre) reached one of these three spheres only.
  const Mesh s = merged(merged(icosphere(2), transformed(icosphere(1), 0.5, {5, 0, 0}), "two"),
                        transformed(icosphere(1), 0.3, {-4, 0, 0}), "three spheres");
  const Mesh m = cgal::tetrahedralize(s, sized(0.3));
  const SimplicialComplex K = expect_sound_tetrahedral_mesh(m);
  EXPECT_EQ(betti(K), (std::vector<int>{3, 0, 0, 0}));
  EXPECT_EQ(K.boundary_complex()->vertex_components().count, 3);
}

TEST(CgalTetrahedralize, BoxWithASphericalCavityKeepsCornersAndTheCavity) {
  const Mesh s = merged(cgal::box_surface({-1, -1, -1}, {1, 1, 1}), transformed(icosphere(2), 0.5, {0, 0, 0}),
                        "box with cavity");
  MeshingStatistics stats;
  const Mesh m = cgal::tetrahedralize(s, sized(0.3), &stats);
  const SimplicialComplex K = expect_sound_tetrahedral_mesh(m);
  EXPECT_EQ(betti(K), (std::vector<int>{1, 0, 1, 0}));
  EXPECT_EQ(stats.corners, 8);
  EXPECT_EQ(stats.surface_patches, 7);  // six sides and the sphere
}

TEST(CgalTetrahedralize, TorusSurfaceGivesASolidTorus) {
  const Mesh surface = torus_surface(24, 12);
  MeshingStatistics stats;
  const Mesh m = cgal::tetrahedralize(surface, sized(0.15), &stats);
  const SimplicialComplex K = expect_sound_tetrahedral_mesh(m);
  EXPECT_EQ(betti(K), (std::vector<int>{1, 1, 0, 0}));
  EXPECT_EQ(K.boundary_complex()->euler_characteristic(), 0);
  EXPECT_NEAR(mesh_volume(m), polyhedron_volume(surface), surface_area(surface) * stats.options.facet_distance);
  std::printf("[ info     ] solid torus, size 0.15: %d vertices, %d tetrahedra, %.2f s\n", stats.vertices,
              stats.tetrahedra, stats.total_seconds);
}

TEST(CgalTetrahedralize, BoxKeepsCornersAndEdgesSoItsVolumeIsExact) {
  const Eigen::Vector3d lower(-0.5, 0, 1), upper(0.5, 2, 1.5);
  MeshingStatistics stats;
  const Mesh m = cgal::tetrahedralize_box(lower, upper, 0.3, {}, &stats);
  const SimplicialComplex K = expect_sound_tetrahedral_mesh(m);
  EXPECT_EQ(betti(K), (std::vector<int>{1, 0, 0, 0}));
  EXPECT_EQ(K.boundary_complex()->euler_characteristic(), 2);
  EXPECT_NEAR(mesh_volume(m), 1.0 * 2.0 * 0.5, 1e-12);
  // Every corner is a vertex, exactly.
  for (int corner = 0; corner < 8; ++corner) {
    Eigen::RowVector3d p;
    for (int k = 0; k < 3; ++k) p[k] = (corner >> k) & 1 ? upper[k] : lower[k];
    bool found = false;
    for (Index v = 0; v < m.vertices.rows() && !found; ++v) found = m.vertices.row(v) == p;
    EXPECT_TRUE(found) << "corner " << p;
  }
  // Every vertex in the box; boundary vertices on its sides.
  for (Index v = 0; v < m.vertices.rows(); ++v)
    for (int k = 0; k < 3; ++k) {
      EXPECT_GE(m.vertices(v, k), lower[k]);
      EXPECT_LE(m.vertices(v, k), upper[k]);
    }
  EXPECT_EQ(stats.corners, 8);
  EXPECT_EQ(stats.surface_patches, 6);  // one per side
  EXPECT_GT(stats.feature_edges, 12);
  std::printf("[ info     ] box 1x2x0.5, size 0.3: %d vertices, %d tetrahedra, %.2f s\n", stats.vertices,
              stats.tetrahedra, stats.total_seconds);
}

TEST(CgalTetrahedralize, BoxScaledBy1e6And1eMinus6KeepsItsCornersAndExactVolume) {
  for (double scale : {1e-6, 1e6}) {
    const Eigen::Vector3d upper = scale * Eigen::Vector3d(1, 2, 0.5);
    const Mesh m = cgal::tetrahedralize_box(Eigen::Vector3d::Zero(), upper, 0.3 * scale);
    const SimplicialComplex K = expect_sound_tetrahedral_mesh(m);
    EXPECT_EQ(betti(K), (std::vector<int>{1, 0, 0, 0})) << scale;
    EXPECT_NEAR(mesh_volume(m), scale * scale * scale, 1e-12 * scale * scale * scale) << scale;
    bool corner = false;  // the far corner, exactly
    for (Index v = 0; v < m.vertices.rows(); ++v) corner = corner || m.vertices.row(v) == upper.transpose();
    EXPECT_TRUE(corner) << scale;
  }
}

TEST(CgalTetrahedralize, SameSeedGivesTheSameMesh) {
  MeshingOptions o = sized(0.4);
  o.seed = 7;
  const Mesh a = cgal::tetrahedralize(icosphere(1), o);
  const Mesh b = cgal::tetrahedralize(icosphere(1), o);
  EXPECT_EQ(a.vertices, b.vertices);  // bit for bit
  EXPECT_EQ(a.simplices, b.simplices);
  ASSERT_EQ(a.label_blocks.size(), b.label_blocks.size());
  EXPECT_EQ(a.label_blocks[0].simplices, b.label_blocks[0].simplices);
  EXPECT_EQ(a.label_blocks[0].labels, b.label_blocks[0].labels);
}

TEST(CgalTetrahedralize, RefusesBadOptionsNamingThem) {
  MeshingOptions o = sized(0.3);
  o.facet_angle = 40;
  expect_input_error([&] { cgal::tetrahedralize(icosphere(1), o); },
                     {"icosphere(subdivisions=1): ", "facet_angle 40", "30"});
  o = sized(0.3);
  o.cell_radius_edge_ratio = 1.5;
  expect_input_error([&] { cgal::tetrahedralize(icosphere(1), o); }, {"cell_radius_edge_ratio 1.5"});
  o = sized(-1);
  expect_input_error([&] { cgal::tetrahedralize(icosphere(1), o); }, {"size -1"});
  expect_input_error([&] { cgal::tetrahedralize_box({0, 0, 0}, {1, 0, 1}, 0.3); }, {"lower < upper"});
  expect_input_error([&] { cgal::tetrahedralize_box({0, 0, 0}, {1, 1, 1}, 0); }, {"h = 0"});
}

TEST(CgalTetrahedralize, MaxVerticesStopsWithAnError) {
  MeshingOptions o = sized(0.1);
  o.max_vertices = 50;
  expect_input_error([&] { cgal::tetrahedralize(icosphere(1), o); }, {"max_vertices = 50"});
}

// --- the default size field -----------------------------------------------------

// Vertices of a tetrahedral mesh not on its boundary block.
Index interior_vertices(const Mesh& m) {
  const IndexMatrix& b = m.label_blocks.at(0).simplices;
  const std::set<int> boundary(b.data(), b.data() + b.size());
  return m.vertices.rows() - static_cast<Index>(boundary.size());
}

// The estimate at the sample nearest to x.
double lfs_near(const cgal::SizeField& field, const Eigen::Vector3d& x) {
  Index nearest = 0;
  (field.samples().rowwise() - x.transpose()).rowwise().squaredNorm().minCoeff(&nearest);
  return field.local_feature_size()[nearest];
}

TEST(CgalSizeField, ThinSlabGetsHalfItsThicknessAndASmallerSizeThanACube) {
  const cgal::SizeField slab(cgal::box_surface({0, 0, 0}, {1, 1, 0.1}));
  const cgal::SizeField cube(cgal::box_surface({0, 0, 0}, {1, 1, 1}));
  // On the middle of the large faces: half the thickness, up to the 20°
  // cone (1/cos 20° = 1.064).
  EXPECT_GE(lfs_near(slab, {0.5, 0.5, 0.1}), 0.05 * (1 - 1e-9));
  EXPECT_LE(lfs_near(slab, {0.5, 0.5, 0.1}), 0.05 * 1.07);
  EXPECT_GE(lfs_near(cube, {0.5, 0.5, 1}), 0.5 * (1 - 1e-9));
  // The field inside: 0.5 lfs + 0.5 × the distance to the faces across
  // the slab (about 0.05), h_max = diagonal / 10 in the cube (its lfs is
  // larger than that).
  const Eigen::Vector3d slab_middle(0.5, 0.5, 0.05), cube_middle(0.5, 0.5, 0.5);
  EXPECT_LE(slab(slab_middle), 0.06);
  EXPECT_NEAR(cube(cube_middle), std::sqrt(3.0) / 10, 1e-12);
  EXPECT_LT(slab(slab_middle), cube(cube_middle) / 2);
  EXPECT_NEAR(slab.max_size(), std::sqrt(2.01) / 10, 1e-12);
}

TEST(CgalSizeField, ScalesWithTheSurfaceAndIsLipschitz) {
  const Mesh slab = cgal::box_surface({0, 0, 0}, {1, 1, 0.1});
  const cgal::SizeField field(slab);
  for (const double scale : {1e-6, 1e6}) {
    const cgal::SizeField scaled(transformed(slab, scale, Eigen::RowVector3d::Zero()));
    ASSERT_EQ(scaled.samples().rows(), field.samples().rows());
    for (Index s = 0; s < field.samples().rows(); ++s)
      EXPECT_NEAR(scaled.sample_size()[s], scale * field.sample_size()[s], 1e-9 * scale * field.sample_size()[s]);
  }
  // Within the clamp everywhere, and at a sample its own graded value
  // (its neighbours' values plus grading × distance are not smaller).
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0, 1);
  for (int i = 0; i < 200; ++i) {
    const Eigen::Vector3d x(u(rng), u(rng), 0.1 * u(rng));
    EXPECT_GE(field(x), field.min_size());
    EXPECT_LE(field(x), field.max_size());
  }
  for (Index s = 0; s < field.samples().rows(); s += 7)
    EXPECT_EQ(field(field.samples().row(s).transpose()), field.sample_size()[s]) << "sample " << s;
}

TEST(CgalSizeField, SameSurfaceGivesTheSameField) {
  const cgal::SizeField a(icosphere(2)), b(icosphere(2));
  EXPECT_EQ(a.samples(), b.samples());
  EXPECT_EQ(a.sample_size(), b.sample_size());  // bit for bit
  EXPECT_EQ(a(Eigen::Vector3d(0.1, 0.2, 0.3)), b(Eigen::Vector3d(0.1, 0.2, 0.3)));
}

TEST(CgalTetrahedralize, DefaultSizeGivesAThinSlabInteriorVerticesWhereDiagonalOverTenGaveNone) {
  const Mesh slab = cgal::box_surface({0, 0, 0}, {1, 1, 0.1});
  MeshingStatistics uniform, field;
  const Mesh old_default = cgal::tetrahedralize(slab, sized(std::sqrt(2.01) / 10), &uniform);
  const Mesh m = cgal::tetrahedralize(slab, {}, &field);
  EXPECT_EQ(uniform.size_field.kind, "uniform");
  EXPECT_EQ(interior_vertices(old_default), 0);
  EXPECT_EQ(field.size_field.kind, "lfs");
  EXPECT_GT(interior_vertices(m), 50);
  EXPECT_LE(field.size_field.min, field.size_field.median);
  EXPECT_LE(field.size_field.median, field.size_field.max);
  EXPECT_LE(field.size_field.max, field.size_field.max_size);
  expect_sound_tetrahedral_mesh(m);
  EXPECT_NEAR(mesh_volume(m), 0.1, 1e-9);  // corners and edges kept
}

TEST(CgalTetrahedralize, VertexBudgetBoundsTheDefaultMesh) {
  MeshingOptions o;
  o.size_field.vertex_budget = 800;
  MeshingStatistics stats;
  const Mesh m = cgal::tetrahedralize(cgal::box_surface({0, 0, 0}, {1, 1, 0.1}), o, &stats);
  // The estimate fits the budget; the mesh stays within twice it (Mesh_3
  // is stopped there), here 1,047 vertices.
  EXPECT_LE(stats.size_field.estimated_vertices, 800 * (1 + 1e-9));
  EXPECT_LE(m.vertices.rows(), 2 * 800);
  // The budget raised h_min above what the slab's thickness asks for.
  EXPECT_GT(stats.size_field.min_size, 0.5 * stats.size_field.lfs_min);
  // The sphere's field is h_max everywhere: its mesh is the old default's.
  MeshingStatistics sphere;
  const Mesh ball = cgal::tetrahedralize(icosphere(3), {}, &sphere);
  EXPECT_LE(ball.vertices.rows(), 400);
  EXPECT_EQ(sphere.size_field.min, sphere.size_field.max_size);
}

TEST(CgalTetrahedralize, DefaultSizeFieldGivesTheSameMeshTwice) {
  const Mesh slab = cgal::box_surface({0, 0, 0}, {1, 1, 0.1});
  MeshingOptions o;
  o.perturb.time_limit = o.exude.time_limit = 0;  // no timing in the result
  const Mesh a = cgal::tetrahedralize(slab, o), b = cgal::tetrahedralize(slab, o);
  EXPECT_EQ(a.vertices, b.vertices);  // bit for bit
  EXPECT_EQ(a.simplices, b.simplices);
}

TEST(CgalTetrahedralize, DefaultTimeLimitsAndAReachedLimitIsAWarning) {
  const MeshingOptions defaults;
  EXPECT_EQ(defaults.perturb.time_limit, 10);
  EXPECT_EQ(defaults.exude.time_limit, 10);
  EXPECT_EQ(defaults.odt.time_limit, 20);
  EXPECT_EQ(defaults.lloyd.time_limit, 20);
  MeshingOptions o = sized(0.2);
  o.perturb.time_limit = o.exude.time_limit = 1e-6;
  MeshingStatistics stats;
  cgal::tetrahedralize(icosphere(3), o, &stats);
  ASSERT_EQ(stats.optimisers.size(), 2u);
  int reached = 0;
  for (const auto& r : stats.optimisers) reached += r.result == "TIME_LIMIT_REACHED";
  EXPECT_GE(reached, 1);
  int warned = 0;
  for (const std::string& w : stats.warnings) warned += w.find("depends on the machine's speed") != std::string::npos;
  EXPECT_EQ(warned, reached);
}

// --- Delaunay ---------------------------------------------------------------------

PositionMatrix random_points(int n, int dim, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  PositionMatrix p(n, dim);
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < dim; ++k) p(i, k) = u(rng);
  return p;
}

// Circumcentre of a d-simplex in R^d: solve 2 (p_i − p_0)·c = |p_i|² − |p_0|².
Eigen::VectorXd circumcenter(const PositionMatrix& p, const IndexMatrix& s, Index t) {
  const int d = static_cast<int>(s.cols()) - 1;
  Eigen::MatrixXd A(d, d);
  Eigen::VectorXd rhs(d);
  for (int i = 0; i < d; ++i) {
    A.row(i) = 2 * (p.row(s(t, i + 1)) - p.row(s(t, 0)));
    rhs[i] = p.row(s(t, i + 1)).squaredNorm() - p.row(s(t, 0)).squaredNorm();
  }
  return A.partialPivLu().solve(rhs);
}

void expect_delaunay(const PositionMatrix& points, int dim) {
  const Mesh m = cgal::delaunay(points);
  EXPECT_EQ(m.dimension(), dim);
  EXPECT_EQ(m.vertices, points);  // input order, untouched
  EXPECT_EQ(unused_vertex_count(m), 0);  // random points: all on or inside the hull are vertices
  for (Index t = 0; t < m.simplices.rows(); ++t) EXPECT_GT(signed_volume_times_factorial(m, t), 0) << t;
  // Empty circumspheres: no point strictly inside (relative tolerance for
  // the rounding of the circumcentre).
  for (Index t = 0; t < m.simplices.rows(); ++t) {
    const Eigen::VectorXd c = circumcenter(points, m.simplices, t);
    const double r2 = (points.row(m.simplices(t, 0)).transpose() - c).squaredNorm();
    for (Index v = 0; v < points.rows(); ++v)
      EXPECT_GE((points.row(v).transpose() - c).squaredNorm(), r2 * (1 - 1e-9)) << "simplex " << t << ", point " << v;
  }
  // A triangulated convex polytope: a ball.
  const SimplicialComplex K = m.complex();
  EXPECT_EQ(K.euler_characteristic(), 1);
  EXPECT_TRUE(K.orientation().orientable);
  EXPECT_EQ(K.orientation().flipped, 0);
}

TEST(CgalDelaunay, RandomPointsIn3DGivePositiveTetrahedraWithEmptyCircumspheres) {
  expect_delaunay(random_points(40, 3, 1), 3);
  const Mesh big = cgal::delaunay(random_points(2000, 3, 2));
  for (Index t = 0; t < big.simplices.rows(); ++t) ASSERT_GT(signed_volume_times_factorial(big, t), 0) << t;
  EXPECT_EQ(big.element_name, "Tetrahedra");
}

TEST(CgalDelaunay, RandomPointsIn2DGiveCounterClockwiseTrianglesWithEmptyCircumcircles) {
  expect_delaunay(random_points(40, 2, 3), 2);
}

TEST(CgalDelaunay, CubeCornersGiveTetrahedraFillingTheCube) {
  // Cospherical: any triangulation of the cube is Delaunay; CGAL's
  // symbolic perturbation picks one, and its volume is the cube's.
  PositionMatrix p(8, 3);
  for (int i = 0; i < 8; ++i) p.row(i) << (i & 1), (i >> 1) & 1, (i >> 2) & 1;
  const Mesh m = cgal::delaunay(p);
  EXPECT_GE(m.simplices.rows(), 5);
  EXPECT_LE(m.simplices.rows(), 6);
  EXPECT_NEAR(mesh_volume(m), 1.0, 1e-15);
}

TEST(CgalDelaunay, DuplicatePointsAreRefusedNamingBoth) {
  PositionMatrix p = random_points(10, 3, 4);
  p.row(7) = p.row(2);
  expect_input_error([&] { cgal::delaunay(p); }, {"points: ", "vertex 2 (", "vertex 7 (", "same position"});
  Mesh file;
  file.vertices = p;
  file.index_base = 1;
  file.source = "cloud.mesh";
  expect_input_error([&] { cgal::delaunay(file); }, {"cloud.mesh: ", "vertex 3 (", "vertex 8 ("});
}

TEST(CgalDelaunay, CoplanarOrTooFewPointsAreRefused) {
  PositionMatrix p = random_points(12, 3, 5);
  p.col(2).setConstant(0.25);
  expect_input_error([&] { cgal::delaunay(p); }, {"points: ", "all 12 points lie in one plane", "no tetrahedron"});
  expect_input_error([&] { cgal::delaunay(random_points(3, 3, 6)); }, {"in one plane"});
  PositionMatrix line(4, 2);
  line << 0, 0, 1, 1, 2, 2, 3, 3;
  expect_input_error([&] { cgal::delaunay(line); }, {"on one line", "no triangle"});
  PositionMatrix bad = random_points(5, 3, 7);
  bad(3, 1) = std::nan("");
  expect_input_error([&] { cgal::delaunay(bad); }, {"vertex 3", "not finite"});
}

}  // namespace
}  // namespace dec
