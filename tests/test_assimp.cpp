// The assimp component: scenes become meshes with merged corners, node
// transformations applied, polygons only on request, and clear errors.

#include <dec/assimp/assimp_io.hpp>
#include <dec/error.hpp>
#include <dec/examples.hpp>
#include <dec/io/mesh_io.hpp>

#include "test_support.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace {

using dec::Mesh;
namespace fs = std::filesystem;

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / "dec_test_assimp";
  fs::create_directories(dir);
  return dir / name;
}

void write_text(const fs::path& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

std::string base64(const std::vector<unsigned char>& bytes) {
  static const char* table = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    const unsigned v = (bytes[i] << 16) | ((i + 1 < bytes.size() ? bytes[i + 1] : 0) << 8) |
                       (i + 2 < bytes.size() ? bytes[i + 2] : 0);
    out += table[(v >> 18) & 63];
    out += table[(v >> 12) & 63];
    out += i + 1 < bytes.size() ? table[(v >> 6) & 63] : '=';
    out += i + 2 < bytes.size() ? table[v & 63] : '=';
  }
  return out;
}

// A glTF 2.0 scene (embedded buffer): one mesh "square" of two triangles
// over four vertices, instanced by two nodes, the second translated by
// (10, 0, 0); a third node "tri" holds a lone triangle mesh.
std::string gltf_scene() {
  const float positions[] = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0,  // square
                             0, 0, 5, 1, 0, 5, 0, 1, 5};          // tri
  const std::uint16_t indices[] = {0, 1, 2, 0, 2, 3, 0, 1, 2};
  std::vector<unsigned char> bytes(sizeof positions + sizeof indices);
  std::memcpy(bytes.data(), positions, sizeof positions);
  std::memcpy(bytes.data() + sizeof positions, indices, sizeof indices);
  const std::string uri = "data:application/octet-stream;base64," + base64(bytes);
  return R"({"asset":{"version":"2.0"},"scene":0,"scenes":[{"nodes":[0,1,2]}],
 "nodes":[{"name":"a","mesh":0},{"name":"b","mesh":0,"translation":[10,0,0]},{"name":"tri","mesh":1}],
 "meshes":[{"name":"square","primitives":[{"attributes":{"POSITION":0},"indices":1}]},
           {"name":"lonely","primitives":[{"attributes":{"POSITION":2},"indices":3}]}],
 "buffers":[{"byteLength":)" + std::to_string(bytes.size()) + R"(,"uri":")" + uri + R"("}],
 "bufferViews":[{"buffer":0,"byteOffset":0,"byteLength":48},{"buffer":0,"byteOffset":84,"byteLength":12},
                {"buffer":0,"byteOffset":48,"byteLength":36},{"buffer":0,"byteOffset":96,"byteLength":6}],
 "accessors":[{"bufferView":0,"componentType":5126,"count":4,"type":"VEC3","min":[0,0,0],"max":[1,1,0]},
              {"bufferView":1,"componentType":5123,"count":6,"type":"SCALAR"},
              {"bufferView":2,"componentType":5126,"count":3,"type":"VEC3","min":[0,0,5],"max":[1,1,5]},
              {"bufferView":3,"componentType":5123,"count":3,"type":"SCALAR"}]})";
}

TEST(Assimp, SceneNodesAreTransformedAndInstancesCopied) {
  const fs::path path = scratch("scene.gltf");
  write_text(path, gltf_scene());
  const Mesh mesh = dec::assimp::read(path.string());
  EXPECT_TRUE(mesh.renumbered);
  EXPECT_EQ(mesh.simplices.rows(), 5);  // two squares of two, one triangle
  EXPECT_EQ(mesh.vertices.rows(), 11);  // 4 + 4 + 3 after the merge
  // The translated instance sits at x in [10, 11].
  EXPECT_EQ(mesh.vertices.col(0).maxCoeff(), 11.0);
  const dec::SimplicialComplex K = mesh.complex();
  EXPECT_EQ(K.vertex_components().count, 3);
  ASSERT_FALSE(mesh.warnings.empty());
  EXPECT_NE(mesh.warnings.front().find("renumbers"), std::string::npos);
}

TEST(Assimp, MeshOrNodeIsPickedByNameOrIndex) {
  const fs::path path = scratch("pick.gltf");
  write_text(path, gltf_scene());
  dec::io::ReadOptions options;
  options.mesh_name = "tri";  // a node's name
  EXPECT_EQ(dec::assimp::read(path.string(), options).simplices.rows(), 1);
  options.mesh_name = "square";  // a mesh's name: both of its instances
  EXPECT_EQ(dec::assimp::read(path.string(), options).simplices.rows(), 4);
  options.mesh_name.clear();
  options.mesh_index = 1;
  EXPECT_EQ(dec::assimp::read(path.string(), options).simplices.rows(), 1);
  options.mesh_index = 7;
  dec::test::expect_input_error([&] { dec::assimp::read(path.string(), options); },
                                {path.string(), "no mesh at index 7", "the scene has 2"});
  options.mesh_index = -1;
  options.mesh_name = "nothing";
  dec::test::expect_input_error([&] { dec::assimp::read(path.string(), options); },
                                {path.string(), "no mesh or node named 'nothing'"});
}

TEST(Assimp, CornersMergeExactlyOrWithinTheTolerance) {
  // An icosphere written with one vertex per face corner; one corner is
  // moved by 1e-5 so that only a tolerance merge closes the surface.
  const dec::Mesh sphere = dec::icosphere(1);
  std::string obj;
  int corner = 0;
  for (Eigen::Index t = 0; t < sphere.simplices.rows(); ++t) {
    for (int i = 0; i < 3; ++i) {
      const auto p = sphere.vertices.row(sphere.simplices(t, i));
      const double wobble = (t == 0 && i == 0) ? 1e-5 : 0.0;  // assimp keeps floats
      char line[128];
      std::snprintf(line, sizeof line, "v %.17g %.17g %.17g\n", p[0] + wobble, p[1], p[2]);
      obj += line;
    }
    obj += "f " + std::to_string(corner + 1) + " " + std::to_string(corner + 2) + " " + std::to_string(corner + 3) + "\n";
    corner += 3;
  }
  const fs::path path = scratch("soup.obj");
  write_text(path, obj);
  const Mesh exact = dec::assimp::read(path.string());
  EXPECT_EQ(exact.vertices.rows(), sphere.vertices.rows() + 1);
  EXPECT_TRUE(exact.complex().boundary_complex().has_value());  // the moved corner opens it
  dec::io::ReadOptions options;
  options.merge_tolerance = 1e-4;  // of the diagonal, 2: the merge radius is 2e-4
  const Mesh merged = dec::assimp::read(path.string(), options);
  EXPECT_EQ(merged.vertices.rows(), sphere.vertices.rows());
  EXPECT_FALSE(merged.complex().boundary_complex().has_value());  // closed
  EXPECT_NE(merged.warnings.front().find("1 merges within the tolerance"), std::string::npos) << merged.warnings.front();
}

TEST(Assimp, PolygonsNeedTriangulationAndAreCounted) {
  const fs::path path = scratch("quad.obj");
  write_text(path, "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n");
  dec::test::expect_input_error([&] { dec::assimp::read(path.string()); },
                                {path.string(), "1 polygons with more than three corners", "triangulate"});
  dec::io::ReadOptions options;
  options.triangulate = true;
  const Mesh mesh = dec::assimp::read(path.string(), options);
  EXPECT_EQ(mesh.simplices.rows(), 2);
  EXPECT_EQ(mesh.vertices.rows(), 4);
  bool reported = false;
  for (const auto& w : mesh.warnings) reported = reported || w.find("triangulated 1 polygons") != std::string::npos;
  EXPECT_TRUE(reported);
}

// A PLY of one triangle strip over a ladder of 6 vertices (4 triangles),
// optionally after element face with one triangle.
std::string strip_ply(bool with_face) {
  std::string text = "ply\nformat ascii 1.0\ncomment a scan\nelement vertex 6\nproperty float x\nproperty float y\n"
                     "property float z\n";
  if (with_face) text += "element face 1\nproperty list uchar int vertex_indices\n";
  text += "element tristrips 1\nproperty list int int vertex_indices\nend_header\n"
          "0 0 0\n1 0 0\n0 1 0\n1 1 0\n0 2 0\n1 2 0\n";
  if (with_face) text += "3 0 1 2\n";
  return text + "6 0 1 2 3 4 5\n";
}

TEST(Assimp, FilesReadAsFewerFacesThanTheirHeaderDeclaresAreRefused) {
  // assimp 5.2 reads a tristrips list as one triangle, and succeeds.
  const fs::path strips = scratch("strips.ply");
  write_text(strips, strip_ply(false));
  dec::test::expect_input_error([&] { dec::assimp::read(strips.string()); },
                                {strips.string(), "the header declares element tristrips 1", "assimp read 1 face",
                                 "does not expand triangle strips", "dec's own reader"});
  const fs::path both = scratch("both.ply");
  write_text(both, strip_ply(true));
  dec::test::expect_input_error([&] { dec::assimp::read(both.string()); },
                                {both.string(), "element face 1, element tristrips 1"});
  // The core reads both.
  EXPECT_EQ(dec::io::read_mesh(strips.string()).simplices.rows(), 4);
  // Files whose counts agree still read, with the header checked.
  const fs::path off = scratch("quads.off");
  write_text(off, "# two quads\nOFF\n6 2 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n2 0 0\n2 1 0\n4 0 1 2 3\n4 1 4 5 2\n");
  dec::io::ReadOptions triangulate;
  triangulate.triangulate = true;
  EXPECT_EQ(dec::assimp::read(off.string(), triangulate).simplices.rows(), 4);
  const fs::path stl = scratch("sphere.stl");
  dec::io::WriteOptions binary;
  binary.binary = true;
  dec::io::write_mesh(stl.string(), dec::icosphere(1), binary);
  EXPECT_EQ(dec::assimp::read(stl.string()).simplices.rows(), 80);
  const fs::path ply = scratch("sphere.ply");
  dec::io::write_mesh(ply.string(), dec::icosphere(1));
  EXPECT_EQ(dec::assimp::read(ply.string()).simplices.rows(), 80);
}

TEST(Assimp, BadFilesAreNamedWithTheReason) {
  dec::test::expect_input_error([] { dec::assimp::read("/nonexistent/x.gltf"); },
                                {"/nonexistent/x.gltf", "No such file"});
  const fs::path garbage = scratch("garbage.gltf");
  write_text(garbage, "{ this is not json");
  dec::test::expect_input_error([&] { dec::assimp::read(garbage.string()); }, {garbage.string(), "assimp"});
}

TEST(Assimp, RegistersOnlyExtensionsWithoutABuiltInReader) {
  const std::vector<std::string> before = dec::io::readable_formats();
  const std::string obj_format = dec::io::format_of("x.obj");
  dec::assimp::register_formats();
  EXPECT_EQ(dec::io::format_of("x.obj"), obj_format);  // the core keeps OBJ
  EXPECT_EQ(dec::io::format_of("x.gltf"), "assimp");
  EXPECT_EQ(dec::io::format_of("x.DAE"), "assimp");
  const fs::path path = scratch("registry.gltf");
  write_text(path, gltf_scene());
  EXPECT_EQ(dec::io::read_mesh(path.string()).simplices.rows(), 5);
  dec::io::ReadOptions forced;
  forced.format = "assimp";
  const fs::path quad = scratch("forced.obj");
  write_text(quad, "v 0 0 0\nv 1 0 0\nv 1 1 0\nf 1 2 3\n");
  EXPECT_TRUE(dec::io::read_mesh(quad.string(), forced).renumbered);
}


// --- Hard limits (issue 19): what assimp reads without bound or drops in silence -----------------------------------

// A COLLADA square of two triangles; `primitive` replaces its <triangles>
// element, `positions` its float_array's attributes and values.
std::string collada_square(const std::string& primitive = R"(<triangles count="2"><input semantic="VERTEX" source="#verts" offset="0"/><p>0 1 2 0 2 3</p></triangles>)",
                           const std::string& array = R"(count="12">0 0 0 1 0 0 1 1 0 0 1 0)",
                           const std::string& accessor_count = "4") {
  return R"(<?xml version="1.0" encoding="utf-8"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
  <library_geometries>
    <geometry id="sq" name="square">
      <mesh>
        <source id="pos">
          <float_array id="pos-array" )" + array + R"(</float_array>
          <technique_common><accessor source="#pos-array" count=")" + accessor_count + R"(" stride="3">
            <param name="X" type="float"/><param name="Y" type="float"/><param name="Z" type="float"/>
          </accessor></technique_common>
        </source>
        <vertices id="verts"><input semantic="POSITION" source="#pos"/></vertices>
        <!-- a comment's <p>x</p> is not read -->
        )" + primitive + R"(
      </mesh>
    </geometry>
  </library_geometries>
  <library_visual_scenes><visual_scene id="s"><node id="n"><instance_geometry url="#sq"/></node></visual_scene>
  </library_visual_scenes>
  <scene><instance_visual_scene url="#s"/></scene>
</COLLADA>
)";
}

std::string triangles(const std::string& count, const std::string& p) {
  return R"(<triangles count=")" + count + R"("><input semantic="VERTEX" source="#verts" offset="0"/><p>)" + p +
         "</p></triangles>";
}

TEST(AssimpLimits, ColladaReadsWhenItsCountsAgree) {
  const fs::path path = scratch("square.dae");
  write_text(path, collada_square());
  EXPECT_EQ(dec::assimp::read(path.string()).simplices.rows(), 2);
  const fs::path poly = scratch("polylist.dae");
  write_text(poly, collada_square(R"(<polylist count="2"><input semantic="VERTEX" source="#verts" offset="0"/>)"
                                  R"(<input semantic="NORMAL" source="#pos" offset="1"/>)"
                                  "<vcount>3 3</vcount><p>0 0 1 1 2 2 0 0 2 2 3 3</p></polylist>"));
  EXPECT_EQ(dec::assimp::read(poly.string()).simplices.rows(), 2);
}

TEST(AssimpLimits, ColladaIndexListsOfNonNumbersAreRefusedBeforeAssimpGrows) {
  // assimp 5.2 does not advance past a token it cannot read as a number:
  // one letter made its index list grow to 3 GB before std::bad_alloc.
  for (const std::string& bad : {"x", "2.5", "-2"}) {
    const fs::path path = scratch("letter.dae");
    write_text(path, collada_square(triangles("2", "0 1 2 0 " + bad + " 3")));
    dec::test::with_address_space_limit(std::size_t{512} << 20, [&] {
      dec::test::expect_input_error([&] { dec::assimp::read(path.string()); },
                                    {path.string() + ":14:", "<triangles count=\"2\"> of geometry 'square'",
                                     "<p> entry 5 '" + bad + "' is not a vertex index"});
    });
  }
  const fs::path vcount = scratch("vcount.dae");
  write_text(vcount, collada_square(R"(<polylist count="2"><input semantic="VERTEX" source="#verts" offset="0"/>)"
                                    "<vcount>3 z</vcount><p>0 1 2 0 2 3</p></polylist>"));
  dec::test::expect_input_error([&] { dec::assimp::read(vcount.string()); },
                                {vcount.string(), "<polylist count=\"2\">", "<vcount> entry 2 'z' is not a corner count"});
  const fs::path big = scratch("big_index.dae");
  write_text(big, collada_square(triangles("2", "0 1 2 0 2 99999999999")));
  dec::test::expect_input_error([&] { dec::assimp::read(big.string()); },
                                {big.string(), "'99999999999' is not an index assimp holds"});
}

TEST(AssimpLimits, ColladaCountsThatDisagreeWithTheFileAreRefused) {
  const auto refused = [](const std::string& name, const std::string& text, const std::vector<std::string>& why) {
    const fs::path path = scratch(name);
    write_text(path, text);
    std::vector<std::string> fragments{path.string()};
    fragments.insert(fragments.end(), why.begin(), why.end());
    dec::test::with_address_space_limit(std::size_t{512} << 20,
                             [&] { dec::test::expect_input_error([&] { dec::assimp::read(path.string()); }, fragments); });
  };
  refused("three.dae", collada_square(triangles("3", "0 1 2 0 2 3")),
          {"3 triangles need 9 indices in <p> (9 corners × 1 input), but <p> holds 6"});
  refused("extra.dae", collada_square(triangles("2", "0 1 2 0 2 3 1")), {"need 6 indices", "<p> holds 7"});
  // A count far beyond the file's size: assimp reserved from it (std::bad_alloc).
  refused("huge.dae", collada_square(triangles("2000000000", "0 1 2 0 2 3")),
          {"2,000,000,000 triangles need at least 6,000,000,000 indices", "more than the file's", "bytes can hold"});
  refused("not_a_count.dae", collada_square(triangles("2e9", "0 1 2 0 2 3")),
          {"<triangles count=\"2e9\">: not a count"});
  refused("polylist.dae",
          collada_square(R"(<polylist count="1"><input semantic="VERTEX" source="#verts" offset="0"/>)"
                         "<vcount>3 3</vcount><p>0 1 2 0 2 3</p></polylist>"),
          {"<vcount> holds 2 corner counts for the 1 polygons declared"});
  refused("corners.dae",
          collada_square(R"(<polylist count="2"><input semantic="VERTEX" source="#verts" offset="0"/>)"
                         "<vcount>3 4</vcount><p>0 1 2 0 2 3</p></polylist>"),
          {"the 2 polygons' 7 corners need 7 indices", "<p> holds 6"});
  refused("array.dae", collada_square(triangles("2", "0 1 2 0 2 3"), R"(count="2000000000">0 0 0 1 0 0 1 1 0 0 1 0)"),
          {"<float_array id=\"pos-array\" count=\"2000000000\">: declares 2,000,000,000 values, but holds 12"});
  refused("accessor.dae", collada_square(triangles("2", "0 1 2 0 2 3"), R"(count="12">0 0 0 1 0 0 1 1 0 0 1 0)", "5"),
          {"<accessor source=\"#pos-array\" count=\"5\" stride=\"3\">: 5 elements reach past the 12 values"});
}

// A glTF square of two triangles over four vertices with these indices,
// as text (embedded buffer) or as a binary GLB (the buffer in its BIN chunk).
std::string gltf_square(const std::vector<std::uint16_t>& indices, bool glb) {
  const float positions[] = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0};
  std::vector<unsigned char> bytes(sizeof positions + 2 * indices.size());
  std::memcpy(bytes.data(), positions, sizeof positions);
  std::memcpy(bytes.data() + sizeof positions, indices.data(), 2 * indices.size());
  while (bytes.size() % 4) bytes.push_back(0);
  const std::string uri = glb ? "" : R"(,"uri":"data:application/octet-stream;base64,)" + base64(bytes) + "\"";
  std::string json = R"({"asset":{"version":"2.0"},"scene":0,"scenes":[{"nodes":[0]}],"nodes":[{"mesh":0}],
 "meshes":[{"name":"square","primitives":[{"attributes":{"POSITION":0},"indices":1}]}],
 "buffers":[{"byteLength":)" + std::to_string(bytes.size()) + uri + R"(}],
 "bufferViews":[{"buffer":0,"byteOffset":0,"byteLength":48},{"buffer":0,"byteOffset":48,"byteLength":)" +
                     std::to_string(2 * indices.size()) + R"(}],
 "accessors":[{"bufferView":0,"componentType":5126,"count":4,"type":"VEC3","min":[0,0,0],"max":[1,1,0]},
              {"bufferView":1,"componentType":5123,"count":)" + std::to_string(indices.size()) + R"(,"type":"SCALAR"}]})";
  if (!glb) return json;
  while (json.size() % 4) json += ' ';
  std::string out;
  const auto word = [&](std::uint32_t v) {
    for (int i = 0; i < 4; ++i) out += static_cast<char>((v >> (8 * i)) & 0xff);
  };
  out += "glTF";
  word(2);
  word(static_cast<std::uint32_t>(12 + 8 + json.size() + 8 + bytes.size()));
  word(static_cast<std::uint32_t>(json.size()));
  out += "JSON" + json;
  word(static_cast<std::uint32_t>(bytes.size()));
  out += std::string("BIN\0", 4) + std::string(bytes.begin(), bytes.end());
  return out;
}

TEST(AssimpLimits, GltfIndexOutOfRangeIsRefusedNotDropped) {
  // assimp 5.2 drops the triangle and succeeds: 1 triangle, exit 0, no warning.
  for (const bool glb : {false, true}) {
    const fs::path good = scratch(glb ? "square.glb" : "square.gltf");
    write_text(good, gltf_square({0, 1, 2, 0, 2, 3}, glb));
    EXPECT_EQ(dec::assimp::read(good.string()).simplices.rows(), 2);
    for (const std::uint16_t bad : {std::uint16_t(4), std::uint16_t(9)}) {
      const fs::path path = scratch(glb ? "range.glb" : "range.gltf");
      write_text(path, gltf_square({0, 1, 2, 0, 2, bad}, glb));
      dec::test::expect_input_error([&] { dec::assimp::read(path.string()); },
                                    {path.string(), "mesh 0 ('square') primitive 0: indices (accessor 1)",
                                     "index 5 (triangle 1) is " + std::to_string(bad), "out of range of the 4 vertices"});
    }
  }
  // A leftover index (7 in triangle mode) was dropped in silence as well.
  const fs::path odd = scratch("odd.gltf");
  write_text(odd, gltf_square({0, 1, 2, 0, 2, 3, 1}, false));
  dec::test::expect_input_error([&] { dec::assimp::read(odd.string()); },
                                {odd.string(), "7 indices, not a multiple of 3", "drop the last 1"});
}

}  // namespace
