// Mesh → SimplicialComplex: label blocks located in the complex, Medit
// round trip of generated meshes, messages naming file and element.

#include <dec/error.hpp>
#include <dec/generators.hpp>
#include <dec/io/medit.hpp>
#include <dec/mesh.hpp>

#include <gtest/gtest.h>

#include "test_support.hpp"

#include <fstream>

using namespace dec;

namespace {

// The boundary triangles of a box as a labelled block, as CGAL writes them.
LabelBlock boundary_triangles(const SimplicialComplex& K) {
  LabelBlock b;
  b.name = "Triangles";
  b.dimension = 2;
  const Eigen::VectorXi ids = K.boundary_simplices(2);
  b.simplices.resize(ids.size(), 3);
  b.labels.resize(ids.size());
  for (Index r = 0; r < ids.size(); ++r) {
    for (int i = 0; i < 3; ++i) b.simplices(r, i) = K.input_vertex()[K.simplices(2)(ids[r], i)];
    b.labels[r] = static_cast<int>(r % 6) + 1;
  }
  return b;
}

std::string write_temp(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + name;
  std::ofstream(path) << text;
  return path;
}

}  // namespace

TEST(Mesh, MeditRoundTripKeepsTheComplexAndItsLabels) {
  Mesh m = box(3, CubeSplit::kuhn);
  const SimplicialComplex K = m.complex();
  m.label_blocks.push_back(boundary_triangles(K));
  m.simplex_labels = Eigen::VectorXi::LinSpaced(m.simplices.rows(), 0, static_cast<int>(m.simplices.rows()) - 1);
  const std::string path = ::testing::TempDir() + "roundtrip.mesh";
  io::write_medit(path, m);
  const Mesh r = io::read_medit(path);
  EXPECT_EQ(r.vertices, m.vertices);
  EXPECT_EQ(r.simplices, m.simplices);
  EXPECT_EQ(r.simplex_labels, m.simplex_labels);
  ASSERT_EQ(r.label_blocks.size(), 1u);
  const SimplicialComplex R = r.complex();
  EXPECT_EQ(R.simplex_counts(), K.simplex_counts());
  for (int k = 1; k <= 3; ++k) EXPECT_EQ(SparseMatrix(R.boundary(k) - K.boundary(k)).norm(), 0.0);
  EXPECT_EQ(R.input_orientation(), K.input_orientation());
  // Every labelled triangle is a boundary triangle of the complex.
  const Eigen::VectorXi ids = locate(R, r.label_blocks[0]);
  for (Index i = 0; i < ids.size(); ++i) EXPECT_TRUE(R.on_boundary(2)[ids[i]]);
}

TEST(Mesh, LabelledElementThatIsNoFaceIsRefused) {
  Mesh m = box(1);
  LabelBlock b;
  b.name = "Edges";
  b.dimension = 1;
  b.simplices.resize(1, 2);
  b.simplices << 0, 7;  // the cube diagonal the Example 42 split does not use
  m.label_blocks.push_back(b);
  m.source = "cube.mesh";
  m.index_base = 1;
  test::expect_input_error([&] { m.complex(); }, {"cube.mesh", "Edges 1 [1 8]", "not a 1-simplex"});
}

TEST(Mesh, BadElementsInAFileAreNamedAsInTheFile) {
  const std::string head =
      "MeshVersionFormatted 2\nDimension 3\nVertices\n5\n0 0 0 0\n1 0 0 0\n0 1 0 0\n0 0 1 0\n1 1 1 0\n";
  const std::string dup = write_temp("dup.mesh", head + "Tetrahedra\n2\n1 2 3 4 0\n4 3 2 1 0\nEnd\n");
  test::expect_input_error([&] { io::read_medit(dup).complex(); },
                           {"dup.mesh", "Tetrahedra 2", "duplicate of Tetrahedra 1"});
  const std::string rep = write_temp("repeat.mesh", head + "Tetrahedra\n2\n1 2 3 4 0\n2 3 5 5 0\nEnd\n");
  test::expect_input_error([&] { io::read_medit(rep).complex(); },
                           {"repeat.mesh", "Tetrahedra 2", "vertex 5 appears twice"});
}

TEST(Mesh, LabelBlockWhoseShapeDisagreesWithItsDimensionIsRefused) {
  Mesh m = box(1);
  LabelBlock b;
  b.name = "Triangles";
  b.dimension = 2;
  b.simplices.resize(1, 2);
  b.simplices << 0, 1;
  m.label_blocks.push_back(b);
  test::expect_input_error([&] { m.complex(); }, {"Triangles", "needs 3 vertices a row, not 2"});
}
