// OBJ, OFF, PLY and STL readers and writers (lib/include/dec/io/surface.hpp).
// Readers are checked on small inline texts and on files written to a temp
// directory; every bad input must give one FileError naming the file, the
// element and the reason; round trips must give the same doubles bit for bit.

#include <dec/error.hpp>
#include <dec/examples.hpp>
#include <dec/io/mesh_io.hpp>
#include <dec/io/surface.hpp>

#include "test_support.hpp"

#include <Eigen/Geometry>

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <optional>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <typeinfo>
#include <vector>

#include <sys/stat.h>

namespace {

using dec::FileError;
using dec::Mesh;
using namespace dec::test;  // test_support.hpp
using dec::io::ReadOptions;
using dec::io::WriteOptions;

using TextReader = Mesh (*)(std::string_view, const std::string&, const ReadOptions&);

// Reads `text` as the file `name` with `reader` and expects FileError with
// `parts` and the name.
::testing::AssertionResult read_fails(TextReader reader, const std::string& name, const std::string& text,
                                      std::vector<std::string> parts, const ReadOptions& options = {}) {
  parts.push_back(name + ":");
  return throws_file_error([&] { reader(text, name, options); }, parts);
}

Mesh obj(const std::string& text, const ReadOptions& options = {}) { return dec::io::read_obj(text, "t.obj", options); }
Mesh off(const std::string& text, const ReadOptions& options = {}) { return dec::io::read_off(text, "t.off", options); }
Mesh ply(const std::string& text, const ReadOptions& options = {}) { return dec::io::read_ply(text, "t.ply", options); }
Mesh stl(const std::string& text, const ReadOptions& options = {}) { return dec::io::read_stl(text, "t.stl", options); }

dec::IndexMatrix rows(std::initializer_list<std::initializer_list<int>> list) {
  dec::IndexMatrix m(static_cast<Eigen::Index>(list.size()), static_cast<Eigen::Index>(list.begin()->size()));
  Eigen::Index i = 0;
  for (const auto& row : list) {
    Eigen::Index j = 0;
    for (int v : row) m(i, j++) = v;
    ++i;
  }
  return m;
}

bool has_warning(const Mesh& mesh, const std::string& part) {
  for (const std::string& w : mesh.warnings) {
    if (w.find(part) != std::string::npos) return true;
  }
  return false;
}

std::string warnings_of(const Mesh& mesh) {
  std::string text;
  for (const std::string& w : mesh.warnings) text += "[" + w + "] ";
  return text;
}

// --- binary helpers ------------------------------------------------------------

template <class T>
void put(std::string& out, T value, bool big_endian = false) {
  unsigned char bytes[sizeof(T)];
  std::memcpy(bytes, &value, sizeof(T));
  const std::uint16_t one = 1;
  const bool host_little = *reinterpret_cast<const unsigned char*>(&one) == 1;
  if (big_endian == host_little) std::reverse(bytes, bytes + sizeof(T));
  out.append(reinterpret_cast<const char*>(bytes), sizeof(T));
}

// A binary STL of `triangles` (9 floats each) with the given 80-byte header start.
std::string binary_stl(const std::string& header, const std::vector<std::array<float, 9>>& triangles) {
  std::string out = header;
  out.resize(80, ' ');
  put(out, static_cast<std::uint32_t>(triangles.size()));
  for (const auto& t : triangles) {
    for (int c = 0; c < 3; ++c) put(out, 0.0f);
    for (float v : t) put(out, v);
    put(out, static_cast<std::uint16_t>(0xBEEF));  // attribute bytes: ignored
  }
  return out;
}

// A mesh with awkward doubles (all 17 digits, −0, subnormal, huge) and an
// unused vertex (row 4), two triangles.
Mesh awkward_mesh() {
  Mesh mesh;
  mesh.vertices.resize(5, 3);
  mesh.vertices << 0.1, 1.0 / 3.0, -0.0,              //
      std::nextafter(1.0, 2.0), 2.0 / 7.0, 1e-300,    //
      5e-324, -123456.789012345678, 1e300,            //
      -std::numeric_limits<double>::min(), 3.0, 0.7,  //
      42.0, 42.0, 42.0;
  mesh.simplices = rows({{0, 1, 2}, {0, 2, 3}});
  return mesh;
}

// ============================================================================
// OBJ
// ============================================================================

TEST(ObjRead, KeepsFileNumberingAndAcceptsEveryCornerForm) {
  const Mesh m =
      obj("# a square as two triangles\n"
          "mtllib x.mtl\n"
          "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n"
          "vt 0 0\nvt 1 0\nvt 1 1\n"
          "vn 0 0 1\n"
          "usemtl red\ns off\n"
          "f 1/1/1 2/2/1 3/3/1\n"
          "f 1//1 3//1 4//1   # a comment\n"
          "f 2/1 3/2 4/3\n"
          "f 1 2 4\r\n");
  EXPECT_EQ(m.vertices.rows(), 4);
  EXPECT_EQ(m.vertices.cols(), 3);
  EXPECT_EQ(m.vertices(2, 0), 1.0);
  EXPECT_EQ(m.simplices, rows({{0, 1, 2}, {0, 2, 3}, {1, 2, 3}, {0, 1, 3}}));
  EXPECT_EQ(m.index_base, 1);
  EXPECT_EQ(m.element_name, "face");
  EXPECT_EQ(m.source, "t.obj");
  EXPECT_FALSE(m.renumbered);
  EXPECT_TRUE(m.warnings.empty()) << warnings_of(m);
}

TEST(ObjRead, NegativeIndicesCountBackFromTheLastVertexSoFar) {
  const Mesh m =
      obj("v 0 0 0\nv 1 0 0\nv 0 1 0\n"
          "f -3 -2 -1\n"
          "v 1 1 0\n"
          "f -3/-1 -1 -2//-1\n");
  EXPECT_EQ(m.simplices, rows({{0, 1, 2}, {1, 3, 2}}));
}

TEST(ObjRead, PositiveIndicesMayNameLaterVertices) {
  const Mesh m = obj("f 1 2 3\nv 0 0 0\nv 1 0 0\nv 0 1 0\n");
  EXPECT_EQ(m.simplices, rows({{0, 1, 2}}));
}

TEST(ObjRead, WeightsAndColoursAreReportedNotDropped) {
  const Mesh m = obj("v 0 0 0 1\nv 1 0 0 0.5\nv 0 1 0 1 0 0\nv 1 1 0 0.2 0.3 0.4\nf 1 2 3\nf 2 4 3\n");
  EXPECT_EQ(m.vertices(1, 0), 1.0);  // not divided by w
  EXPECT_TRUE(has_warning(m, "1 vertex has a weight w ≠ 1")) << warnings_of(m);
  EXPECT_TRUE(has_warning(m, "vertex colours ignored (2 vertices)")) << warnings_of(m);
}

TEST(ObjRead, PointsAndFreeFormGeometryAreIgnoredWithAWarning) {
  const Mesh m = obj("v 0 0 0\nv 1 0 0\nv 0 1 0\np 1 2\np 3\ncstype bspline\ncurv 0 1 1 2\nend\nf 1 2 3\n");
  EXPECT_EQ(m.simplices.rows(), 1);
  EXPECT_TRUE(has_warning(m, "ignored 2 point elements (p)")) << warnings_of(m);
  EXPECT_TRUE(has_warning(m, "1 free-form curve or surface")) << warnings_of(m);
}

TEST(ObjRead, LinesAloneAreAOneDimensionalComplex) {
  const Mesh m = obj("v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nl 1 2 3 4 1\nl 1 3\n");
  EXPECT_EQ(m.dimension(), 1);
  EXPECT_EQ(m.element_name, "segment");
  EXPECT_EQ(m.simplices, rows({{0, 1}, {1, 2}, {2, 3}, {3, 0}, {0, 2}}));
  EXPECT_TRUE(has_warning(m, "split 1 polyline (l with more than 2 vertices) into 5 segments")) << warnings_of(m);
  const dec::SimplicialComplex K = m.complex();
  EXPECT_EQ(K.dimension(), 1);
  EXPECT_EQ(K.num_simplices(1), 5);
}

TEST(ObjRead, LinesBesideFacesAreIgnoredWithAWarning) {
  const Mesh m = obj("v 0 0 0\nv 1 0 0\nv 0 1 0\nl 1 2\nf 1 2 3\n");
  EXPECT_EQ(m.dimension(), 2);
  EXPECT_TRUE(has_warning(m, "ignored 1 line element (l): the file has faces")) << warnings_of(m);
}

TEST(ObjRead, PolygonsNeedTriangulateAndConvexOnesGiveTheFanFromTheFirstCorner) {
  const std::string text = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 2 0 0\nf 1 2 3 4\nf 2 5 3\n";
  EXPECT_TRUE(read_fails(dec::io::read_obj, "q.obj", text,
                         {"q.obj:6: face 1: a polygon of 4 corners", "--triangulate (ReadOptions::triangulate)"}));
  ReadOptions options;
  options.triangulate = true;
  const Mesh m = obj(text, options);
  EXPECT_EQ(m.simplices, rows({{0, 1, 2}, {0, 2, 3}, {1, 4, 2}}));
  EXPECT_EQ(m.element_name, "triangle");
  EXPECT_TRUE(has_warning(m, "triangulated 1 polygon (faces of more than 3 corners) by ear clipping")) << warnings_of(m);
  EXPECT_TRUE(has_warning(m, "3 triangles")) << warnings_of(m);
}

const char* const three_objects =
    "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nv 2 2 2\n"
    "o first\n"
    "g part\n"  // groups inside objects do not split them
    "f 1 2 3\n"
    "o second\n"
    "f 2 4 3\n"
    "o empty\n"
    "o third\n"
    "f 1 2 5\n"
    "o first\n"  // resumed
    "f 1 4 3\n";

TEST(ObjRead, ObjectsAreSelectedByNameOrByOrderOfAppearance) {
  const Mesh all = obj(three_objects);
  EXPECT_EQ(all.simplices.rows(), 4);
  EXPECT_TRUE(all.warnings.empty()) << warnings_of(all);

  ReadOptions by_name;
  by_name.mesh_name = "first";
  const Mesh first = obj(three_objects, by_name);
  EXPECT_EQ(first.simplices, rows({{0, 1, 2}, {0, 3, 2}}));
  EXPECT_EQ(first.vertices.rows(), 5);  // the file's numbering is kept
  EXPECT_TRUE(has_warning(first, "read object 'first' only, of 3 objects ('first', 'second', 'third')"))
      << warnings_of(first);

  ReadOptions by_index;
  by_index.mesh_index = 2;  // "empty" has no elements and is not counted
  EXPECT_EQ(obj(three_objects, by_index).simplices, rows({{0, 1, 4}}));

  ReadOptions missing;
  missing.mesh_name = "fourth";
  EXPECT_TRUE(read_fails(dec::io::read_obj, "o.obj", three_objects,
                         {"no object named 'fourth'", "'first', 'second', 'third'"}, missing));
  ReadOptions beyond;
  beyond.mesh_index = 3;
  EXPECT_TRUE(
      read_fails(dec::io::read_obj, "o.obj", three_objects, {"mesh index 3 out of range", "3 objects"}, beyond));
}

TEST(ObjRead, GroupsAreTheMeshesOfAFileWithoutObjects) {
  const std::string text = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nf 1 2 3\ng left right\nf 2 4 3\ng right\nf 1 4 3\n";
  ReadOptions options;
  options.mesh_name = "right";
  EXPECT_EQ(obj(text, options).simplices, rows({{1, 3, 2}, {0, 3, 2}}));
  options.mesh_name = "default";  // faces before the first g
  EXPECT_EQ(obj(text, options).simplices, rows({{0, 1, 2}}));
  options.mesh_name.clear();
  options.mesh_index = 1;  // default, left, right
  EXPECT_EQ(obj(text, options).simplices, rows({{1, 3, 2}}));
}

TEST(ObjReadErrors, EachNamesFileLineElementAndReason) {
  const std::string v3 = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
  EXPECT_TRUE(read_fails(dec::io::read_obj, "a.obj", v3 + "f 1 2 3\nf 1 2 7\n",
                         {"a.obj:5: face 2: vertex index 7 out of range 1..3"}));
  EXPECT_TRUE(read_fails(dec::io::read_obj, "a.obj", v3 + "f 0 1 2\n",
                         {"a.obj:4: face 1: vertex index 0 (OBJ numbers vertices from 1)"}));
  EXPECT_TRUE(read_fails(dec::io::read_obj, "a.obj", v3 + "f -4 1 2\n",
                         {"a.obj:4: face 1: relative vertex index -4 goes back before vertex 1"}));
  EXPECT_TRUE(read_fails(dec::io::read_obj, "a.obj", v3 + "f 1 2 1\n",
                         {"a.obj:4: face 1: vertex 1 is corner 1 and corner 3 (a repeated corner)"}));
  EXPECT_TRUE(
      read_fails(dec::io::read_obj, "a.obj", v3 + "f 1 2\n", {"a.obj:4: face 1: 2 corners (a face needs at least 3)"}));
  EXPECT_TRUE(read_fails(dec::io::read_obj, "a.obj", v3 + "f 1 2 x\n",
                         {"a.obj:4: face 1: vertex index 'x' is not an integer"}));
  EXPECT_TRUE(read_fails(dec::io::read_obj, "a.obj", v3 + "f 1/2/3/4 2 3\n", {"a.obj:4: face 1: corner '1/2/3/4'"}));
  EXPECT_TRUE(read_fails(dec::io::read_obj, "a.obj", v3 + "f 1 2 99999999999999999999\n",
                         {"a.obj:4: face 1: vertex index", "out of range"}));
  EXPECT_TRUE(read_fails(dec::io::read_obj, "a.obj", "v 0 0 nan\n",
                         {"a.obj:1: vertex 1: coordinate 'nan' is not a finite number"}));
  EXPECT_TRUE(read_fails(dec::io::read_obj, "a.obj", "v 0 0 1e999\n",
                         {"a.obj:1: vertex 1: coordinate '1e999' is not a finite number"}));
  EXPECT_TRUE(
      read_fails(dec::io::read_obj, "a.obj", "v 0 0 zero\n", {"a.obj:1: vertex 1: coordinate 'zero' is not a number"}));
  EXPECT_TRUE(read_fails(dec::io::read_obj, "a.obj", "v 0 0\n", {"a.obj:1: vertex 1: 2 numbers (expected x y z [w]"}));
  EXPECT_TRUE(read_fails(dec::io::read_obj, "a.obj", v3 + "l 1\n",
                         {"a.obj:4: line element 1: 1 vertex (a line needs at least 2)"}));
  EXPECT_TRUE(
      read_fails(dec::io::read_obj, "a.obj", v3 + "l 1 2 2\n", {"a.obj:4: line element 1: vertex 2 twice in a row"}));
  EXPECT_TRUE(read_fails(dec::io::read_obj, "a.obj", v3 + "fx 1 2 3\n", {"a.obj:4: unknown statement 'fx'"}));
  EXPECT_TRUE(read_fails(dec::io::read_obj, "a.obj", v3, {"no faces or lines: empty mesh"}));
  EXPECT_TRUE(read_fails(dec::io::read_obj, "a.obj", "", {"no faces or lines: empty mesh"}));
  EXPECT_TRUE(read_fails(dec::io::read_obj, "a.obj", std::string("\x89PNG\r\n\x1a\n\0\0", 10),
                         {"a.obj:1: unknown statement '?PNG'"}));
}

// ============================================================================
// OFF
// ============================================================================

TEST(OffRead, KeepsFileNumberingWithCommentsAndFaceColours) {
  const Mesh m =
      off("OFF\n"
          "# a square\n"
          "4 2 5\n"
          "0 0 0\n1 0 0\n\n1 1 0   # a comment\n0 1 0\n"
          "3 0 1 2 255 0 0\n"
          "3 0 2 3\n");
  EXPECT_EQ(m.vertices.rows(), 4);
  EXPECT_EQ(m.simplices, rows({{0, 1, 2}, {0, 2, 3}}));
  EXPECT_EQ(m.index_base, 0);
  EXPECT_EQ(m.element_name, "face");
  EXPECT_TRUE(has_warning(m, "face colours ignored (1 face)")) << warnings_of(m);
}

TEST(OffRead, HeaderVariantsGiveTheirColumns) {
  const Mesh coloured = off("COFF 3 1 0\n0 0 0 1 0 0 1\n1 0 0 0 1 0 1\n0 1 0 0 0 1 1\n3 0 1 2\n");
  EXPECT_EQ(coloured.vertices.cols(), 3);
  EXPECT_TRUE(has_warning(coloured, "vertex colours, normals or texture coordinates ignored (3 vertices)"))
      << warnings_of(coloured);
  const Mesh normals = off("NOFF\n3 1\n0 0 0 0 0 1\n1 0 0 0 0 1\n0 1 0 0 0 1\n3 0 1 2\n");
  EXPECT_EQ(normals.vertices(1, 0), 1.0);
  EXPECT_EQ(off("STCNOFF\n3 1 0\n0 0 0 0 0 1 1 1 1 1 0 0\n1 0 0 0 0 1 1 1 1 1 0 0\n0 1 0 0 0 1 1 1 1 1 0 0\n3 0 1 2\n")
                .vertices.rows(),
            3);
  const Mesh four = off("4OFF\n3 1 0\n0 0 0 0\n1 0 0 0.5\n0 1 0 -1\n3 0 1 2\n");
  ASSERT_EQ(four.vertices.cols(), 4);
  EXPECT_EQ(four.vertices(2, 3), -1.0);
  const Mesh five = off("nOFF\n5\n3 1 0\n0 0 0 0 0\n1 0 0 0 0\n0 1 0 0 7\n3 0 1 2\n");
  ASSERT_EQ(five.vertices.cols(), 5);
  EXPECT_EQ(five.vertices(2, 4), 7.0);
  const Mesh undeclared = off("OFF\n3 1 0\n0 0 0 9\n1 0 0\n0 1 0\n3 0 1 2\n");
  EXPECT_TRUE(has_warning(undeclared, "extra vertex columns ignored (1 vertex)")) << warnings_of(undeclared);
}

TEST(OffRead, PolygonsNeedTriangulate) {
  const std::string text = "OFF\n5 1 0\n0 0 0\n1 0 0\n2 1 0\n1 2 0\n0 1 0\n5 0 1 2 3 4\n";
  EXPECT_TRUE(read_fails(dec::io::read_off, "p.off", text,
                         {"p.off:8: face 0: a polygon of 5 corners", "--triangulate (ReadOptions::triangulate)"}));
  ReadOptions options;
  options.triangulate = true;
  const Mesh m = off(text, options);
  EXPECT_EQ(m.simplices, rows({{0, 1, 2}, {0, 2, 3}, {0, 3, 4}}));
  EXPECT_TRUE(has_warning(m, "triangulated 1 polygon")) << warnings_of(m);
}

TEST(OffReadErrors, EachNamesFileLineElementAndReason) {
  const std::string head = "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n";
  EXPECT_TRUE(read_fails(dec::io::read_off, "b.off", head + "3 0 1 3\n",
                         {"b.off:6: face 0: vertex index '3' out of range 0..2"}));
  EXPECT_TRUE(read_fails(dec::io::read_off, "b.off", head + "3 0 1 -1\n",
                         {"b.off:6: face 0: vertex index '-1' out of range 0..2"}));
  EXPECT_TRUE(read_fails(dec::io::read_off, "b.off", head + "3 0 1 1\n",
                         {"b.off:6: face 0: vertex 1 is corner 2 and corner 3"}));
  EXPECT_TRUE(read_fails(dec::io::read_off, "b.off", head + "3 0 1\n",
                         {"b.off:6: face 0: 2 of its 3 vertex indices on its line"}));
  EXPECT_TRUE(read_fails(dec::io::read_off, "b.off", head + "2 0 1\n",
                         {"b.off:6: face 0: 2 corners (a face needs at least 3)"}));
  EXPECT_TRUE(read_fails(dec::io::read_off, "b.off", head + "1000000000 0 1\n",
                         {"b.off:6: face 0: corner count '1000000000' is out of range 0..3"}));
  EXPECT_TRUE(
      read_fails(dec::io::read_off, "b.off", head, {"b.off:5: unexpected end of file in the faces (read 0 of 1)"}));
  EXPECT_TRUE(read_fails(dec::io::read_off, "b.off", head + "3 0 1 2\n3 0 2 1\n",
                         {"b.off:7: data after the last of the 1 faces ('3')"}));
  EXPECT_TRUE(read_fails(dec::io::read_off, "b.off", "OFF\n4 1 0\n0 0 0\n1 0 0\n0 1 0\n",
                         {"b.off:5: unexpected end of file in the vertices (read 3 of 4)"}));
  EXPECT_TRUE(read_fails(dec::io::read_off, "b.off", "OFF\n3 1 0\n0 0 0\n1 0\n0 1 0\n3 0 1 2\n",
                         {"b.off:4: vertex 1: 2 coordinates (expected 3)"}));
  EXPECT_TRUE(read_fails(dec::io::read_off, "b.off", "OFF\n3 1 0\n0 0 0\n1 0 inf\n0 1 0\n3 0 1 2\n",
                         {"b.off:4: vertex 1: coordinate 'inf' is not a finite number"}));
  EXPECT_TRUE(read_fails(dec::io::read_off, "b.off", "OFF\n2000000000 1 0\n0 0 0\n",
                         {"unexpected end of file in the vertices (read 1 of 2,000,000,000)"}));
  EXPECT_TRUE(read_fails(dec::io::read_off, "b.off", "OFF\n99999999999 1 0\n",
                         {"b.off:2: counts line: vertex count '99999999999' is too large"}));
  EXPECT_TRUE(
      read_fails(dec::io::read_off, "b.off", "OFF\n-3 1 0\n", {"b.off:2: counts line: vertex count -3 is negative"}));
  EXPECT_TRUE(
      read_fails(dec::io::read_off, "b.off", "OFF\n3\n", {"b.off:2: counts line: expected 'vertices faces edges'"}));
  EXPECT_TRUE(read_fails(dec::io::read_off, "b.off", "OFF\n3 0 0\n", {"b.off:2: counts line: 0 faces: empty mesh"}));
  EXPECT_TRUE(read_fails(dec::io::read_off, "b.off", "OFF BINARY\n3 1 0\n", {"b.off:1: binary OFF is not supported"}));
  EXPECT_TRUE(
      read_fails(dec::io::read_off, "b.off", "PLY\n3 1 0\n", {"b.off:1: not an OFF file: it starts with 'PLY'"}));
  EXPECT_TRUE(read_fails(dec::io::read_off, "b.off", "", {"b.off:1: empty file: expected an OFF header"}));
  ReadOptions second;
  second.mesh_index = 1;
  EXPECT_TRUE(read_fails(dec::io::read_off, "b.off", head + "3 0 1 2\n",
                         {"mesh index 1 out of range: OFF holds one mesh"}, second));
}

// ============================================================================
// Polygons (ReadOptions::triangulate): ear clipping in the best-fit plane
// ============================================================================

// An L of three unit squares, CCW about +z, non-convex at (1, 1), written
// from the corner (2, 0) beside the notch: its fan from the first corner
// would hold the inverted triangle (2,0) (1,1) (1,2).
const char* const l_shape_obj = "v 2 0 0\nv 2 1 0\nv 1 1 0\nv 1 2 0\nv 0 2 0\nv 0 0 0\nf 1 2 3 4 5 6\n";
const char* const l_shape_off = "OFF\n6 1 0\n2 0 0\n2 1 0\n1 1 0\n1 2 0\n0 2 0\n0 0 0\n6 0 1 2 3 4 5\n";

ReadOptions triangulating() {
  ReadOptions options;
  options.triangulate = true;
  return options;
}

// The triangles of one polygon of k corners (the mesh's only face) tile
// it: k − 2 triangles, each turning the polygon's way about `normal`,
// their areas summing to the polygon's `area` (relative 1e-9), and the
// complex a disk whose boundary is the polygon's k edges.
::testing::AssertionResult tiles_polygon(const Mesh& m, int k, const Eigen::Vector3d& normal, double area) {
  if (m.simplices.rows() != k - 2) return ::testing::AssertionFailure() << m.simplices.rows() << " triangles";
  double sum = 0;
  for (Eigen::Index t = 0; t < m.simplices.rows(); ++t) {
    const Eigen::Vector3d a = m.vertices.row(m.simplices(t, 0)).transpose();
    const Eigen::Vector3d b = m.vertices.row(m.simplices(t, 1)).transpose();
    const Eigen::Vector3d c = m.vertices.row(m.simplices(t, 2)).transpose();
    const double signed_area = 0.5 * (b - a).cross(c - a).dot(normal.normalized());
    if (!(signed_area > 0)) return ::testing::AssertionFailure() << "triangle " << t << " is inverted or flat";
    sum += signed_area;
  }
  if (std::abs(sum - area) > 1e-9 * area) return ::testing::AssertionFailure() << "areas sum to " << sum;
  const dec::SimplicialComplex K = m.complex();  // duplicates would throw here
  const auto boundary = K.boundary_complex();
  if (K.euler_characteristic() != 1 || !boundary || boundary->num_simplices(1) != k) {
    return ::testing::AssertionFailure() << "not a disk bounded by the polygon";
  }
  return ::testing::AssertionSuccess();
}

TEST(PolygonTriangulation, ANonConvexPolygonGetsNoInvertedOrDuplicateTriangle) {
  const Eigen::Vector3d up(0, 0, 1);
  const Mesh from_obj = obj(l_shape_obj, triangulating());
  EXPECT_TRUE(tiles_polygon(from_obj, 6, up, 3.0));
  EXPECT_EQ(from_obj.element_name, "triangle");
  EXPECT_TRUE(tiles_polygon(off(l_shape_off, triangulating()), 6, up, 3.0));
  // The reported quad: a dart, from a corner beside its notch (the fan
  // from it overlaps itself).
  const Mesh dart = obj("v 4 0 0\nv 2 3 0\nv 0 0 0\nv 2 1 0\nf 1 2 3 4\n", triangulating());
  EXPECT_TRUE(tiles_polygon(dart, 4, up, 4.0));
  EXPECT_EQ(dart.simplices, rows({{1, 2, 3}, {1, 3, 0}}));
  // Planar 2D positions (nOFF of dimension 2) take the same path.
  const Mesh flat = off("nOFF\n2\n6 1 0\n2 0\n2 1\n1 1\n1 2\n0 2\n0 0\n6 0 1 2 3 4 5\n", triangulating());
  EXPECT_EQ(flat.simplices.rows(), 4);
}

TEST(PolygonTriangulation, RandomStarShapedPolygonsInTiltedPlanesAreTiledAtEveryScale) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> unit(0, 1);
  for (const double scale : {1.0, 1e8, 1e-8}) {
    for (int trial = 0; trial < 60; ++trial) {
      const int k = 4 + trial % 37;
      // A random plane: an orthonormal frame from a random rotation.
      const Eigen::Quaterniond q = Eigen::Quaterniond::UnitRandom();
      const Eigen::Vector3d u = q * Eigen::Vector3d::UnitX(), v = q * Eigen::Vector3d::UnitY();
      const Eigen::Vector3d origin(unit(rng), unit(rng), unit(rng));
      // Jittered angles: gaps below π, so the polygon is star-shaped about
      // the origin, and simple.
      std::vector<double> angles(static_cast<std::size_t>(k));
      for (int i = 0; i < k; ++i) angles[i] = 2 * M_PI * (i + 0.8 * unit(rng)) / k;
      std::string text, face = "f";
      double area = 0;
      std::vector<Eigen::Vector2d> planar;
      for (int i = 0; i < k; ++i) {
        const double r = 0.3 + 0.7 * unit(rng);
        planar.emplace_back(r * std::cos(angles[i]), r * std::sin(angles[i]));
      }
      for (int i = 0; i < k; ++i) {
        const Eigen::Vector2d& a = planar[i];
        const Eigen::Vector2d& b = planar[(i + 1) % k];
        area += 0.5 * (a.x() * b.y() - a.y() * b.x()) * scale * scale;
        const Eigen::Vector3d p = scale * (origin + a.x() * u + a.y() * v);
        char line[128];
        std::snprintf(line, sizeof line, "v %.17g %.17g %.17g\n", p.x(), p.y(), p.z());
        text += line;
        face += " " + std::to_string(i + 1);
      }
      const Mesh m = obj(text + face + "\n", triangulating());
      EXPECT_TRUE(tiles_polygon(m, k, u.cross(v), area)) << "scale " << scale << ", trial " << trial << ", " << k
                                                         << " corners";
    }
  }
}

TEST(PolygonReadErrors, NonSimpleOrDegeneratePolygonsNameTheLineAndThePolygon) {
  // A pentagram: nonzero area, but its edges cross.
  std::string star;
  for (int i = 0; i < 5; ++i) {
    const double angle = M_PI / 2 + 2 * M_PI * i / 5;
    star += "v " + std::to_string(std::cos(angle)) + " " + std::to_string(std::sin(angle)) + " 0\n";
  }
  EXPECT_TRUE(read_fails(dec::io::read_obj, "s.obj", star + "# a star\nf 1 3 5 2 4\n",
                         {"s.obj:7: face 1: polygon [1 3 5 2 4]: it is not simple: its edges", "cross or touch"},
                         triangulating()));
  EXPECT_TRUE(read_fails(dec::io::read_obj, "z.obj", "v 0 0 0\nv 1 0 0\nv 2 0 0\nv 3 0 0\nf 1 2 3 4\n",
                         {"z.obj:5: face 1: polygon [1 2 3 4]: zero area"}, triangulating()));
  // A bow-tie, whose halves cancel: the fan made two overlapping triangles.
  EXPECT_TRUE(read_fails(dec::io::read_obj, "b.obj", "v 0 0 0\nv 1 1 0\nv 0 1 0\nv 1 0 0\nf 1 2 3 4\n",
                         {"b.obj:5: face 1: polygon [1 2 3 4]: zero area"}, triangulating()));
  EXPECT_TRUE(read_fails(dec::io::read_obj, "d.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4 5\n",
                         {"d.obj:6: face 1: polygon [1 2 3 4 5]: vertices 3–4 are at the same position"},
                         triangulating()));
  EXPECT_TRUE(read_fails(dec::io::read_obj, "f.obj", "v 0 0 0\nv 2 0 0\nv 1 0 0\nv 1 1 0\nf 1 2 3 4\n",
                         {"f.obj:5: face 1: polygon [1 2 3 4]: it folds back on itself at vertex 2"},
                         triangulating()));
  EXPECT_TRUE(read_fails(dec::io::read_obj, "r.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nf 1 2 3 1\n",
                         {"r.obj:4: face 1: vertex 1 is corner 1 and corner 4 (a repeated corner)"}, triangulating()));
  // OFF counts its lines too, comments included.
  EXPECT_TRUE(read_fails(dec::io::read_off, "s.off",
                         std::string("OFF\n# five corners\n5 2 0\n") +
                             "0.0 1.0 0\n-0.95 0.31 0\n-0.59 -0.81 0\n0.59 -0.81 0\n0.95 0.31 0\n3 0 1 2\n"
                             "5 0 2 4 1 3\n",
                         {"s.off:10: face 1: polygon [0 2 4 1 3]: it is not simple"}, triangulating()));
  // Polygons too long for the O(k²) checks are refused, not left to run.
  std::string huge;
  std::string face = "f";
  const int k = 20001;
  for (int i = 0; i < k; ++i) {
    huge += "v " + std::to_string(std::cos(2 * M_PI * i / k)) + " " + std::to_string(std::sin(2 * M_PI * i / k)) + " 0\n";
    face += " " + std::to_string(i + 1);
  }
  EXPECT_TRUE(read_fails(dec::io::read_obj, "h.obj", huge + face + "\n",
                         {"h.obj:20002: face 1: polygon [1 2 3", "(20001 corners)]: a polygon of 20001 corners"},
                         triangulating()));
}

// ============================================================================
// PLY
// ============================================================================

const char* const ascii_ply =
    "ply\n"
    "format ascii 1.0\n"
    "comment made by hand\n"
    "obj_info nothing\n"
    "element vertex 4\n"
    "property float x\n"
    "property float y\n"
    "property list uchar float weights\n"
    "property double z\n"
    "property uchar red\n"
    "element face 2\n"
    "property uint8 flags\n"
    "property list uint8 int32 vertex_index\n"
    "element material 1\n"
    "property list int uchar name\n"
    "end_header\n"
    "0 0 2 0.5 0.5 0 255\n"
    "1 0 0 0 10\n"
    "1 1 1 7 0 20\n"
    "0 1 3 1 2 3 0 30\n"
    "7 3 0 1 2\n"
    "7 3 0 2 3\n"
    "3 65 66 67\n";

TEST(PlyRead, AsciiReadsPositionsAndFacesAndSkipsTheRest) {
  const Mesh m = ply(ascii_ply);
  ASSERT_EQ(m.vertices.rows(), 4);
  EXPECT_EQ(m.vertices.row(2), Eigen::RowVector3d(1, 1, 0));
  EXPECT_EQ(m.simplices, rows({{0, 1, 2}, {0, 2, 3}}));
  EXPECT_EQ(m.index_base, 0);
  EXPECT_EQ(m.element_name, "face");
  EXPECT_TRUE(has_warning(m, "properties: vertex weights red; face flags; elements: material (1)")) << warnings_of(m);
}

// The mesh of ascii_ply, with other types, in binary of either byte order.
std::string binary_ply(bool big_endian) {
  std::string out = std::string("ply\nformat ") + (big_endian ? "binary_big_endian" : "binary_little_endian") +
                    " 1.0\n"
                    "element vertex 4\n"
                    "property int16 x\n"
                    "property double y\n"
                    "property list ushort float weights\n"
                    "property float z\n"
                    "property uchar red\n"
                    "element face 2\n"
                    "property char flags\n"
                    "property list uint uint16 vertex_indices\n"
                    "element material 1\n"
                    "property list int uchar name\n"
                    "element empty 3\n"  // no properties: nothing to read
                    "end_header\n";
  const double xyz[4][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  for (int v = 0; v < 4; ++v) {
    put(out, static_cast<std::int16_t>(xyz[v][0]), big_endian);
    put(out, xyz[v][1], big_endian);
    put(out, static_cast<std::uint16_t>(v), big_endian);
    for (int w = 0; w < v; ++w) put(out, 0.5f, big_endian);
    put(out, static_cast<float>(xyz[v][2]), big_endian);
    put(out, static_cast<std::uint8_t>(10 * v), big_endian);
  }
  const int faces[2][3] = {{0, 1, 2}, {0, 2, 3}};
  for (const auto& f : faces) {
    put(out, static_cast<std::int8_t>(-1), big_endian);
    put(out, static_cast<std::uint32_t>(3), big_endian);
    for (int v : f) put(out, static_cast<std::uint16_t>(v), big_endian);
  }
  put(out, 3, big_endian);
  out += "ABC";
  return out;
}

TEST(PlyRead, BinaryLittleAndBigEndianReadTheSameMesh) {
  const Mesh expected = ply(ascii_ply);
  for (const bool big_endian : {false, true}) {
    const Mesh m = ply(binary_ply(big_endian));
    EXPECT_EQ(m.vertices, expected.vertices) << "big endian: " << big_endian;
    EXPECT_EQ(m.simplices, expected.simplices) << "big endian: " << big_endian;
  }
}

TEST(PlyRead, PolygonsNeedTriangulate) {
  const std::string text =
      "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
      "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n";
  EXPECT_TRUE(read_fails(dec::io::read_ply, "p.ply", text, {"p.ply:14: face 0: a polygon of 4 corners"}));
  ReadOptions options;
  options.triangulate = true;
  EXPECT_EQ(ply(text, options).simplices, rows({{0, 1, 2}, {0, 2, 3}}));
}

TEST(PlyReadErrors, TruncatedBinaryDataNamesTheElement) {
  const std::string full = binary_ply(false);
  const std::size_t header = full.find("end_header\n") + 11;
  // Cut inside vertex 2, inside face 1, inside the material.
  EXPECT_TRUE(
      read_fails(dec::io::read_ply, "t.ply", full.substr(0, header + 2 * 19 + 5),
                 {"vertex 2 (byte", "unexpected end of file in property", "binary_little_endian data ends at byte"}));
  EXPECT_TRUE(read_fails(dec::io::read_ply, "t.ply", full.substr(0, full.size() - 12),
                         {"t.ply: face 1 (byte", "vertex_indices"}));
  EXPECT_TRUE(read_fails(dec::io::read_ply, "t.ply", full.substr(0, full.size() - 1), {"material 0", "property name"}));
  EXPECT_TRUE(read_fails(dec::io::read_ply, "t.ply", full + "xyz", {"3 bytes after the last element"}));
}

TEST(PlyReadErrors, EachNamesFileLineElementAndReason) {
  const std::string head =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
      "element face 1\nproperty list uchar int vertex_indices\nend_header\n";
  const std::string v3 = "0 0 0\n1 0 0\n0 1 0\n";
  EXPECT_TRUE(read_fails(dec::io::read_ply, "e.ply", head + v3 + "3 0 1 3\n",
                         {"e.ply:13: face 0: vertex index 3 out of range 0..2"}));
  EXPECT_TRUE(read_fails(dec::io::read_ply, "e.ply", head + v3 + "3 0 1 0\n",
                         {"e.ply:13: face 0: vertex 0 is corner 1 and corner 3"}));
  EXPECT_TRUE(read_fails(dec::io::read_ply, "e.ply", head + v3 + "200 0 1 0\n",
                         {"e.ply:13: face 0: vertex_indices: 200 corners, more than the file's 3 vertices"}));
  EXPECT_TRUE(read_fails(dec::io::read_ply, "e.ply", head + v3 + "3 0 1\n",
                         {"e.ply:13: face 0: unexpected end of file in property vertex_indices"}));
  EXPECT_TRUE(read_fails(dec::io::read_ply, "e.ply", head + v3 + "3 0 1 2\n0\n",
                         {"e.ply:14: data after the last element ('0')"}));
  EXPECT_TRUE(read_fails(dec::io::read_ply, "e.ply", head + "0 0 0\n1 nan 0\n0 1 0\n3 0 1 2\n",
                         {"e.ply:11: vertex 1: property y: coordinate 'nan' is not a finite number"}));
  EXPECT_TRUE(read_fails(dec::io::read_ply, "e.ply", head + "0 0 0\n1 0 0\n0 1\n",
                         {"e.ply:12: vertex 2: unexpected end of file in property z"}));
  EXPECT_TRUE(read_fails(dec::io::read_ply, "e.ply", "ply\nformat ascii 1.0\nelement vertex 3\n",
                         {"e.ply:3: unexpected end of file in the header (no end_header)"}));
  EXPECT_TRUE(
      read_fails(dec::io::read_ply, "e.ply", "ply\nformat ascii 2.0\n", {"e.ply:2: format version '2.0' is not 1.0"}));
  EXPECT_TRUE(
      read_fails(dec::io::read_ply, "e.ply", "ply\nformat binary 1.0\n", {"e.ply:2: format 'binary' is not ascii"}));
  EXPECT_TRUE(read_fails(dec::io::read_ply, "e.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float128 x\n",
                         {"e.ply:4: property: unknown type 'float128'"}));
  EXPECT_TRUE(read_fails(dec::io::read_ply, "e.ply", "ply\nformat ascii 1.0\nproperty float x\n",
                         {"e.ply:3: property before the first element"}));
  EXPECT_TRUE(read_fails(dec::io::read_ply, "e.ply", "ply\nformat ascii 1.0\nelement vertex -1\n",
                         {"e.ply:3: element vertex: count '-1' is not an integer"}));
  EXPECT_TRUE(read_fails(dec::io::read_ply, "e.ply",
                         "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nend_header\n",
                         {"e.ply: the header has no element face"}));
  EXPECT_TRUE(read_fails(dec::io::read_ply, "e.ply",
                         "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                         "element face 1\nproperty list uchar int vertex_indices\nend_header\n",
                         {"element vertex has no scalar property z"}));
  EXPECT_TRUE(read_fails(dec::io::read_ply, "e.ply", "ply\nelement vertex 0\nelement face 0\nend_header\n",
                         {"e.ply:4: the header has no format line"}));
  EXPECT_TRUE(read_fails(dec::io::read_ply, "e.ply", "OFF\n", {"e.ply:1: not a PLY file"}));
  EXPECT_TRUE(read_fails(dec::io::read_ply, "e.ply", "", {"e.ply:1: not a PLY file"}));
  // A hostile count in a short file: truncation, not a huge allocation.
  EXPECT_TRUE(read_fails(
      dec::io::read_ply, "e.ply",
      "ply\nformat binary_little_endian 1.0\nelement vertex 2000000000\nproperty double x\nproperty double y\n"
      "property double z\nelement face 2000000000\nproperty list uchar int vertex_indices\nend_header\n\1\2\3",
      {"vertex 0 (byte", "unexpected end of file"}));
}


// --- triangle strips (element tristrips) -------------------------------------

enum class Encoding { Ascii, LittleEndian, BigEndian };

// A ladder of 8 vertices, v(2r) = (0, r) and v(2r+1) = (1, r), as element
// tristrips: `lists` (−1 ends a strip). The default lists hold the ladder's 6
// triangles: two strips stitched by repeated vertices (4 degenerate
// triangles), a −1 after them, and a third strip after a leading −1.
// `first_count` overrides the count of the first list.
// `with_face` adds vertex 8 = (2, 0) and, before the strips, element face
// with the triangle 1 8 3.
std::string strips_ply(Encoding encoding, bool with_face = false,
                       const std::vector<std::vector<int>>& lists = {{0, 1, 2, 3, 3, 4, 4, 5, 6, 7, -1},
                                                                     {-1, 2, 3, 4, 5}},
                       std::optional<long long> first_count = std::nullopt) {
  const bool big = encoding == Encoding::BigEndian;
  const char* format = encoding == Encoding::Ascii ? "ascii" : big ? "binary_big_endian" : "binary_little_endian";
  const int vertices = with_face ? 9 : 8;
  std::string out = std::string("ply\nformat ") + format + " 1.0\nelement vertex " + std::to_string(vertices) +
                    "\nproperty float x\nproperty float y\nproperty float z\n";
  if (with_face) out += "element face 1\nproperty list uchar int vertex_indices\n";
  out += "element tristrips " + std::to_string(lists.size()) + "\nproperty list int int vertex_indices\nend_header\n";
  for (int v = 0; v < vertices; ++v) {
    const float xyz[3] = {v == 8 ? 2.0f : static_cast<float>(v % 2), v == 8 ? 0.0f : static_cast<float>(v / 2), 0.0f};
    for (int c = 0; c < 3; ++c) {
      if (encoding == Encoding::Ascii) {
        out += std::to_string(xyz[c]) + (c < 2 ? " " : "\n");
      } else {
        put(out, xyz[c], big);
      }
    }
  }
  if (with_face) {
    if (encoding == Encoding::Ascii) {
      out += "3 1 8 3\n";
    } else {
      put(out, static_cast<std::uint8_t>(3), big);
      for (int v : {1, 8, 3}) put(out, static_cast<std::int32_t>(v), big);
    }
  }
  for (std::size_t l = 0; l < lists.size(); ++l) {
    const long long count = l == 0 && first_count ? *first_count : static_cast<long long>(lists[l].size());
    if (encoding == Encoding::Ascii) {
      out += std::to_string(count);
      for (int v : lists[l]) out += " " + std::to_string(v);
      out += "\n";
    } else {
      put(out, static_cast<std::int32_t>(count), big);
      for (int v : lists[l]) put(out, static_cast<std::int32_t>(v), big);
    }
  }
  return out;
}

// The ladder's triangles from the default lists, in list order.
const dec::IndexMatrix ladder_triangles = rows({{0, 1, 2}, {2, 1, 3}, {4, 5, 6}, {6, 5, 7}, {2, 3, 4}, {4, 3, 5}});

TEST(PlyTriangleStrips, StripsGiveTrianglesThatKeepTheStripsOrientation) {
  const Mesh m = ply(strips_ply(Encoding::Ascii));
  EXPECT_EQ(m.simplices, ladder_triangles);
  EXPECT_EQ(m.element_name, "triangle");
  EXPECT_TRUE(has_warning(m, "read element tristrips: 2 triangle strips gave 6 triangles; skipped 4 degenerate "
                             "triangles (a repeated vertex, where strips are stitched together)"))
      << warnings_of(m);
  // Every triangle turns counterclockwise in the plane, as the first does.
  for (Eigen::Index t = 0; t < m.simplices.rows(); ++t) {
    const Eigen::RowVector3d a = m.vertices.row(m.simplices(t, 0)), b = m.vertices.row(m.simplices(t, 1)),
                             c = m.vertices.row(m.simplices(t, 2));
    EXPECT_GT((b - a).cross(c - a).z(), 0) << "triangle " << t;
  }
  const dec::SimplicialComplex K = m.complex();
  EXPECT_EQ(K.euler_characteristic(), 1);  // the ladder is a disk
  EXPECT_EQ(K.orientation().flipped, 0);
}

TEST(PlyTriangleStrips, BinaryOfEitherByteOrderReadsLikeAscii) {
  for (const Encoding encoding : {Encoding::LittleEndian, Encoding::BigEndian}) {
    const Mesh m = ply(strips_ply(encoding));
    EXPECT_EQ(m.simplices, ladder_triangles);
    EXPECT_EQ(m.vertices, ply(strips_ply(Encoding::Ascii)).vertices);
  }
}

TEST(PlyTriangleStrips, FacesAndStripsInOneFileAreBothReadInFileOrder) {
  for (const Encoding encoding : {Encoding::Ascii, Encoding::LittleEndian}) {
    const Mesh m = ply(strips_ply(encoding, true));
    ASSERT_EQ(m.simplices.rows(), 7);
    EXPECT_EQ(m.simplices.row(0), rows({{1, 8, 3}}).row(0));
    EXPECT_EQ(m.simplices.bottomRows(6), ladder_triangles);
    EXPECT_EQ(m.complex().orientation().flipped, 0);
  }
}

TEST(PlyTriangleStrips, MinusOnesOnlySeparateAndShortStripsAreCounted) {
  const Mesh plain = ply(strips_ply(Encoding::Ascii, false, {{0, 1, 2, 3}}));
  EXPECT_EQ(plain.simplices, rows({{0, 1, 2}, {2, 1, 3}}));
  const Mesh padded = ply(strips_ply(Encoding::Ascii, false, {{-1, -1, 0, 1, 2, 3, -1}, {4, 5, -1}}));
  EXPECT_EQ(padded.simplices, plain.simplices);
  EXPECT_TRUE(has_warning(padded, "skipped 1 strip of fewer than 3 vertices")) << warnings_of(padded);
}

TEST(PlyTriangleStripErrors, EachNamesFileElementAndReason) {
  // The first list is on line 18 (9 header lines, 8 vertices).
  EXPECT_TRUE(read_fails(dec::io::read_ply, "s.ply", strips_ply(Encoding::Ascii, false, {{0, 1, 9}}),
                         {"s.ply:18: tristrips 0: vertex_indices item 2: vertex index 9 out of range 0..7"}));
  EXPECT_TRUE(read_fails(dec::io::read_ply, "s.ply", strips_ply(Encoding::Ascii, false, {{0, 1, 2}, {3, -2, 4}}),
                         {"s.ply:19: tristrips 1: vertex_indices item 1: vertex index -2 out of range 0..7"}));
  EXPECT_TRUE(read_fails(dec::io::read_ply, "s.ply", strips_ply(Encoding::LittleEndian, false, {{0, 1, 2, 8}}),
                         {"s.ply: tristrips 0 (byte", "vertex index 8 out of range 0..7"}));
  // A huge count reads to the end of the data and stops there.
  EXPECT_TRUE(read_fails(dec::io::read_ply, "s.ply", strips_ply(Encoding::LittleEndian, false, {{0, 1, 2}}, 2000000000),
                         {"s.ply: tristrips 0 (byte", "unexpected end of file in property vertex_indices"}));
  EXPECT_TRUE(read_fails(dec::io::read_ply, "s.ply", strips_ply(Encoding::Ascii, false, {{0, 1, 2}}, 2000000000),
                         {"s.ply:18: tristrips 0: unexpected end of file in property vertex_indices"}));
  EXPECT_TRUE(read_fails(dec::io::read_ply, "s.ply", strips_ply(Encoding::BigEndian, false, {{0, 1, 2}}, -5),
                         {"s.ply: tristrips 0 (byte", "list count -5 is negative"}));
  // Strips of only degenerate triangles hold no mesh.
  EXPECT_TRUE(read_fails(dec::io::read_ply, "s.ply", strips_ply(Encoding::Ascii, false, {{0, 0, 1, 1, -1, 2, 3}}),
                         {"s.ply: no triangles", "skipped 2 degenerate triangles", "1 strip of fewer than 3"}));
  const std::string head = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                           "property float z\nelement tristrips ";
  EXPECT_TRUE(read_fails(dec::io::read_ply, "s.ply", head + "1\nproperty list int int corners\nend_header\n",
                         {"s.ply: element tristrips has no list property vertex_indices"}));
  EXPECT_TRUE(read_fails(dec::io::read_ply, "s.ply", head + "1\nproperty int vertex_indices\nend_header\n",
                         {"s.ply: element tristrips: vertex_indices is not a list of integers"}));
  EXPECT_TRUE(read_fails(dec::io::read_ply, "s.ply", head + "0\nproperty list int int vertex_indices\nend_header\n",
                         {"s.ply: element tristrips has count 0: empty mesh"}));
}

// ============================================================================
// STL
// ============================================================================

const char* const ascii_square =
    "solid square\n"
    "  facet normal 0 0 1\n"
    "    outer loop\n"
    "      vertex 0 0 0\n"
    "      vertex 1 0 0\n"
    "      vertex 1 1 -0\n"
    "    endloop\n"
    "  endfacet\n"
    "  FACET NORMAL nan nan nan\n"  // keywords in any case; the normal is not read
    "    OUTER LOOP\n"
    "      VERTEX 0 0 -0\n"
    "      VERTEX 1 1 0\n"
    "      VERTEX 0 1 0\n"
    "    ENDLOOP\n"
    "  ENDFACET\n"
    "endsolid square\n";

TEST(StlRead, AsciiCornersMergeAtExactlyEqualPositionsWithMinusZeroEqualToZero) {
  const Mesh m = stl(ascii_square);
  EXPECT_EQ(m.vertices.rows(), 4);
  EXPECT_EQ(m.simplices, rows({{0, 1, 2}, {0, 2, 3}}));  // vertices by first appearance
  EXPECT_TRUE(m.renumbered);
  EXPECT_EQ(m.element_name, "facet");
  ASSERT_EQ(m.warnings.size(), 1u) << warnings_of(m);
  EXPECT_EQ(m.warnings[0], "merged 6 corners into 4 vertices at exactly equal positions");
  EXPECT_EQ(m.complex().num_simplices(1), 5);
}

TEST(StlRead, BinaryIsDetectedBySizeEvenWhenTheHeaderStartsWithSolid) {
  const std::vector<std::array<float, 9>> triangles = {{0, 0, 0, 1, 0, 0, 1, 1, 0}, {0, 0, 0, 1, 1, 0, 0, 1, 0}};
  for (const std::string header : {"solid trap: this is binary", "", "binary"}) {
    const Mesh m = stl(binary_stl(header, triangles));
    EXPECT_EQ(m.vertices.rows(), 4) << header;
    EXPECT_EQ(m.simplices, rows({{0, 1, 2}, {0, 2, 3}})) << header;
    EXPECT_TRUE(has_warning(m, "merged 6 corners into 4 vertices")) << warnings_of(m);
  }
}

TEST(StlRead, SeveralSolidsAreSelectedByNameOrIndex) {
  const std::string facet =
      " facet normal 0 0 1\n  outer loop\n   vertex 0 0 0\n   vertex 1 0 0\n   vertex 0 1 0\n  endloop\n endfacet\n";
  const std::string moved =
      " facet normal 0 0 1\n  outer loop\n   vertex 5 0 0\n   vertex 6 0 0\n   vertex 5 1 0\n  endloop\n endfacet\n";
  const std::string text =
      "solid a\n" + facet + "endsolid a\nsolid b\n" + moved + "endsolid\nsolid a\n" + moved + facet + "endsolid a\n";
  EXPECT_EQ(stl(text).simplices.rows(), 4);
  ReadOptions options;
  options.mesh_name = "b";
  Mesh b = stl(text, options);
  EXPECT_EQ(b.vertices(0, 0), 5.0);
  EXPECT_TRUE(has_warning(b, "read solid 'b' only, of 3 solids ('a', 'b', 'a')")) << warnings_of(b);
  options.mesh_name = "a";
  EXPECT_EQ(stl(text, options).simplices.rows(), 3);
  options.mesh_name.clear();
  options.mesh_index = 2;
  EXPECT_EQ(stl(text, options).simplices.rows(), 2);
  options.mesh_index = 3;
  EXPECT_TRUE(
      read_fails(dec::io::read_stl, "s.stl", text, {"mesh index 3 out of range: the file has 3 solids"}, options));
  options.mesh_index = -1;
  options.mesh_name = "c";
  EXPECT_TRUE(read_fails(dec::io::read_stl, "s.stl", text, {"no solid named 'c'"}, options));
}

// A grid of n × n squares in the plane z = 1, every corner of each facet
// perturbed by up to `jitter` (relative to the unit grid), as binary STL.
std::string jittered_grid(int n, double jitter, std::mt19937& rng) {
  std::uniform_real_distribution<double> noise(-jitter, jitter);
  std::vector<std::array<float, 9>> triangles;
  auto corner = [&](int i, int j, float* out) {
    out[0] = static_cast<float>(i + noise(rng));
    out[1] = static_cast<float>(j + noise(rng));
    out[2] = 1.0f;
  };
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      std::array<float, 9> a, b;
      corner(i, j, &a[0]), corner(i + 1, j, &a[3]), corner(i + 1, j + 1, &a[6]);
      corner(i, j, &b[0]), corner(i + 1, j + 1, &b[3]), corner(i, j + 1, &b[6]);
      triangles.push_back(a);
      triangles.push_back(b);
    }
  }
  return binary_stl("jittered grid", triangles);
}

TEST(StlRead, ToleranceMergesNearbyCornersAndReportsBothCounts) {
  std::mt19937 rng(7);
  const int n = 20;
  const std::string bytes = jittered_grid(n, 1e-4, rng);
  // Without a tolerance hardly anything merges, and facets stay disjoint.
  const Mesh exact = stl(bytes);
  EXPECT_GT(exact.vertices.rows(), 5 * n * n);
  ReadOptions options;
  options.merge_tolerance = 1e-3;  // × diagonal 20√2 ≈ 0.028: far above the jitter, far below the spacing
  const Mesh merged = stl(bytes, options);
  EXPECT_EQ(merged.vertices.rows(), (n + 1) * (n + 1));
  EXPECT_EQ(merged.simplices.rows(), 2 * n * n);
  EXPECT_TRUE(has_warning(merged, "merged 2,400 corners into ")) << warnings_of(merged);
  EXPECT_TRUE(has_warning(merged, "vertices into 441 closer than merge_tolerance 0.001 × the bounding-box diagonal"))
      << warnings_of(merged);
  EXPECT_EQ(merged.complex().euler_characteristic(), 1);  // a disk: the merge closed every seam
  // Deterministic: the same file merges the same way.
  EXPECT_EQ(stl(bytes, options).simplices, merged.simplices);
  // A tolerance that swallows a facet is an error naming it.
  options.merge_tolerance = 0.1;
  EXPECT_TRUE(read_fails(dec::io::read_stl, "g.stl", bytes, {"g.stl: facet 0: corners", "merge within merge_tolerance"},
                         options));
  options.merge_tolerance = 1e300;  // merges everything, without overflow
  EXPECT_TRUE(read_fails(dec::io::read_stl, "g.stl", bytes, {"g.stl: facet 0: corners"}, options));
  options.merge_tolerance = -1;
  EXPECT_TRUE(read_fails(dec::io::read_stl, "g.stl", bytes, {"merge_tolerance -1 must be finite"}, options));
}

TEST(StlReadErrors, EachNamesFileFacetAndReason) {
  const std::string zero_area =
      "solid z\n facet normal 0 0 0\n  outer loop\n   vertex 0 0 0\n   vertex 1 0 0\n   vertex -0 0 0\n  endloop\n "
      "endfacet\nendsolid\n";
  EXPECT_TRUE(read_fails(dec::io::read_stl, "z.stl", zero_area,
                         {"z.stl:2: facet 0: corners 1 and 3 are at the same position (0, 0, 0) (a zero-area facet)"}));
  EXPECT_TRUE(read_fails(dec::io::read_stl, "z.stl", binary_stl("", {{0, 0, 0, 1, 0, 0, 1, 0, 0}}),
                         {"z.stl: facet 0: corners 2 and 3 are at the same position (1, 0, 0)"}));
  EXPECT_TRUE(read_fails(dec::io::read_stl, "z.stl",
                         binary_stl("", {{0, 0, 0, 1, 0, 0, 0, std::numeric_limits<float>::infinity(), 0}}),
                         {"z.stl: facet 0 (byte 84): corner 3 (0, inf, 0) has a coordinate that is not finite"}));
  const std::string square = ascii_square;
  EXPECT_TRUE(read_fails(dec::io::read_stl, "a.stl", square.substr(0, square.size() - 27),
                         {"a.stl:14: facet 1: unexpected end of file (expected 'endfacet')"}));
  EXPECT_TRUE(read_fails(dec::io::read_stl, "a.stl", square.substr(0, square.size() - 16),
                         {"a.stl:15: unexpected end of file in solid 'square' (no endsolid)"}));
  std::string four = square;
  four.insert(four.find("    endloop"), "      vertex 3 3 3\n");
  EXPECT_TRUE(read_fails(dec::io::read_stl, "a.stl", four, {"a.stl:7: facet 0: a loop of more than 3 vertices"}));
  std::string bad_number = square;
  bad_number.replace(bad_number.find("1 1 -0"), 6, "1 1 x");
  EXPECT_TRUE(
      read_fails(dec::io::read_stl, "a.stl", bad_number, {"a.stl:6: facet 0: vertex coordinate 'x' is not a number"}));
  EXPECT_TRUE(read_fails(dec::io::read_stl, "a.stl", "solid x\nendsolid x\n", {"a.stl: no facets: empty mesh"}));
  EXPECT_TRUE(read_fails(dec::io::read_stl, "a.stl", "", {"a.stl: empty file"}));
  EXPECT_TRUE(read_fails(dec::io::read_stl, "a.stl", "hello", {"a.stl: not an STL file"}));
  // Binary whose size does not match its count: truncated.
  std::string binary = binary_stl("", {{0, 0, 0, 1, 0, 0, 0, 1, 0}, {0, 0, 0, 1, 0, 0, 0, 0, 1}});
  EXPECT_TRUE(read_fails(dec::io::read_stl, "b.stl", binary.substr(0, binary.size() - 1),
                         {"b.stl: binary STL: the header announces 2 triangles, which take 84 + 50 × 2 = 184 bytes, "
                          "but the file has 183"}));
  // ... and a truncated binary STL that starts with "solid": the ascii
  // error says what the size would have to be.
  binary = binary_stl("solid trap", {{0, 0, 0, 1, 0, 0, 0, 1, 0}, {0, 0, 0, 1, 0, 0, 0, 0, 1}});
  EXPECT_TRUE(
      read_fails(dec::io::read_stl, "b.stl", binary.substr(0, binary.size() - 1),
                 {"b.stl:1: unexpected end of file in solid 'trap", "read as ascii STL", "84 + 50 × 2 = 184 bytes"}));
  ReadOptions named;
  named.mesh_name = "x";
  EXPECT_TRUE(
      read_fails(dec::io::read_stl, "b.stl", binary, {"no mesh named 'x': binary STL holds one unnamed mesh"}, named));
}

// ============================================================================
// Writers and round trips
// ============================================================================

struct Format {
  std::string extension;
  bool binary;
};

TEST(SurfaceRoundTrip, ObjOffPlyKeepVerticesBitForBitAndFacesInOrder) {
  const Mesh mesh = awkward_mesh();
  for (const Format& format : {Format{"obj", false}, Format{"off", false}, Format{"ply", false}, Format{"ply", true}}) {
    SCOPED_TRACE(format.extension + (format.binary ? " binary" : " ascii"));
    const std::string path =
        temp_path(std::string("round-trip") + (format.binary ? "-binary." : ".") + format.extension);
    WriteOptions options;
    options.binary = format.binary;
    dec::io::write_mesh(path, mesh, options);
    const Mesh back = dec::io::read_mesh(path);
    expect_same_positions(mesh.vertices, back.vertices);
    EXPECT_EQ(back.simplices, mesh.simplices);
    EXPECT_EQ(back.source, path);
    // read_mesh adds the one unused-vertex warning; the readers add nothing.
    ASSERT_EQ(back.warnings.size(), 1u) << warnings_of(back);
    EXPECT_NE(back.warnings[0].find("1 of 5 vertices are used by no element"), std::string::npos);
  }
}

TEST(SurfaceRoundTrip, StlKeepsEveryCornerUpToTheMergeRenumbering) {
  Mesh mesh = dec::icosphere(2);
  mesh.vertices.row(0) << 0.1, 1.0 / 3.0, -0.0;  // digits that need all 17 places
  for (const bool binary : {false, true}) {
    SCOPED_TRACE(binary ? "binary" : "ascii");
    const std::string path = temp_path(binary ? "round-trip-binary.stl" : "round-trip.stl");
    WriteOptions options;
    options.binary = binary;
    dec::io::write_stl(path, mesh, options);
    if (binary) {
      EXPECT_NE(read_whole(path).substr(0, 5), "solid");
    }
    const Mesh back = dec::io::read_stl(path);
    ASSERT_EQ(back.simplices.rows(), mesh.simplices.rows());
    EXPECT_EQ(back.vertices.rows(), mesh.vertices.rows());
    for (Eigen::Index t = 0; t < mesh.simplices.rows(); ++t) {
      for (int k = 0; k < 3; ++k) {
        for (int c = 0; c < 3; ++c) {
          const double original = mesh.vertices(mesh.simplices(t, k), c);
          const double read = back.vertices(back.simplices(t, k), c);
          if (binary) {
            ASSERT_EQ(static_cast<float>(original), static_cast<float>(read)) << "facet " << t;
          } else {
            ASSERT_TRUE(same_bits(original + 0.0, read + 0.0)) << "facet " << t << ": " << original << " vs " << read;
          }
        }
      }
    }
    EXPECT_TRUE(has_warning(back, "merged 960 corners into 162 vertices")) << warnings_of(back);
  }
}

TEST(SurfaceRoundTrip, TwoDimensionalPositionsAreWrittenWithZeroZ) {
  const Mesh plane = dec::regular_plane(2);
  for (const std::string extension : {"obj", "off", "ply", "stl"}) {
    const std::string path = temp_path("plane." + extension);
    dec::io::write_mesh(path, plane);
    const Mesh back = dec::io::read_mesh(path);
    ASSERT_EQ(back.vertices.cols(), 3) << extension;
    EXPECT_EQ(back.vertices.col(2).cwiseAbs().maxCoeff(), 0.0) << extension;
    EXPECT_EQ(back.simplices.rows(), plane.simplices.rows()) << extension;
  }
}

TEST(SurfaceRoundTrip, OffKeepsFourAndMoreDimensions) {
  Mesh mesh = awkward_mesh();
  for (const int dimension : {4, 6}) {
    mesh.vertices.conservativeResize(Eigen::NoChange, dimension);
    mesh.vertices.rightCols(dimension - 3).setConstant(-2.5);
    std::ostringstream out;
    dec::io::write_off(out, mesh);
    const Mesh back = off(out.str());
    expect_same_positions(mesh.vertices, back.vertices);
    EXPECT_EQ(back.simplices, mesh.simplices);
  }
}

TEST(SurfaceRoundTrip, ObjKeepsOneDimensionalComplexes) {
  Mesh path;
  path.vertices.resize(3, 3);
  path.vertices << 0, 0, 0, 1, 0, 0, 1, 1, 0.5;
  path.simplices = rows({{0, 1}, {1, 2}});
  std::ostringstream out;
  dec::io::write_obj(out, path);
  const Mesh back = obj(out.str());
  EXPECT_EQ(back.simplices, path.simplices);
  expect_same_positions(path.vertices, back.vertices);
}

TEST(SurfaceWrite, PlyWritesVertexAndFaceFieldsAsDoubleProperties) {
  const Mesh mesh = awkward_mesh();  // row 4 unused: its value is NaN
  WriteOptions options;
  options.fields = {{"temperature", 0, Eigen::Vector4d(1.5, 2.5, 3.5, 4.5)}, {"area", 2, Eigen::Vector2d(0.25, 0.75)}};
  std::ostringstream out;
  dec::io::write_ply(out, mesh, options);
  const std::string text = out.str();
  EXPECT_NE(text.find("property double z\nproperty double temperature\nelement face 2\n"), std::string::npos) << text;
  EXPECT_NE(text.find("vertex_indices\nproperty double area\nend_header\n"), std::string::npos) << text;
  EXPECT_NE(text.find(" 4.5\n42 42 42 nan\n3 0 1 2 0.25\n3 0 2 3 0.75\n"), std::string::npos) << text;
  const Mesh back = ply(text);
  expect_same_positions(mesh.vertices, back.vertices);
  EXPECT_TRUE(has_warning(back, "properties: vertex temperature; face area")) << warnings_of(back);
  options.binary = true;
  std::ostringstream binary;
  dec::io::write_ply(binary, mesh, options);
  const Mesh binary_back = ply(binary.str());
  expect_same_positions(mesh.vertices, binary_back.vertices);
  EXPECT_EQ(binary_back.simplices, mesh.simplices);
}

TEST(SurfaceWrite, ObjWritesOneVertexFieldAsTheTextureCoordinate) {
  const Mesh mesh = awkward_mesh();
  WriteOptions options;
  options.fields = {{"u", 0, Eigen::Vector4d(0, 0.25, 0.5, 1)}};
  std::ostringstream out;
  dec::io::write_obj(out, mesh, options);
  const std::string text = out.str();
  EXPECT_NE(text.find("# vt u-coordinate = field 'u'"), std::string::npos) << text;
  EXPECT_NE(text.find("vt 0.25 0\nvt 0.5 0\nvt 1 0\nvt nan 0\nf 1/1 2/2 3/3\n"), std::string::npos) << text;
  const Mesh back = obj(text);
  EXPECT_EQ(back.simplices, mesh.simplices);
}

TEST(SurfaceWriteErrors, WhatAFormatCannotHoldIsRejectedBeforeTheFileIsCreated) {
  const Mesh mesh = awkward_mesh();
  auto rejects = [](const std::string& file, const Mesh& m, const WriteOptions& options,
                    const std::vector<std::string>& parts) {
    const std::string path = temp_path(file);
    std::filesystem::remove(path);
    std::vector<std::string> all = parts;
    all.push_back(path);
    EXPECT_TRUE(throws_file_error([&] { dec::io::write_mesh(path, m, options); }, all));
    EXPECT_FALSE(std::filesystem::exists(path)) << path;
  };
  WriteOptions field;
  field.fields = {{"f", 0, Eigen::Vector4d::Zero()}};
  rejects("fields.off", mesh, field, {"the OFF format cannot hold field 'f'"});
  rejects("fields.stl", mesh, field, {"the STL format cannot hold field 'f'"});
  WriteOptions two = field;
  two.fields.push_back({"g", 0, Eigen::Vector4d::Zero()});
  rejects("two.obj", mesh, two, {"field 'g' is a second one"});
  WriteOptions edge;
  edge.fields = {{"flow", 1, Eigen::VectorXd::Zero(5)}};
  rejects("edge.ply", mesh, edge, {"not field 'flow' of degree 1"});
  rejects("edge.obj", mesh, edge, {"not field 'flow' of degree 1"});
  WriteOptions short_field;
  short_field.fields = {{"t", 0, Eigen::Vector3d::Zero()}};
  rejects("short.ply", mesh, short_field, {"field 't' of degree 0 has 3 values; the complex has 4 vertices"});
  WriteOptions short_face;
  short_face.fields = {{"a", 2, Eigen::Vector3d::Zero()}};
  rejects("short-face.ply", mesh, short_face, {"field 'a' of degree 2 has 3 values; the mesh has 2 top simplices"});
  WriteOptions clash;
  clash.fields = {{"x", 0, Eigen::Vector4d::Zero()}};
  rejects("clash.ply", mesh, clash, {"field 'x': the PLY vertex element already has a property of that name"});
  clash.fields = {{"two words", 0, Eigen::Vector4d::Zero()}};
  rejects("words.ply", mesh, clash, {"field 'two words': a PLY property name is one word"});

  Mesh tetrahedron;
  tetrahedron.vertices = Eigen::MatrixXd::Identity(4, 3);
  tetrahedron.simplices = rows({{0, 1, 2, 3}});
  for (const std::string extension : {"obj", "off", "ply", "stl"}) {
    rejects("tet." + extension, tetrahedron, {}, {"not 3-simplices"});
  }
  Mesh four_d = mesh;
  four_d.vertices.conservativeResize(Eigen::NoChange, 4);
  four_d.vertices.col(3).setZero();
  for (const std::string extension : {"obj", "ply", "stl"}) {
    rejects("4d." + extension, four_d, {}, {"positions, not 4D"});
  }
  Mesh not_finite = mesh;
  not_finite.vertices(2, 1) = std::nan("");
  rejects("nan.obj", not_finite, {}, {"vertex 2 has a coordinate that is not finite"});
  Mesh out_of_range = mesh;
  out_of_range.simplices(1, 2) = 5;
  rejects("range.ply", out_of_range, {}, {"simplex 1: vertex 5 is not a row of the 5 vertices"});
  rejects("empty.off", Mesh{}, {}, {"no top simplices to write"});
  Mesh huge = mesh;
  huge.vertices(2, 2) = 1e300;
  WriteOptions binary;
  binary.binary = true;
  rejects("huge.stl", huge, binary, {"vertex 2: coordinate 1e+300 does not fit binary STL's float32"});
}

TEST(SurfaceRead, WindowsLineEndingsReadTheSame) {
  auto crlf = [](const std::string& text) {
    std::string out;
    for (const char c : text) out += c == '\n' ? std::string("\r\n") : std::string(1, c);
    return out;
  };
  const std::vector<std::pair<TextReader, std::string>> files = {
      {dec::io::read_obj, three_objects},
      {dec::io::read_off, "OFF\n4 2 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n3 0 1 2\n3 0 2 3\n"},
      {dec::io::read_ply, ascii_ply},
      {dec::io::read_ply, binary_ply(true)},  // the header only: binary data is not text
      {dec::io::read_stl, ascii_square}};
  ReadOptions named;
  named.mesh_name = "second";
  for (const auto& [reader, text] : files) {
    const bool binary = text.find("binary_big_endian") != std::string::npos;
    const std::string converted =
        binary ? crlf(text.substr(0, text.find("end_header\n") + 11)) + text.substr(text.find("end_header\n") + 11)
               : crlf(text);
    const Mesh lf = reader(text, "lf", {}), windows = reader(converted, "crlf", {});
    EXPECT_EQ(windows.vertices, lf.vertices) << text.substr(0, 20);
    EXPECT_EQ(windows.simplices, lf.simplices) << text.substr(0, 20);
    EXPECT_EQ(windows.warnings, lf.warnings) << text.substr(0, 20);
  }
  EXPECT_EQ(obj(crlf(three_objects), named).simplices, rows({{1, 3, 2}}));  // "second\r" is "second"
}

// ============================================================================
// Registry, shipped bad files, robustness
// ============================================================================

TEST(SurfaceRegistry, ReadMeshDispatchesOnTheExtensionAndTheComplexBuilds) {
  for (const std::string format : {"obj", "off", "ply", "stl"}) {
    const auto readable = dec::io::readable_formats();
    const auto writable = dec::io::writable_formats();
    EXPECT_NE(std::find(readable.begin(), readable.end(), format), readable.end()) << format;
    EXPECT_NE(std::find(writable.begin(), writable.end(), format), writable.end()) << format;
    EXPECT_EQ(dec::io::format_of("x." + format), format);
  }
  const std::string path = temp_path("sphere.OBJ");  // extensions match in any case
  dec::io::write_mesh(path, dec::icosphere(1));
  const Mesh m = dec::io::read_mesh(path);
  EXPECT_EQ(m.simplices.rows(), 80);
  EXPECT_EQ(m.complex().euler_characteristic(), 2);
  // The stream overloads name the mesh as told.
  std::ifstream in(path, std::ios::binary);
  EXPECT_EQ(dec::io::read_obj(in, "the sphere").source, "the sphere");
  ReadOptions as_obj;
  as_obj.format = "obj";
  EXPECT_EQ(dec::io::read_mesh(write_temp("sphere.txt", read_whole(path)), as_obj).simplices.rows(), 80);
}

TEST(BadSurfaceFiles, EachIsRejectedWithItsNameAndReason) {
  // Per file: what follows its path in the message, then other parts.
  const std::map<std::string, std::vector<std::string>> reasons = {
      {"bad-index-out-of-range.obj", {":6: face 2: vertex index 9 out of range 1..3"}},
      {"bad-truncated.off", {":8: unexpected end of file in the vertices (read 5 of 8)"}},
      {"bad-polygon.off", {":7: face 0: a polygon of 4 corners"}},
      {"bad-truncated-binary.ply", {": face 1 (byte 235): unexpected end of file in property vertex_indices"}},
      {"bad-nan-coordinate.ply", {":11: vertex 1: property y: coordinate 'nan' is not a finite number"}},
      {"bad-zero-area-facet.stl", {":9: facet 1: corners 1 and 3 are at the same position (1, 0, 0)"}},
      {"bad-truncated-binary.stl", {":1: unexpected end of file in solid", "84 + 50 × 3 = 234 bytes"}},
  };
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(DEC_SOURCE_DIR "/meshes/bad")) {
    const std::string file = entry.path().filename().string();
    const std::string extension = entry.path().extension().string();
    if (file.rfind("bad-", 0) != 0 ||
        (extension != ".obj" && extension != ".off" && extension != ".ply" && extension != ".stl")) {
      continue;
    }
    ++files;
    const std::string path = entry.path().string();
    std::vector<std::string> parts = {path + ":"};
    if (const auto reason = reasons.find(file); reason != reasons.end()) {
      parts = reason->second;
      parts.front() = path + parts.front();
    }
    EXPECT_TRUE(throws_file_error([&] { dec::io::read_mesh(path); }, parts)) << file;
  }
  EXPECT_GE(files, static_cast<int>(reasons.size()));
}

TEST(SurfaceReadErrors, MissingFileNamesFileAndSystemReason) {
  for (const std::string extension : {"obj", "off", "ply", "stl"}) {
    const std::string path = temp_path("does-not-exist." + extension);
    EXPECT_TRUE(throws_file_error([&] { dec::io::read_mesh(path); }, {"cannot open '" + path + "'"}));
  }
}

TEST(SurfaceRead, AFileWhoseSizeIsNotKnownInAdvanceReadsTheSame) {
  // A named pipe has no size to read at once: the reader reads it in
  // chunks; more than one chunk (64 KB) of comments before the data.
  const std::string text = std::string(100000, '#') + "\nOFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
  const std::string path = temp_path("pipe.off");
  std::remove(path.c_str());
  ASSERT_EQ(::mkfifo(path.c_str(), 0600), 0) << std::strerror(errno);
  std::thread writer([&] { std::ofstream(path, std::ios::binary) << text; });
  Mesh mesh;
  EXPECT_NO_THROW(mesh = dec::io::read_off(path));
  writer.join();
  std::remove(path.c_str());
  EXPECT_EQ(mesh.vertices, dec::io::read_off(text, "text").vertices);
  EXPECT_EQ(mesh.simplices.rows(), 1);
}

// Valid files of every reader, small enough to truncate at every length.
std::vector<std::pair<TextReader, std::string>> valid_files() {
  const Mesh sphere = dec::icosphere(0);
  auto written = [&](void (*writer)(std::ostream&, const Mesh&, const WriteOptions&), bool binary) {
    std::ostringstream out;
    WriteOptions options;
    options.binary = binary;
    writer(out, sphere, options);
    return out.str();
  };
  return {
      {dec::io::read_obj, three_objects},
      {dec::io::read_obj, "v 0 0 0 1\nv 1 0 0\nv 1 1 0 1 0 0\nv 0 1 0\nf 1/1/1 2//1 -2/1\nl 1 2 3\nf 4 1 2 3\n"},
      {dec::io::read_obj, l_shape_obj},
      {dec::io::read_off, l_shape_off},
      {dec::io::read_ply, strips_ply(Encoding::Ascii)},
      {dec::io::read_ply, strips_ply(Encoding::LittleEndian)},
      {dec::io::read_ply, strips_ply(Encoding::BigEndian)},
      {dec::io::read_obj, written(dec::io::write_obj, false)},
      {dec::io::read_off,
       "COFF\n# c\n4 2 0\n0 0 0 1 1 1 1\n1 0 0 1 1 1 1\n1 1 0 1 1 1 1\n0 1 0 1 1 1 1\n4 0 1 2 3 255 0 0\n3 1 3 0\n"},
      {dec::io::read_off, written(dec::io::write_off, false)},
      {dec::io::read_ply, ascii_ply},
      {dec::io::read_ply, binary_ply(false)},
      {dec::io::read_ply, binary_ply(true)},
      {dec::io::read_ply, written(dec::io::write_ply, true)},
      {dec::io::read_stl, ascii_square},
      {dec::io::read_stl, written(dec::io::write_stl, true)},
      {dec::io::read_stl, binary_stl("solid", {{0, 0, 0, 1, 0, 0, 1, 1, 0}, {0, 0, 0, 1, 1, 0, 0, 1, 0}})},
  };
}

// Reads `bytes`, builds the complex of what was read; nothing but
// InputError (FileError is one) may come out.
::testing::AssertionResult only_input_errors(TextReader reader, const std::string& bytes, ReadOptions options) {
  try {
    const Mesh mesh = reader(bytes, "fuzz", options);
    mesh.complex();
  } catch (const dec::InputError&) {
  } catch (const std::exception& e) {
    return ::testing::AssertionFailure() << "threw " << typeid(e).name() << ": " << e.what();
  } catch (...) {
    return ::testing::AssertionFailure() << "threw a non-standard exception";
  }
  return ::testing::AssertionSuccess();
}

TEST(SurfaceReadErrors, TruncatedAndCorruptedFilesOnlyEverThrowInputErrors) {
  const auto start = std::chrono::steady_clock::now();
  std::mt19937 rng(2024);
  ReadOptions triangulate;
  triangulate.triangulate = true;
  triangulate.merge_tolerance = 1e-3;
  int variants = 0;
  for (const auto& [reader, file] : valid_files()) {
    ASSERT_TRUE(only_input_errors(reader, file, {}));
    EXPECT_NO_THROW(reader(file, "valid", triangulate).complex()) << file.substr(0, 40);
    const std::size_t step = std::max<std::size_t>(1, file.size() / 400);
    for (std::size_t length = 0; length < file.size(); length += step, ++variants) {
      ASSERT_TRUE(only_input_errors(reader, file.substr(0, length), {})) << "truncated at " << length;
    }
    std::uniform_int_distribution<std::size_t> where(0, file.size() - 1);
    std::uniform_int_distribution<int> byte(0, 255), flips(1, 4);
    const char interesting[] = {'\0', '\n', ' ', '-', '/', '9', '0', 'e', '\xff', '\x80'};
    std::uniform_int_distribution<std::size_t> pick(0, sizeof interesting - 1);
    for (int trial = 0; trial < 1500; ++trial, ++variants) {
      std::string corrupted = file;
      for (int f = flips(rng); f > 0; --f) {
        corrupted[where(rng)] = trial % 2 ? static_cast<char>(byte(rng)) : interesting[pick(rng)];
      }
      ASSERT_TRUE(only_input_errors(reader, corrupted, trial % 3 ? ReadOptions{} : triangulate)) << "trial " << trial;
    }
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_GT(variants, 20000);
  EXPECT_LT(seconds, 5.0) << variants << " variants";
}

}  // namespace
