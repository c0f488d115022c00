// The sample meshes in meshes/ (meshes/README.md): each reads through the
// registry by its extension and has the topology its README promises —
// Betti numbers computed exactly by the homotopy operator's Morse complex,
// closedness, and for the volumes a boundary surface of the right kind.

#include <dec/geometry.hpp>
#include <dec/homotopy.hpp>
#include <dec/io/mesh_io.hpp>

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace {

struct Sample {
  std::string file;
  int dimension;
  std::vector<int> betti;
  bool closed;
  int boundary_euler;  // ignored when closed
};

const std::vector<Sample> samples = {
    {"cube.mesh", 3, {1, 0, 0, 0}, false, 2},        {"ball.mesh", 3, {1, 0, 0, 0}, false, 2},
    {"solid-torus.mesh", 3, {1, 1, 0, 0}, false, 0}, {"hollow-ball.mesh", 3, {1, 0, 1, 0}, false, 4},
    {"solid-torus-lloyd.mesh", 3, {1, 1, 0, 0}, false, 0}, {"hollow-ball-lloyd.mesh", 3, {1, 0, 1, 0}, false, 4},
    {"sphere.obj", 2, {1, 0, 1}, true, 0},           {"torus.ply", 2, {1, 2, 1}, true, 0},
    {"disk.off", 2, {1, 0, 0}, false, 0},
};

class SampleMesh : public ::testing::TestWithParam<Sample> {};

TEST_P(SampleMesh, HasTheTopologyItsReadmeStates) {
  const Sample& s = GetParam();
  const dec::Mesh mesh = dec::io::read_mesh(std::string(DEC_SOURCE_DIR) + "/meshes/" + s.file);
  EXPECT_TRUE(mesh.warnings.empty()) << mesh.warnings.front();
  const dec::SimplicialComplex K = mesh.complex();
  ASSERT_EQ(K.dimension(), s.dimension);
  EXPECT_TRUE(K.orientation().orientable) << K.orientation().message;
  EXPECT_EQ(K.orientation().non_manifold_vertices, 0);
  EXPECT_EQ(dec::HomotopyOperator(K).betti_numbers(), s.betti);
  const auto boundary = K.boundary_complex();
  EXPECT_EQ(!boundary.has_value(), s.closed);
  if (boundary) EXPECT_EQ(boundary->euler_characteristic(), s.boundary_euler);
  // Every element has positive volume (the geometry can be built).
  EXPECT_NO_THROW(dec::Geometry{K});
  // The -lloyd meshes exist for the diagonal star: every ⋆1, ⋆2 entry
  // positive, so that it is an inner product (meshes/README.md).
  if (s.file.find("-lloyd") != std::string::npos) {
    const dec::Geometry G(K);
    for (int k = 1; k <= 2; ++k) {
      const dec::StarReport r = G.star_report(k);
      EXPECT_EQ(r.zero, 0) << "star " << k;
      EXPECT_EQ(r.negative, 0) << "star " << k;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Meshes, SampleMesh, ::testing::ValuesIn(samples),
                         [](const ::testing::TestParamInfo<Sample>& info) {
                           std::string name;
                           for (char c : info.param.file) name += std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
                           return name;
                         });

}  // namespace
