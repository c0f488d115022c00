// Mesh_3's vertex weights (MeshingStatistics::vertex_weights) as power
// weights: Mesh_3 refines a regular triangulation of weighted points, and
// the tetrahedra it returns are a subcomplex of it, so with its weights no
// interior power-dual volume is negative in any degree (Mullen et al.
// 2011, "HOT", §3; de Goes et al. 2014 §2–3), while the circumcentric
// duals of the exuded mesh are. Without the exuder and with no sharp
// features the weights are all zero and the mesh is Delaunay.

#include <dec/cgal/tetrahedralize.hpp>
#include <dec/examples.hpp>
#include <dec/geometry.hpp>

#include <gtest/gtest.h>

#include "test_support.hpp"

#include <string>
#include <vector>

namespace dec {
namespace {

struct Weighted {
  Index circumcentric = 0, power = 0, nonzero_weights = 0;
};

// Interior negative entries, summed over ⋆0..⋆3, both ways.
Weighted count(const Mesh& mesh, const cgal::MeshingStatistics& stats) {
  const SimplicialComplex K = mesh.complex();
  EXPECT_EQ(stats.vertex_weights.size(), K.num_vertices());
  EXPECT_TRUE(stats.vertex_weights.allFinite());
  GeometryOptions options;
  options.vertex_weights = stats.vertex_weights;
  const Geometry circumcentric(K), power(K, options);
  Weighted w;
  for (int k = 0; k <= 3; ++k) {
    w.circumcentric += star_signs(circumcentric, k).negative_interior;
    w.power += star_signs(power, k).negative_interior;
    EXPECT_EQ(star_signs(power, k).negative_interior, 0) << mesh.source << ": power dual, degree " << k;
  }
  for (Index v = 0; v < stats.vertex_weights.size(); ++v) w.nonzero_weights += stats.vertex_weights[v] != 0;
  return w;
}

TEST(CgalWeights, ExudedBallHasNonnegativeInteriorPowerDualsWithMesh3Weights) {
  cgal::MeshingOptions options;  // perturb and exude
  options.size = 0.3;
  cgal::MeshingStatistics stats;
  const Mesh mesh = cgal::tetrahedralize(icosphere(2), options, &stats);
  const Weighted w = count(mesh, stats);
  // The exuder pumped some weights, and the circumcentric duals of the
  // pumped mesh have negative interior entries (the mesh is regular, not
  // Delaunay).
  EXPECT_GT(w.nonzero_weights, 0);
  EXPECT_GT(w.circumcentric, 0);
}

TEST(CgalWeights, BoxWithProtectedFeaturesHasNonnegativeInteriorPowerDuals) {
  cgal::MeshingStatistics stats;
  const Mesh mesh = cgal::tetrahedralize_box({0, 0, 0}, {1, 2, 0.5}, 0.3, {}, &stats);
  const Weighted w = count(mesh, stats);
  EXPECT_GT(w.nonzero_weights, 0);
}

TEST(CgalWeights, WithoutExudeOrFeaturesTheWeightsAreZero) {
  cgal::MeshingOptions options;
  options.size = 0.3;
  options.exude.enabled = false;
  cgal::MeshingStatistics stats;
  const Mesh mesh = cgal::tetrahedralize(icosphere(2), options, &stats);
  const Weighted w = count(mesh, stats);
  EXPECT_EQ(w.nonzero_weights, 0);
  EXPECT_EQ(w.circumcentric, 0);  // a Delaunay mesh
}

}  // namespace
}  // namespace dec
