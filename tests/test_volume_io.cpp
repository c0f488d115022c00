// Volume formats: Gmsh .msh (2.2 and 4.1 ASCII) and TetGen .node/.ele/.face
// readers, the VTU writer with cochains. The readers' output is checked
// as Mesh data, then through Mesh::complex() where labels must be faces.
// VTU output is parsed back here with a small ad-hoc XML reader (no XML
// library in the core or the tests).

#include <dec/error.hpp>
#include <dec/examples.hpp>
#include <dec/generators.hpp>
#include <dec/io/gmsh.hpp>
#include <dec/io/mesh_io.hpp>
#include <dec/io/tetgen.hpp>
#include <dec/io/vtu.hpp>

#include "test_support.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <random>
#include <sstream>
#include <typeinfo>
#include <string>
#include <unistd.h>
#include <vector>

namespace {

namespace fs = std::filesystem;
using dec::FileError;
using dec::Mesh;
using namespace dec::test;  // test_support.hpp

// --- files ------------------------------------------------------------------------

// `text` with its line `line` (1-based) replaced by `replacement` (which
// may hold several lines, or be empty to delete the line).
std::string replace_line(const std::string& text, int line, const std::string& replacement) {
  std::istringstream in(text);
  std::string out, current;
  for (int i = 1; std::getline(in, current); ++i) {
    if (i != line) {
      out += current + "\n";
    } else if (!replacement.empty()) {
      out += replacement + "\n";
    }
  }
  return out;
}


// --- the test mesh: two tetrahedra with labelled faces, edge and corner ------

// Node tags 40 10 20 30 50 in this order (gaps, not sorted); tetrahedra
// [10 20 30 40] in physical volume 1 and [20 30 40 50] in 2; triangles
// [10 20 30] (physical 11) and [20 30 50] (12) on the boundary; line
// [10 20] (21); point [10] (31). Lines are numbered as in the comments.
const char* const gmsh22 =
    "$MeshFormat\n"            // 1
    "2.2 0 8\n"                // 2
    "$EndMeshFormat\n"         // 3
    "$PhysicalNames\n"         // 4
    "6\n"                      // 5
    "0 31 \"corner\"\n"        // 6
    "1 21 \"edge\"\n"          // 7
    "2 11 \"bottom face\"\n"   // 8
    "2 12 \"top\"\n"           // 9
    "3 1 \"inner\"\n"          // 10
    "3 2 \"outer\"\n"          // 11
    "$EndPhysicalNames\n"      // 12
    "$Nodes\n"                 // 13
    "5\n"                      // 14
    "40 0 0 1\n"               // 15
    "10 0 0 0\n"               // 16
    "20 1 0 0\n"               // 17
    "30 0 1 0\n"               // 18
    "50 1 1 1\n"               // 19
    "$EndNodes\n"              // 20
    "$Elements\n"              // 21
    "6\n"                      // 22
    "1 15 2 31 1 10\n"         // 23
    "2 1 2 21 1 10 20\n"       // 24
    "3 2 2 11 1 10 20 30\n"    // 25
    "4 2 2 12 2 20 30 50\n"    // 26
    "5 4 2 1 1 10 20 30 40\n"  // 27
    "6 4 2 2 2 20 30 40 50\n"  // 28
    "$EndElements\n"           // 29
    "$NodeData\n"              // 30
    "1\n\"temperature\"\n1\n0.0\n3\n0\n1\n5\n40 1\n10 2\n20 3\n30 4\n50 5\n"
    "$EndNodeData\n";

// The same mesh in 4.1: nodes in three entity blocks (one parametric),
// physical groups through $Entities (surface 3 has none and no elements).
const char* const gmsh41 =
    "$MeshFormat\n"                // 1
    "4.1 0 8\n"                    // 2
    "$EndMeshFormat\n"             // 3
    "$PhysicalNames\n"             // 4
    "6\n"                          // 5
    "0 31 \"corner\"\n"            // 6
    "1 21 \"edge\"\n"              // 7
    "2 11 \"bottom face\"\n"       // 8
    "2 12 \"top\"\n"               // 9
    "3 1 \"inner\"\n"              // 10
    "3 2 \"outer\"\n"              // 11
    "$EndPhysicalNames\n"          // 12
    "$Entities\n"                  // 13
    "1 1 3 2\n"                    // 14
    "1 0 0 0 1 31\n"               // 15
    "1 0 0 0 1 0 0 1 21 2 1 -1\n"  // 16
    "1 0 0 0 1 1 1 1 11 0\n"       // 17
    "2 0 0 0 1 1 1 1 12 0\n"       // 18
    "3 0 0 0 1 1 1 0 0\n"          // 19
    "1 0 0 0 1 1 1 1 1 1 1\n"      // 20
    "2 0 0 0 1 1 1 1 2 2 1 -2\n"   // 21
    "$EndEntities\n"               // 22
    "$Nodes\n"                     // 23
    "3 5 10 50\n"                  // 24
    "0 1 0 2\n"                    // 25
    "40\n"                         // 26
    "10\n"                         // 27
    "0 0 1\n"                      // 28
    "0 0 0\n"                      // 29
    "2 1 1 2\n"                    // 30
    "20\n"                         // 31
    "30\n"                         // 32
    "1 0 0 0.25 0.5\n"             // 33
    "0 1 0 0.75 0.5\n"             // 34
    "3 1 0 1\n"                    // 35
    "50\n"                         // 36
    "1 1 1\n"                      // 37
    "$EndNodes\n"                  // 38
    "$Elements\n"                  // 39
    "6 6 1 6\n"                    // 40
    "0 1 15 1\n"                   // 41
    "1 10\n"                       // 42
    "1 1 1 1\n"                    // 43
    "2 10 20\n"                    // 44
    "2 1 2 1\n"                    // 45
    "3 10 20 30\n"                 // 46
    "2 2 2 1\n"                    // 47
    "4 20 30 50\n"                 // 48
    "3 1 4 1\n"                    // 49
    "5 10 20 30 40\n"              // 50
    "3 2 4 1\n"                    // 51
    "6 20 30 40 50\n"              // 52
    "$EndElements\n"               // 53
    "$Periodic\n0\n$EndPeriodic\n";

Mesh read_gmsh_text(const std::string& text, const std::string& name = "inline.msh") {
  std::istringstream in(text);
  return dec::io::read_gmsh(in, name);
}

// Expects a read of `text` (as a file) to fail with the file's path and
// every part.
::testing::AssertionResult gmsh_fails(const std::string& text, std::vector<std::string> parts,
                                      const std::string& name = "bad.msh") {
  const std::string path = write_temp(name, text);
  parts.insert(parts.begin(), path + ":");
  return throws_file_error([&] { dec::io::read_gmsh(path); }, parts);
}

void expect_two_tetrahedra(const Mesh& mesh) {
  ASSERT_EQ(mesh.vertices.rows(), 5);
  ASSERT_EQ(mesh.vertices.cols(), 3);
  dec::PositionMatrix expected(5, 3);
  expected << 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 1;
  EXPECT_EQ(mesh.vertices, expected);
  Eigen::VectorXi ids(5);
  ids << 40, 10, 20, 30, 50;
  EXPECT_EQ(mesh.vertex_ids, ids);
  dec::IndexMatrix tets(2, 4);
  tets << 1, 2, 3, 0, 2, 3, 0, 4;
  EXPECT_EQ(mesh.simplices, tets);
  EXPECT_EQ(mesh.simplex_labels, Eigen::Vector2i(1, 2));
  EXPECT_EQ(mesh.vertex_labels.size(), 0);
  ASSERT_EQ(mesh.label_blocks.size(), 3u);
  const dec::LabelBlock& points = mesh.label_blocks[0];
  const dec::LabelBlock& lines = mesh.label_blocks[1];
  const dec::LabelBlock& triangles = mesh.label_blocks[2];
  EXPECT_EQ(points.name, "point");
  EXPECT_EQ(points.dimension, 0);
  EXPECT_EQ(points.simplices, dec::IndexMatrix::Constant(1, 1, 1));
  EXPECT_EQ(points.labels, Eigen::VectorXi::Constant(1, 31));
  EXPECT_EQ(lines.name, "line");
  EXPECT_EQ(lines.dimension, 1);
  dec::IndexMatrix line(1, 2);
  line << 1, 2;
  EXPECT_EQ(lines.simplices, line);
  EXPECT_EQ(lines.labels, Eigen::VectorXi::Constant(1, 21));
  EXPECT_EQ(triangles.name, "triangle");
  EXPECT_EQ(triangles.dimension, 2);
  dec::IndexMatrix faces(2, 3);
  faces << 1, 2, 3, 2, 3, 4;
  EXPECT_EQ(triangles.simplices, faces);
  EXPECT_EQ(triangles.labels, Eigen::Vector2i(11, 12));
  const std::map<std::pair<int, int>, std::string> names = {{{0, 31}, "corner"},      {{1, 21}, "edge"},
                                                            {{2, 11}, "bottom face"}, {{2, 12}, "top"},
                                                            {{3, 1}, "inner"},        {{3, 2}, "outer"}};
  EXPECT_EQ(mesh.label_names, names);
  EXPECT_EQ(mesh.element_name, "tetrahedron");
  EXPECT_EQ(mesh.index_base, 1);
  EXPECT_TRUE(mesh.warnings.empty());
  // The labelled elements are faces of the tetrahedra.
  const dec::SimplicialComplex complex = mesh.complex();
  EXPECT_EQ(complex.num_simplices(2), 7);
  EXPECT_EQ(dec::locate(complex, triangles).size(), 2);
}

// --- Gmsh: reading ----------------------------------------------------------------

TEST(GmshRead, Version22GivesNodesElementsPhysicalLabelsAndNames) {
  const Mesh mesh = read_gmsh_text(gmsh22);
  expect_two_tetrahedra(mesh);
  EXPECT_EQ(mesh.source, "inline.msh");
}

TEST(GmshRead, Version41GivesTheSameMeshAs22) {
  const Mesh a = read_gmsh_text(gmsh22);
  const Mesh b = read_gmsh_text(gmsh41);
  expect_two_tetrahedra(b);
  EXPECT_EQ(a.vertices, b.vertices);
  EXPECT_EQ(a.vertex_ids, b.vertex_ids);
  EXPECT_EQ(a.simplices, b.simplices);
  EXPECT_EQ(a.simplex_labels, b.simplex_labels);
  ASSERT_EQ(a.label_blocks.size(), b.label_blocks.size());
  for (std::size_t i = 0; i < a.label_blocks.size(); ++i) {
    EXPECT_EQ(a.label_blocks[i].name, b.label_blocks[i].name);
    EXPECT_EQ(a.label_blocks[i].simplices, b.label_blocks[i].simplices);
    EXPECT_EQ(a.label_blocks[i].labels, b.label_blocks[i].labels);
  }
  EXPECT_EQ(a.label_names, b.label_names);
}

// Windows line ends change nothing.
std::string with_crlf(const std::string& text) {
  std::string out;
  for (char c : text) out += c == '\n' ? std::string("\r\n") : std::string(1, c);
  return out;
}

TEST(GmshRead, WindowsLineEndsReadTheSame) {
  const Mesh mesh = read_gmsh_text(with_crlf(gmsh41));
  expect_two_tetrahedra(mesh);
  EXPECT_EQ(read_gmsh_text(with_crlf(gmsh22)).label_names, mesh.label_names);
}

TEST(GmshRead, FilesAndTheRegistryGiveTheSameMesh) {
  const std::string path = write_temp("two-tets.MSH", gmsh41);
  EXPECT_EQ(dec::io::format_of(path), "gmsh");
  const Mesh mesh = dec::io::read_mesh(path);
  expect_two_tetrahedra(mesh);
  EXPECT_EQ(mesh.source, path);
  EXPECT_EQ(dec::io::read_gmsh(path).simplices, mesh.simplices);
}

TEST(GmshRead, ConsecutiveTagsLeaveVertexIdsEmptyAndNoPhysicalsGiveLabelZero) {
  // 4.1 without $Entities or $PhysicalNames, tags 1..4 in order.
  const std::string text =
      "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n"
      "$Nodes\n1 4 1 4\n3 1 0 4\n1\n2\n3\n4\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n$EndNodes\n"
      "$Elements\n1 1 1 1\n3 1 4 1\n1 1 2 3 4\n$EndElements\n";
  const Mesh mesh = read_gmsh_text(text);
  EXPECT_EQ(mesh.vertex_ids.size(), 0);
  EXPECT_EQ(mesh.simplex_labels, Eigen::VectorXi::Zero(1));
  EXPECT_TRUE(mesh.label_blocks.empty());
  EXPECT_TRUE(mesh.label_names.empty());
  // 2.2 elements without tags: label 0.
  const Mesh old = read_gmsh_text(
      "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n4\n1 0 0 0\n2 1 0 0\n3 0 1 0\n4 0 0 1\n$EndNodes\n"
      "$Elements\n1\n1 4 0 1 2 3 4\n$EndElements\n");
  EXPECT_EQ(old.simplex_labels, Eigen::VectorXi::Zero(1));
  EXPECT_EQ(old.vertex_ids.size(), 0);
}

TEST(GmshRead, SparseLargeTagsAreMapped) {
  // Tags far apart (no dense table) and descending.
  const Mesh mesh = read_gmsh_text(
      "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n4\n2000000000 0 0 0\n70000 1 0 0\n5 0 1 0\n"
      "123456789 0 0 1\n$EndNodes\n$Elements\n1\n9 4 2 7 1 5 123456789 2000000000 70000\n$EndElements\n");
  dec::IndexMatrix tet(1, 4);
  tet << 2, 3, 0, 1;
  EXPECT_EQ(mesh.simplices, tet);
  EXPECT_EQ(mesh.vertex_ids, Eigen::Vector4i(2000000000, 70000, 5, 123456789));
  EXPECT_EQ(mesh.simplex_labels, Eigen::VectorXi::Constant(1, 7));
}

TEST(GmshRead, PlanarMeshKeepsThreeColumnsAndLinesBecomeLabels) {
  // Two triangles in z = 0 with a boundary line: a triangle mesh in R^3.
  const Mesh mesh = read_gmsh_text(
      "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n4\n1 0 0 0\n2 1 0 0\n3 0 1 0\n4 1 1 0\n$EndNodes\n"
      "$Elements\n3\n1 1 2 5 1 1 2\n2 2 2 6 1 1 2 3\n3 2 2 6 1 2 4 3\n$EndElements\n");
  EXPECT_EQ(mesh.vertices.cols(), 3);
  EXPECT_EQ(mesh.vertices.col(2), Eigen::VectorXd::Zero(4));
  EXPECT_EQ(mesh.dimension(), 2);
  EXPECT_EQ(mesh.element_name, "triangle");
  ASSERT_EQ(mesh.label_blocks.size(), 1u);
  EXPECT_EQ(mesh.label_blocks[0].name, "line");
  EXPECT_EQ(mesh.label_blocks[0].labels, Eigen::VectorXi::Constant(1, 5));
  EXPECT_EQ(mesh.complex().ambient_dimension(), 3);
}

TEST(GmshRead, LabelElementThatIsNotAFaceIsRejectedByComplex) {
  // Triangle [10 40 50] is no face of either tetrahedron.
  const Mesh mesh = read_gmsh_text(replace_line(gmsh22, 26, "4 2 2 12 2 10 40 50"));
  dec::test::expect_input_error([&] { mesh.complex(); }, {"inline.msh", "triangle 2", "not a 2-simplex"});
}

// --- Gmsh: bad files --------------------------------------------------------------

TEST(GmshBad, BinaryAndOtherVersionsSayWhatIsSupported) {
  EXPECT_TRUE(gmsh_fails(replace_line(gmsh41, 2, "4.1 1 8"), {":2:", "binary", "re-save as ASCII 4.1 or 2.2"}));
  EXPECT_TRUE(gmsh_fails(replace_line(gmsh41, 2, "4 0 8"), {":2:", "version '4'", "re-save as ASCII 4.1 or 2.2"}));
  EXPECT_TRUE(gmsh_fails(replace_line(gmsh41, 2, "3.0 0 8"), {":2:", "version '3.0'", "ASCII 4.1 and 2.2"}));
  EXPECT_TRUE(gmsh_fails("$NOD\n1\n1 0 0 0\n$ENDNOD\n", {":1:", "version 1", "re-save as ASCII 4.1 or 2.2"}));
}

TEST(GmshBad, NonSimplicialAndHigherOrderElementsNameTheElementAndType) {
  // A hexahedron among the tetrahedra (2.2) and a prism block (4.1).
  EXPECT_TRUE(gmsh_fails(replace_line(gmsh22, 27, "5 5 2 1 1 10 20 30 40 50 10 20 30"),
                         {":27:", "element 5: type 5 (8-node hexahedron): non-simplicial"}));
  EXPECT_TRUE(gmsh_fails(replace_line(replace_line(gmsh41, 51, "3 2 6 1"), 52, "6 20 30 40 50 10 40"),
                         {":52:", "element 6: type 6 (6-node prism)"}));
  // Second order: tet10 and tri6.
  EXPECT_TRUE(gmsh_fails(replace_line(gmsh22, 28, "6 11 2 2 2 20 30 40 50 10 10 10 10 10 10"),
                         {":28:", "element 6: type 11 (10-node second-order tetrahedron): higher-order"}));
  EXPECT_TRUE(gmsh_fails(replace_line(replace_line(gmsh41, 47, "2 2 9 1"), 48, "4 20 30 50 10 10 10"),
                         {":48:", "element 4: type 9 (6-node second-order triangle)"}));
  // A quadrangle with triangles in 2D.
  EXPECT_TRUE(
      gmsh_fails("$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n4\n1 0 0 0\n2 1 0 0\n3 0 1 0\n4 1 1 0\n$EndNodes\n"
                 "$Elements\n2\n7 2 0 1 2 3\n8 3 0 1 2 4 3\n$EndElements\n",
                 {":14:", "element 8: type 3 (4-node quadrangle)"}));
}

TEST(GmshBad, TruncatedFilesAndCountsThatDisagreeNameTheSection) {
  // Cut inside element 5.
  const std::string text22 = gmsh22;
  EXPECT_TRUE(gmsh_fails(text22.substr(0, text22.find("5 4 2 1 1 10 20") + 12),
                         {":27:", "element 5: unexpected end of file in $Elements after 4 of 6 elements"}));
  // Fewer nodes than the count: the end marker where a node belongs.
  EXPECT_TRUE(gmsh_fails(replace_line(gmsh22, 14, "6"),
                         {":20:", "unexpected '$EndNodes' in $Nodes after 5 of 6 nodes (fewer than the count?)"}));
  // More elements than the count.
  EXPECT_TRUE(gmsh_fails(replace_line(gmsh22, 22, "5"),
                         {":28:", "expected $EndElements after 5 elements, found '6' (more data than the count?)"}));
  // 4.1: the header's total disagrees with the blocks.
  EXPECT_TRUE(gmsh_fails(replace_line(gmsh41, 24, "3 6 10 50"),
                         {":24:", "the $Nodes header declares 6 nodes, its blocks hold 5"}));
  EXPECT_TRUE(gmsh_fails(replace_line(gmsh41, 40, "6 5 1 6"),
                         {":51:", "$Elements entity block 6: the blocks hold more elements than the 5"}));
  // A missing end marker of a skipped section.
  const std::string text41 = gmsh41;
  EXPECT_TRUE(gmsh_fails(text41.substr(0, text41.size() - std::strlen("$EndPeriodic\n")),
                         {"unexpected end of file: section '$Periodic' of line 54 has no '$EndPeriodic' marker"}));
}

TEST(GmshBad, UnknownDuplicateOrOutOfRangeValuesNameTheNodeOrElement) {
  EXPECT_TRUE(
      gmsh_fails(replace_line(gmsh22, 27, "5 4 2 1 1 10 20 30 99"), {":27:", "element 5: node 99 is not in $Nodes"}));
  EXPECT_TRUE(gmsh_fails(replace_line(gmsh22, 19, "20 1 1 1"), {":19:", "node 20: tag used twice (first at line 17)"}));
  EXPECT_TRUE(
      gmsh_fails(replace_line(gmsh22, 17, "20 1 nan 0"), {":17:", "node 20: coordinate 'nan' is not a finite number"}));
  EXPECT_TRUE(
      gmsh_fails(replace_line(gmsh22, 17, "20 1 1e999 0"), {":17:", "node 20: coordinate '1e999' is not a finite"}));
  EXPECT_TRUE(gmsh_fails(replace_line(gmsh41, 34, "0 1 inf 0.75 0.5"), {":34:", "node 30: coordinate 'inf'"}));
  EXPECT_TRUE(gmsh_fails(replace_line(gmsh22, 17, "0 1 0 0"), {":17:", "$Nodes entry 3: node tag 0 is not positive"}));
  EXPECT_TRUE(
      gmsh_fails(replace_line(gmsh22, 17, "x 1 0 0"), {":17:", "$Nodes entry 3: node tag 'x' is not an integer"}));
  EXPECT_TRUE(gmsh_fails(replace_line(gmsh22, 17, "3000000000 1 0 0"), {":17:", "node tag 3000000000 is larger than"}));
  EXPECT_TRUE(gmsh_fails(replace_line(gmsh22, 27, "5 4 2 1x 1 10 20 30 40"),
                         {":27:", "element 5: tag '1x' is not an integer"}));
  EXPECT_TRUE(gmsh_fails(replace_line(gmsh22, 14, "-5"), {":14:", "node count -5 is negative"}));
  EXPECT_TRUE(gmsh_fails(replace_line(gmsh22, 8, "2 11 bottom"),
                         {":8:", "physical name 11: the name 'bottom' is not in double quotes"}));
  // 4.1: an element block of an entity missing from $Entities, and of
  // the wrong dimension for its type.
  EXPECT_TRUE(gmsh_fails(replace_line(gmsh41, 51, "3 7 4 1"),
                         {":51:", "$Elements entity block 6: entity 7 of dimension 3 is not in $Entities"}));
  EXPECT_TRUE(gmsh_fails(replace_line(gmsh41, 51, "2 2 4 1"), {":51:", "(tetrahedron) are 3-dimensional"}));
}

TEST(GmshBad, StructureErrorsNameTheFileAndLine) {
  EXPECT_TRUE(gmsh_fails("", {"empty file: not a Gmsh .msh file"}));
  EXPECT_TRUE(gmsh_fails("\x89PNG\r\n\x1a\n\x01\xff garbage", {":1:", "not a Gmsh .msh file: expected $MeshFormat"}));
  EXPECT_TRUE(gmsh_fails(replace_line(gmsh22, 21, "junk\n$Elements"), {":21:", "expected a section such as $Nodes"}));
  // $Elements before $Nodes.
  EXPECT_TRUE(gmsh_fails("$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Elements\n0\n$EndElements\n",
                         {":4:", "$Elements before $Nodes"}));
  EXPECT_TRUE(gmsh_fails("$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n0\n$EndNodes\n$Nodes\n0\n$EndNodes\n",
                         {":7:", "second $Nodes section (first at line 4)"}));
  EXPECT_TRUE(gmsh_fails("$MeshFormat\n4.1 0 8\n$EndMeshFormat\n", {"no $Nodes section"}));
  // Only points: no mesh.
  EXPECT_TRUE(
      gmsh_fails("$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n1\n1 0 0 0\n$EndNodes\n"
                 "$Elements\n1\n1 15 0 1\n$EndElements\n",
                 {"no lines, triangles or tetrahedra: empty mesh"}));
  EXPECT_TRUE(gmsh_fails(replace_line(gmsh41, 13, "$PartitionedEntities\n$EndPartitionedEntities\n$Entities"),
                         {":13:", "partitioned meshes"}));
}

TEST(GmshBad, HugeCountsFailFastWithoutAllocating) {
  const auto start = std::chrono::steady_clock::now();
  EXPECT_TRUE(gmsh_fails(replace_line(gmsh22, 14, "2147483647"), {"after 5 of 2147483647 nodes"}));
  EXPECT_TRUE(gmsh_fails(replace_line(gmsh22, 22, "2147483647"), {"after 6 of 2147483647 elements"}));
  EXPECT_TRUE(gmsh_fails(replace_line(gmsh41, 24, "3 2147483647 10 50"), {"declares 2147483647 nodes"}));
  EXPECT_TRUE(gmsh_fails(replace_line(gmsh41, 25, "0 1 0 2147483647"), {"the blocks hold more nodes"}));
  EXPECT_TRUE(gmsh_fails(replace_line(gmsh22, 14, "99999999999"), {"node count '99999999999' is too large"}));
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 1.0);
}

// --- TetGen -----------------------------------------------------------------------

// The two tetrahedra again, numbered from `base`: node rows 0..4 as the
// Gmsh rows, one attribute and a marker per node, a region attribute per
// tetrahedron (the second written as a real), two marked faces.
struct TetGenTexts {
  std::string node, ele, face;
};

TetGenTexts tetgen_texts(int base) {
  auto i = [base](int v) { return std::to_string(v + base); };
  TetGenTexts t;
  t.node = "# nodes\n5 3 1 1\n" + i(0) + " 0 0 1 0.5 7\n" + i(1) + " 0 0 0 0.5 1\n\n" + i(2) + " 1 0 0 0.5 2\n" + i(3) +
           " 0 1 0 0.5 3  # a comment\n" + i(4) + " 1 1 1 0.5 4\n# Generated by tetgen\n";
  t.ele = "2 4 1\n" + i(0) + " " + i(1) + " " + i(2) + " " + i(3) + " " + i(0) + " 1\n" + i(1) + " " + i(2) + " " +
          i(3) + " " + i(0) + " " + i(4) + " 2.0\n";
  t.face = "2 1\n" + i(0) + " " + i(1) + " " + i(2) + " " + i(3) + " 11\n" + i(1) + " " + i(2) + " " + i(3) + " " +
           i(4) + " 12\n";
  return t;
}

// Writes X.node, X.ele (and X.face unless empty) and returns X.
std::string write_tetgen(const std::string& stem, const TetGenTexts& t) {
  write_temp(stem + ".node", t.node);
  write_temp(stem + ".ele", t.ele);
  fs::remove(temp_path(stem + ".face"));
  if (!t.face.empty()) write_temp(stem + ".face", t.face);
  return temp_path(stem);
}

void expect_tetgen_mesh(const Mesh& mesh, int base) {
  const Mesh gmsh = read_gmsh_text(gmsh22);
  EXPECT_EQ(mesh.vertices, gmsh.vertices);
  EXPECT_EQ(mesh.simplices, gmsh.simplices);
  EXPECT_EQ(mesh.vertex_labels, (Eigen::VectorXi(5) << 7, 1, 2, 3, 4).finished());
  EXPECT_EQ(mesh.simplex_labels, Eigen::Vector2i(1, 2));
  EXPECT_EQ(mesh.vertex_ids.size(), 0);
  ASSERT_EQ(mesh.label_blocks.size(), 1u);
  EXPECT_EQ(mesh.label_blocks[0].name, "face");
  EXPECT_EQ(mesh.label_blocks[0].dimension, 2);
  EXPECT_EQ(mesh.label_blocks[0].simplices, gmsh.label_blocks[2].simplices);
  EXPECT_EQ(mesh.label_blocks[0].labels, Eigen::Vector2i(11, 12));
  EXPECT_EQ(mesh.index_base, base);
  EXPECT_EQ(mesh.element_name, "tetrahedron");
  EXPECT_NO_THROW(mesh.complex());
}

TEST(TetGenRead, BaseZeroAndOneGiveTheSameMeshWithMarkersRegionsAndFaces) {
  for (int base : {0, 1}) {
    SCOPED_TRACE(base);
    const std::string stem = write_tetgen("two-tets-" + std::to_string(base), tetgen_texts(base));
    expect_tetgen_mesh(dec::io::read_tetgen(stem + ".node"), base);
    const Mesh from_ele = dec::io::read_tetgen(stem + ".ele");
    expect_tetgen_mesh(from_ele, base);
    EXPECT_EQ(from_ele.source, stem + ".ele");
    EXPECT_EQ(dec::io::format_of(stem + ".node"), "tetgen");
    expect_tetgen_mesh(dec::io::read_mesh(stem + ".ele"), base);
  }
}

TEST(TetGenRead, WindowsLineEndsReadTheSame) {
  const TetGenTexts t = tetgen_texts(1);
  std::istringstream node(with_crlf(t.node)), ele(with_crlf(t.ele)), face(with_crlf(t.face));
  expect_tetgen_mesh(dec::io::read_tetgen(node, ele, "crlf", &face), 1);
}

TEST(TetGenRead, WithoutFaceFileOrAttributesLabelsAreEmpty) {
  TetGenTexts t = tetgen_texts(1);
  t.node = "5 3\n1 0 0 1\n2 0 0 0\n3 1 0 0\n4 0 1 0\n5 1 1 1\n";
  t.ele = "2 4\n1 2 3 4 1\n2 3 4 1 5\n";
  t.face.clear();
  const Mesh mesh = dec::io::read_tetgen(write_tetgen("plain", t) + ".ele");
  EXPECT_EQ(mesh.vertex_labels.size(), 0);
  EXPECT_EQ(mesh.simplex_labels.size(), 0);
  EXPECT_TRUE(mesh.label_blocks.empty());
  EXPECT_EQ(mesh.simplices.rows(), 2);
}

TEST(TetGenRead, StreamsFacesWithNeighboursAndTriangle2D) {
  TetGenTexts t = tetgen_texts(0);
  t.face = "2 0\n0 1 2 3 0 -1\n1 2 3 4 1 -1\n";  // -nn: adjacent tetrahedra, no markers
  std::istringstream node(t.node), ele(t.ele), face(t.face);
  const Mesh mesh = dec::io::read_tetgen(node, ele, "streams", &face);
  ASSERT_EQ(mesh.label_blocks.size(), 1u);
  EXPECT_EQ(mesh.label_blocks[0].labels.size(), 0);
  EXPECT_EQ(mesh.source, "streams.ele");
  // Triangle's 2D files.
  std::istringstream node2("4 2 0 1\n1 0 0 5\n2 1 0 5\n3 0 1 5\n4 1 1 6\n"), ele2("2 3 1\n1 1 2 3 3\n2 2 4 3 4\n");
  const Mesh planar = dec::io::read_tetgen(node2, ele2, "square");
  EXPECT_EQ(planar.vertices.cols(), 2);
  EXPECT_EQ(planar.element_name, "triangle");
  EXPECT_EQ(planar.simplex_labels, Eigen::Vector2i(3, 4));
  EXPECT_NO_THROW(planar.complex());
}

// Expects reading X.ele with one file replaced by `text` to fail naming
// that file, and every part.
::testing::AssertionResult tetgen_fails(const std::string& which, const std::string& text,
                                        std::vector<std::string> parts) {
  TetGenTexts t = tetgen_texts(1);
  (which == "node" ? t.node : which == "ele" ? t.ele : t.face) = text;
  const std::string stem = write_tetgen("bad", t);
  parts.insert(parts.begin(), stem + "." + which + ":");
  return throws_file_error([&] { dec::io::read_tetgen(stem + ".ele"); }, parts);
}

TEST(TetGenBad, EveryErrorNamesTheFileLineElementAndReason) {
  const TetGenTexts good = tetgen_texts(1);
  // .node (lines: 1 comment, 2 header, 3-4 nodes, 5 blank, 6-8 nodes)
  EXPECT_TRUE(tetgen_fails("node", replace_line(good.node, 4, "2 0 nan 0 0.5 1"),
                           {":4:", "node 2: coordinate 'nan' is not a finite number"}));
  EXPECT_TRUE(tetgen_fails("node", replace_line(good.node, 4, "3 0 0 0 0.5 1"),
                           {":4:", "node 2: index '3' out of order: records are numbered consecutively from 1"}));
  EXPECT_TRUE(tetgen_fails("node", replace_line(good.node, 3, "2 0 0 1 0.5 7"),
                           {":3:", "first node: index '2' must be 0 or 1"}));
  EXPECT_TRUE(tetgen_fails(
      "node", replace_line(good.node, 4, "2 0 0 0 0.5"),
      {":4:",
       "node 2: the record ends after 5 fields, the header declares 6 (index, 3 coordinates, 1 attribute, a marker)"}));
  EXPECT_TRUE(tetgen_fails("node", replace_line(good.node, 4, "2 0 0 0 0.5 1 9"),
                           {":4:", "node 2: unexpected '9' after the 6 fields"}));
  EXPECT_TRUE(tetgen_fails("node", replace_line(good.node, 2, "6 3 1 1"),
                           {":8:", "unexpected end of file after 5 of 6 nodes"}));
  EXPECT_TRUE(tetgen_fails("node", replace_line(good.node, 2, "4 3 1 1"),
                           {":8:", "unexpected '5' after the 4 nodes the header declares"}));
  EXPECT_TRUE(tetgen_fails("node", replace_line(good.node, 2, "5 4 1 1"), {":2:", "dimension 4 is not supported"}));
  EXPECT_TRUE(tetgen_fails("node", "", {"empty file: expected the header"}));
  EXPECT_TRUE(tetgen_fails("node", "\x89PNG\r\n\x1a\n", {":1:", "header number '?PNG' is not an integer"}));
  // .ele (lines: 1 header, 2-3 tetrahedra)
  EXPECT_TRUE(tetgen_fails("ele", replace_line(good.ele, 1, "2 10 1"),
                           {":1:", "second-order elements (10 nodes per tetrahedron) are not supported"}));
  EXPECT_TRUE(
      tetgen_fails("ele", replace_line(good.ele, 1, "2 5 1"), {":1:", "nodes per element 5: a tetrahedron has 4"}));
  EXPECT_TRUE(tetgen_fails("ele", replace_line(good.ele, 3, "2 3 4 1 9 2"),
                           {":3:", "tetrahedron 2: node '9' out of range 1..5"}));
  EXPECT_TRUE(tetgen_fails("ele", replace_line(good.ele, 3, "2 3 4 1 5 1.5"),
                           {":3:", "tetrahedron 2: region attribute '1.5' is not an integer"}));
  EXPECT_TRUE(
      tetgen_fails("ele", replace_line(good.ele, 3, "3 3 4 1 5 2"), {":3:", "tetrahedron 2: index '3' out of order"}));
  EXPECT_TRUE(tetgen_fails("ele", "0 4 0\n", {"no tetrahedra: empty mesh"}));
  // .face
  EXPECT_TRUE(
      tetgen_fails("face", replace_line(good.face, 2, "1 1 2 0 11"), {":2:", "face 1: node '0' out of range 1..5"}));
  EXPECT_TRUE(tetgen_fails("face", replace_line(good.face, 2, "1 1 2 3 11 0"),
                           {":2:", "face 1: the record ends after 6 fields"}));
  EXPECT_TRUE(tetgen_fails("face", replace_line(good.face, 1, "2 2"), {":1:", "marker flag 2 is not 0 or 1"}));
}

TEST(TetGenBad, MissingFilesAndWrongExtensionsAreNamed) {
  const std::string stem = write_tetgen("lonely", tetgen_texts(0));
  fs::remove(stem + ".ele");
  EXPECT_TRUE(throws_file_error([&] { dec::io::read_tetgen(stem + ".node"); }, {"cannot open '" + stem + ".ele'"}));
  EXPECT_TRUE(throws_file_error([&] { dec::io::read_tetgen(stem + ".face"); }, {stem + ".face", "X.node or X.ele"}));
}

TEST(TetGenBad, FaceThatIsNotATriangleOfTheMeshIsRejectedByComplex) {
  TetGenTexts t = tetgen_texts(1);
  t.face = "1 1\n1 1 2 5 11\n";
  const Mesh mesh = dec::io::read_tetgen(write_tetgen("not-a-face", t) + ".ele");
  dec::test::expect_input_error([&] { mesh.complex(); }, {"not-a-face.ele", "face 1 [1 2 5]", "not a 2-simplex"});
}

// --- files in meshes/bad ------------------------------------------------------------

TEST(BadVolumeFiles, EachIsRejectedWithItsNameLineElementAndReason) {
  const std::map<std::string, std::string> reasons = {
      {"bad-binary.msh", ":2: binary .msh files (file-type 1) are not supported: re-save as ASCII 4.1 or 2.2"},
      {"bad-hexahedron.msh", ":19: element 2: type 5 (8-node hexahedron): non-simplicial"},
      {"bad-truncated.msh", ":22: element 2: unexpected end of file in $Elements after 1 of 2 elements"},
      {"bad-node-tag.msh", ":13: element 1: node 4 is not in $Nodes"},
      {"bad-nan-coordinate.node", ":4: node 2: coordinate 'nan' is not a finite number"},
  };
  int files = 0;
  for (const auto& entry : fs::directory_iterator(DEC_SOURCE_DIR "/meshes/bad")) {
    const std::string extension = entry.path().extension().string();
    if (extension != ".msh" && extension != ".node") continue;
    ++files;
    const std::string path = entry.path().string();
    const auto reason = reasons.find(entry.path().filename().string());
    EXPECT_TRUE(
        throws_file_error([&] { dec::io::read_mesh(path); }, {path + (reason != reasons.end() ? reason->second : ":")}))
        << path;
  }
  EXPECT_GE(files, static_cast<int>(reasons.size()));
}

// --- robustness: truncation and corruption ------------------------------------

int variants_read = 0;

// Runs `read` on `text`; anything but success or an InputError fails.
void expect_clean(const std::function<Mesh(const std::string&)>& read, const std::string& text, const char* what,
                  std::size_t variant) {
  ++variants_read;
  try {
    const Mesh mesh = read(text);
    (void)mesh.complex();
  } catch (const dec::InputError&) {
  } catch (const std::exception& e) {
    ADD_FAILURE() << what << " variant " << variant << ": " << typeid(e).name() << ": " << e.what();
  }
}

// Every prefix of `text`, then random corruptions: byte changes (to
// digits, signs, '$', whitespace or any byte), deleted and repeated lines.
void torture(const std::function<Mesh(const std::string&)>& read, const std::string& text, const char* what,
             int corruptions, std::mt19937& rng) {
  for (std::size_t n = 0; n < text.size(); ++n) expect_clean(read, text.substr(0, n), what, n);
  const std::string alphabet = "0123456789-+.eE$ \n\t#\"x";
  for (int c = 0; c < corruptions; ++c) {
    std::string t = text;
    const int edits = 1 + static_cast<int>(rng() % 3);
    for (int e = 0; e < edits; ++e) {
      const std::size_t at = rng() % t.size();
      switch (rng() % 4) {
        case 0:
          t[at] = static_cast<char>(rng() % 256);
          break;
        case 1:
          t[at] = alphabet[rng() % alphabet.size()];
          break;
        case 2: {  // delete the line around `at`
          const std::size_t begin = t.rfind('\n', at) == std::string::npos ? 0 : t.rfind('\n', at) + 1;
          const std::size_t end = t.find('\n', at);
          t.erase(begin, end == std::string::npos ? std::string::npos : end - begin + 1);
          break;
        }
        default: {  // repeat it
          const std::size_t begin = t.rfind('\n', at) == std::string::npos ? 0 : t.rfind('\n', at) + 1;
          const std::size_t end = t.find('\n', at);
          t.insert(begin, t.substr(begin, end == std::string::npos ? std::string::npos : end - begin + 1));
        }
      }
      if (t.empty()) break;
    }
    expect_clean(read, t, what, text.size() + static_cast<std::size_t>(c));
  }
}

TEST(VolumeReadersRobustness, TruncatedAndCorruptedFilesOnlyThrowInputErrors) {
  const auto start = std::chrono::steady_clock::now();
  std::mt19937 rng(20261213);
  const auto gmsh = [](const std::string& text) { return read_gmsh_text(text, "fuzz.msh"); };
  torture(gmsh, gmsh22, "gmsh 2.2", 3000, rng);
  torture(gmsh, gmsh41, "gmsh 4.1", 3000, rng);
  const TetGenTexts good = tetgen_texts(0);
  for (int which = 0; which < 3; ++which) {
    const auto tetgen = [&](const std::string& text) {
      std::istringstream node(which == 0 ? text : good.node), ele(which == 1 ? text : good.ele),
          face(which == 2 ? text : good.face);
      return dec::io::read_tetgen(node, ele, "fuzz", &face);
    };
    torture(tetgen, which == 0 ? good.node : which == 1 ? good.ele : good.face, "tetgen", 1500, rng);
  }
  EXPECT_GE(variants_read, 11000);  // every prefix and 10,500 corruptions
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 5.0);
}

// --- VTU: an ad-hoc reader for what we write --------------------------------

struct XmlTag {
  std::string name;
  std::map<std::string, std::string> attributes;
  std::string path;  // enclosing tags, e.g. "VTKFile/UnstructuredGrid/Piece/Points"
  std::string text;  // character data (ascii DataArrays)
};

struct VtuFile {
  std::vector<XmlTag> tags;                           // every element, in order
  std::map<std::string, std::vector<double>> arrays;  // by "Section/Name", decoded
  std::string error;                                  // empty when well-formed
};

std::map<std::string, std::string> parse_attributes(const std::string& s) {
  std::map<std::string, std::string> attributes;
  std::size_t i = 0;
  while (true) {
    const std::size_t eq = s.find("=\"", i);
    if (eq == std::string::npos) break;
    std::size_t key_begin = s.rfind(' ', eq);
    key_begin = key_begin == std::string::npos ? 0 : key_begin + 1;
    const std::size_t close = s.find('"', eq + 2);
    attributes[s.substr(key_begin, eq - key_begin)] = s.substr(eq + 2, close - eq - 2);
    i = close + 1;
  }
  return attributes;
}

template <class T>
void append_values(std::vector<double>& out, const char* data, std::uint64_t bytes) {
  for (std::uint64_t i = 0; i + sizeof(T) <= bytes; i += sizeof(T)) {
    T v;
    std::memcpy(&v, data + i, sizeof(T));
    out.push_back(static_cast<double>(v));
  }
}

// Parses the XML structure (balanced tags, attributes, text) up to the
// appended data, then decodes every DataArray (ascii text or appended
// raw blocks with UInt64 headers), checking that the blocks tile the data.
VtuFile parse_vtu(const std::string& content) {
  VtuFile file;
  const std::size_t appended_at = content.find("<AppendedData");
  const std::string xml = content.substr(0, appended_at);
  std::vector<std::string> stack;
  std::size_t i = xml.find("?>");
  if (xml.rfind("<?xml", 0) != 0 || i == std::string::npos) return {{}, {}, "no XML declaration"};
  i += 2;
  while ((i = xml.find('<', i)) != std::string::npos) {
    const std::size_t end = xml.find('>', i);
    if (end == std::string::npos) return {{}, {}, "unclosed tag"};
    const std::string inner = xml.substr(i + 1, end - i - 1);
    if (inner[0] == '/') {
      if (stack.empty() || stack.back() != inner.substr(1)) return {{}, {}, "mismatched </" + inner.substr(1) + ">"};
      stack.pop_back();
    } else {
      XmlTag tag;
      const bool empty = inner.back() == '/';
      tag.name = inner.substr(0, inner.find_first_of(" /"));
      tag.attributes = parse_attributes(inner);
      for (const std::string& s : stack) tag.path += (tag.path.empty() ? "" : "/") + s;
      if (!empty) {
        stack.push_back(tag.name);
        const std::size_t next = xml.find('<', end);
        tag.text = xml.substr(end + 1, next - end - 1);
      }
      file.tags.push_back(tag);
    }
    i = end + 1;
  }
  if (appended_at == std::string::npos) {
    if (!stack.empty()) return {{}, {}, "unclosed <" + stack.back() + ">"};
  } else {
    if (stack != std::vector<std::string>{"VTKFile"}) return {{}, {}, "AppendedData not directly in VTKFile"};
  }
  // Appended data: '_' then the blocks.
  std::size_t data_begin = 0, data_end = 0;
  if (appended_at != std::string::npos) {
    data_begin = content.find('_', appended_at) + 1;
    data_end = content.rfind("\n  </AppendedData>");
    const std::string raw = "<AppendedData encoding=\"raw\">";
    if (content.compare(appended_at, raw.size(), raw) != 0) return {{}, {}, "not raw"};
  }
  std::uint64_t expected_offset = 0;
  for (const XmlTag& tag : file.tags) {
    if (tag.name != "DataArray") continue;
    const std::string section = tag.path.substr(tag.path.rfind('/') + 1);
    std::vector<double>& values = file.arrays[section + "/" + tag.attributes.at("Name")];
    const std::string type = tag.attributes.at("type");
    if (tag.attributes.at("format") == "ascii") {
      std::istringstream in(tag.text);
      std::string token;
      while (in >> token) values.push_back(std::strtod(token.c_str(), nullptr));
      continue;
    }
    const std::uint64_t offset = std::stoull(tag.attributes.at("offset"));
    if (offset != expected_offset) return {{}, {}, "appended blocks do not follow each other"};
    std::uint64_t bytes = 0;
    std::memcpy(&bytes, content.data() + data_begin + offset, sizeof bytes);
    const char* data = content.data() + data_begin + offset + sizeof bytes;
    if (type == "Float64") append_values<double>(values, data, bytes);
    if (type == "Int64") append_values<std::int64_t>(values, data, bytes);
    if (type == "Int32") append_values<std::int32_t>(values, data, bytes);
    if (type == "UInt8") append_values<std::uint8_t>(values, data, bytes);
    expected_offset += sizeof bytes + bytes;
  }
  if (appended_at != std::string::npos && data_begin + expected_offset != data_end) {
    return {{}, {}, "appended data size disagrees with the blocks"};
  }
  return file;
}

const XmlTag* find_tag(const VtuFile& file, const std::string& name) {
  for (const XmlTag& tag : file.tags)
    if (tag.name == name) return &tag;
  return nullptr;
}

// The box with labels and one field per degree; the field values are
// chosen to need all 17 digits.
struct VtuCase {
  Mesh mesh;
  dec::io::WriteOptions options;
};

VtuCase box_case() {
  VtuCase c;
  c.mesh = dec::box(1);
  const Eigen::Index V = c.mesh.vertices.rows(), T = c.mesh.simplices.rows();
  c.mesh.simplex_labels = Eigen::VectorXi::LinSpaced(T, 10, 10 + static_cast<int>(T) - 1);
  c.mesh.vertex_labels = Eigen::VectorXi::LinSpaced(V, -1, static_cast<int>(V) - 2);
  const dec::SimplicialComplex complex = c.mesh.complex();
  for (int k = 0; k <= 3; ++k) {
    Eigen::VectorXd values(complex.num_simplices(k));
    for (Eigen::Index i = 0; i < values.size(); ++i) values[i] = (i + 1) / 3.0 + k * 1e-12;
    c.options.fields.push_back({"form" + std::to_string(k), k, values});
  }
  return c;
}

std::vector<double> as_doubles(const Eigen::VectorXd& v) { return {v.data(), v.data() + v.size()}; }

void check_box_output(const std::string& path, const VtuCase& c, bool binary) {
  const dec::SimplicialComplex complex = c.mesh.complex();
  const VtuFile main = parse_vtu(read_whole(path));
  ASSERT_EQ(main.error, "");
  const XmlTag* root = find_tag(main, "VTKFile");
  ASSERT_NE(root, nullptr);
  EXPECT_EQ(root->attributes.at("type"), "UnstructuredGrid");
  EXPECT_EQ(root->attributes.at("header_type"), "UInt64");
  const XmlTag* piece = find_tag(main, "Piece");
  ASSERT_NE(piece, nullptr);
  EXPECT_EQ(piece->path, "VTKFile/UnstructuredGrid");
  EXPECT_EQ(piece->attributes.at("NumberOfPoints"), "8");
  EXPECT_EQ(piece->attributes.at("NumberOfCells"), "6");
  for (const XmlTag& tag : main.tags) {
    if (tag.name == "DataArray") {
      EXPECT_EQ(tag.attributes.at("format"), binary ? "appended" : "ascii");
    }
  }
  // Points (3D already), connectivity, offsets, types.
  std::vector<double> points, connectivity, offsets;
  for (Eigen::Index r = 0; r < 8; ++r)
    for (int a = 0; a < 3; ++a) points.push_back(c.mesh.vertices(r, a));
  for (Eigen::Index t = 0; t < 6; ++t) {
    for (int j = 0; j < 4; ++j) connectivity.push_back(c.mesh.simplices(t, j));
    offsets.push_back(4.0 * (t + 1));
  }
  EXPECT_EQ(main.arrays.at("Points/Points"), points);
  EXPECT_EQ(main.arrays.at("Cells/connectivity"), connectivity);
  EXPECT_EQ(main.arrays.at("Cells/offsets"), offsets);
  EXPECT_EQ(main.arrays.at("Cells/types"), std::vector<double>(6, 10.0));
  // Labels and the fields of degrees 0 and 3, bit-exact (17 digits).
  std::vector<double> labels(c.mesh.simplex_labels.data(), c.mesh.simplex_labels.data() + 6);
  EXPECT_EQ(main.arrays.at("CellData/label"), labels);
  std::vector<double> vertex_labels(c.mesh.vertex_labels.data(), c.mesh.vertex_labels.data() + 8);
  EXPECT_EQ(main.arrays.at("PointData/vertex_label"), vertex_labels);
  EXPECT_EQ(main.arrays.at("PointData/form0"), as_doubles(c.options.fields[0].values));
  EXPECT_EQ(main.arrays.at("CellData/form3"), as_doubles(c.options.fields[3].values));
  EXPECT_EQ(main.arrays.count("CellData/form1"), 0u);
  // The 1- and 2-forms: the complex's edges and triangles as cells.
  for (int k = 1; k <= 2; ++k) {
    SCOPED_TRACE(k);
    const VtuFile side = parse_vtu(read_whole(dec::io::vtu_form_path(path, k)));
    ASSERT_EQ(side.error, "");
    const auto simplices = complex.simplices(k);
    EXPECT_EQ(find_tag(side, "Piece")->attributes.at("NumberOfCells"), std::to_string(simplices.rows()));
    std::vector<double> cells;
    for (Eigen::Index i = 0; i < simplices.rows(); ++i)
      for (int j = 0; j <= k; ++j) cells.push_back(complex.input_vertex()[simplices(i, j)]);
    EXPECT_EQ(side.arrays.at("Cells/connectivity"), cells);
    EXPECT_EQ(side.arrays.at("Cells/types"), std::vector<double>(simplices.rows(), k == 1 ? 3.0 : 5.0));
    EXPECT_EQ(side.arrays.at("Points/Points"), points);
    EXPECT_EQ(side.arrays.at("CellData/form" + std::to_string(k)), as_doubles(c.options.fields[k].values));
    EXPECT_EQ(side.arrays.size(), 5u);  // Points, 3 cell arrays, the field
  }
}

TEST(VtuWrite, AsciiHoldsCountsConnectivityLabelsAndFieldsByDegree) {
  const VtuCase c = box_case();
  const std::string path = temp_path("box.vtu");
  const std::vector<std::string> written = dec::io::write_vtu(path, c.mesh, c.options);
  const std::string stem = temp_path("box");
  EXPECT_EQ(written, (std::vector<std::string>{path, stem + ".1-forms.vtu", stem + ".2-forms.vtu", stem + ".vtm"}));
  check_box_output(path, c, false);
  // The collection names the three files, relative to itself.
  const VtuFile vtm = parse_vtu(read_whole(stem + ".vtm"));
  ASSERT_EQ(vtm.error, "");
  std::vector<std::string> files;
  for (const XmlTag& tag : vtm.tags)
    if (tag.name == "DataSet") files.push_back(tag.attributes.at("file"));
  EXPECT_EQ(files, (std::vector<std::string>{"box.vtu", "box.1-forms.vtu", "box.2-forms.vtu"}));
  EXPECT_EQ(find_tag(vtm, "VTKFile")->attributes.at("type"), "vtkMultiBlockDataSet");
}

TEST(VtuWrite, BinaryAppendedHoldsTheSameArrays) {
  VtuCase c = box_case();
  c.options.binary = true;
  const std::string path = temp_path("box-binary.vtu");
  dec::io::write_vtu(path, c.mesh, c.options);
  check_box_output(path, c, true);
  const std::string ascii_path = temp_path("box-ascii.vtu");
  c.options.binary = false;
  dec::io::write_vtu(ascii_path, c.mesh, c.options);
  EXPECT_EQ(parse_vtu(read_whole(path)).arrays, parse_vtu(read_whole(ascii_path)).arrays);
}

TEST(VtuWrite, UnusedRowsGetNaNAndPlanarPointsArePadded) {
  // regular_plane(1) in 2D with an extra unused row in the middle.
  Mesh mesh = dec::regular_plane(1, dec::PlaneLattice::right);
  const Eigen::Index V = mesh.vertices.rows();
  dec::PositionMatrix vertices(V + 1, 2);
  vertices << mesh.vertices.topRows(2), Eigen::RowVector2d(9, 9), mesh.vertices.bottomRows(V - 2);
  for (Eigen::Index t = 0; t < mesh.simplices.rows(); ++t)
    for (int j = 0; j < 3; ++j)
      if (mesh.simplices(t, j) >= 2) ++mesh.simplices(t, j);
  mesh.vertices = vertices;
  dec::io::WriteOptions options;
  options.fields.push_back({"f", 0, Eigen::VectorXd::LinSpaced(V, 1, static_cast<double>(V))});
  const std::string path = temp_path("plane.vtu");
  dec::io::write_mesh(path, mesh, options);  // through the registry
  const VtuFile file = parse_vtu(read_whole(path));
  ASSERT_EQ(file.error, "");
  const std::vector<double>& f = file.arrays.at("PointData/f");
  ASSERT_EQ(f.size(), static_cast<std::size_t>(V + 1));
  EXPECT_EQ(f[0], 1);
  EXPECT_EQ(f[1], 2);
  EXPECT_TRUE(std::isnan(f[2]));
  EXPECT_EQ(f[3], 3);
  const std::vector<double>& points = file.arrays.at("Points/Points");
  EXPECT_EQ(points[3 * 2], 9);
  for (Eigen::Index r = 0; r <= V; ++r) EXPECT_EQ(points[3 * r + 2], 0.0);
  EXPECT_EQ(file.arrays.at("Cells/types"), std::vector<double>(mesh.simplices.rows(), 5.0));
  EXPECT_FALSE(fs::exists(temp_path("plane.vtm")));  // no k-form files, no collection
}

TEST(VtuWrite, BadFieldsAreRefusedBeforeAnythingIsWritten) {
  const VtuCase good = box_case();
  const std::string path = temp_path("refused.vtu");
  const auto refused = [&](const dec::io::WriteOptions& options, const std::vector<std::string>& parts) {
    fs::remove(path);
    fs::remove(dec::io::vtu_form_path(path, 1));
    std::vector<std::string> all = parts;
    all.insert(all.begin(), path + ": ");
    EXPECT_TRUE(throws_file_error([&] { dec::io::write_vtu(path, good.mesh, options); }, all));
    EXPECT_FALSE(fs::exists(path));
    EXPECT_FALSE(fs::exists(dec::io::vtu_form_path(path, 1)));
  };
  dec::io::WriteOptions options = good.options;
  options.fields[2].values.resize(3);
  const dec::Index triangles = good.mesh.complex().num_simplices(2);
  refused(options, {"field 'form2' of degree 2 has 3 values; expected " + std::to_string(triangles) +
                    " (one per triangle of the complex)"});
  options = good.options;
  options.fields[0].values.resize(7);
  refused(options, {"field 'form0' of degree 0 has 7 values; expected 8 (one per vertex"});
  options = good.options;
  options.fields[1].degree = 4;
  refused(options, {"field 'form1' has degree 4; the mesh is 3-dimensional"});
  options = good.options;
  options.fields[3].name = "label";
  refused(options, {"two arrays named 'label' in the CellData"});
  options = good.options;
  options.fields.push_back({"form1", 1, good.options.fields[1].values});
  refused(options, {"two arrays named 'form1' in the CellData of refused.1-forms.vtu"});
  options = good.options;
  options.fields[1].name = "";
  refused(options, {"a field has an empty name"});
  // A mesh that makes no complex (a repeated vertex) cannot carry fields.
  VtuCase broken = box_case();
  broken.mesh.simplices(0, 1) = broken.mesh.simplices(0, 0);
  fs::remove(path);
  EXPECT_TRUE(throws_file_error([&] { dec::io::write_vtu(path, broken.mesh, broken.options); },
                                {path + ": the fields need the mesh's complex"}));
  EXPECT_FALSE(fs::exists(path));
}

TEST(VtuWrite, MeshesVtuCannotHoldAreRefused) {
  Mesh mesh = dec::box(1);
  const std::string path = temp_path("refused-mesh.vtu");
  Mesh four_d = dec::kuhn_grid(4, 1);
  EXPECT_TRUE(
      throws_file_error([&] { dec::io::write_vtu(path, four_d); }, {path, "points of 1 to 3 coordinates, not 4"}));
  Mesh bad_index = mesh;
  bad_index.simplices(2, 3) = 99;
  EXPECT_TRUE(
      throws_file_error([&] { dec::io::write_vtu(path, bad_index); }, {path, "vertex 99 is not a row of the 8"}));
  Mesh bad_labels = mesh;
  bad_labels.simplex_labels = Eigen::VectorXi::Zero(2);
  EXPECT_TRUE(throws_file_error([&] { dec::io::write_vtu(path, bad_labels); }, {path, "2 simplex labels for 6"}));
  EXPECT_FALSE(fs::exists(path));
  // Without fields no complex is needed: just the mesh.
  const std::vector<std::string> written = dec::io::write_vtu(path, mesh);
  EXPECT_EQ(written, std::vector<std::string>{path});
  const VtuFile file = parse_vtu(read_whole(path));
  ASSERT_EQ(file.error, "");
  EXPECT_EQ(file.arrays.count("CellData/label"), 0u);
  EXPECT_EQ(file.arrays.at("Cells/types"), std::vector<double>(6, 10.0));
}

TEST(VtuWrite, ReadGmshThenWriteVtuKeepsLabelsAndNames) {
  const Mesh mesh = read_gmsh_text(gmsh41);
  const std::string path = temp_path("from-gmsh.vtu");
  dec::io::write_vtu(path, mesh);
  const VtuFile file = parse_vtu(read_whole(path));
  ASSERT_EQ(file.error, "");
  EXPECT_EQ(file.arrays.at("CellData/label"), (std::vector<double>{1, 2}));
  EXPECT_EQ(file.arrays.at("Cells/connectivity"), (std::vector<double>{1, 2, 3, 0, 2, 3, 0, 4}));
  EXPECT_EQ(dec::io::vtu_form_path("a/out.VTU", 2), "a/out.2-forms.vtu");
  EXPECT_EQ(dec::io::vtu_form_path("out", 1), "out.1-forms.vtu");
}

}  // namespace

namespace {

// Messages of Mesh::complex() and locate() name vertices by the file's
// node tags when the file numbers with gaps.
TEST(GmshMessages, ComplexErrorsNameNodeTags) {
  dec::Mesh mesh;
  mesh.vertices = Eigen::MatrixXd::Zero(4, 3);
  mesh.vertices.row(1) << 1, 0, 0;
  mesh.vertices.row(2) << 0, 1, 0;
  mesh.vertices.row(3) << 0, 0, 1;
  mesh.simplices.resize(1, 4);
  mesh.simplices << 0, 1, 2, 2;  // vertex row 2 twice
  mesh.vertex_ids = (Eigen::VectorXi(4) << 10, 20, 30, 40).finished();
  mesh.index_base = 1;
  mesh.source = "gaps.msh";
  dec::test::expect_input_error([&] { mesh.complex(); }, {"gaps.msh", "vertex 30 appears twice"});
  mesh.simplices << 0, 1, 2, 3;
  dec::LabelBlock block;
  block.name = "triangle";
  block.dimension = 2;
  block.simplices.resize(1, 3);
  block.simplices << 0, 1, 1;
  mesh.label_blocks.push_back(block);
  dec::test::expect_input_error([&] { mesh.complex(); }, {"gaps.msh", "[10 20 20]"});
}

}  // namespace
