// The dec program on users' files: every format by extension or by
// --input-format, the reader's warnings on stderr and in the JSON, the
// opt-in repairs (--triangulate, --mesh), and bad files of every format
// as one-line errors (docs/io.md, docs/cli-json.md "The input object").

#include "cli_support.hpp"

#include <dec/version.hpp>

#include <nlohmann/json.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using namespace dec::test;

TEST(CliFiles, EveryBadFileOfEveryFormatIsAOneLineErrorNamingIt) {
  const fs::path dir = fs::path(DEC_SOURCE_DIR) / "meshes" / "bad";
  int files = 0;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (entry.path().extension() == ".md") continue;
    ++files;
    const std::string path = entry.path().string();
    SCOPED_TRACE(path);
    expect_one_line_error({"info", path, "--topology-only"}, {path});
  }
  EXPECT_GE(files, 15);
}

TEST(CliFiles, SampleMeshesOfEveryFormatVerify) {
  for (const std::string name : {"cube.mesh", "ball.mesh", "sphere.obj", "torus.ply", "disk.off"}) {
    const std::string path = std::string(DEC_SOURCE_DIR) + "/meshes/" + name;
    const json doc = run_json({"verify", path, "--json"});
    EXPECT_EQ(at(doc, "/passed"), true) << name;
    EXPECT_EQ(at(doc, "/input/warnings"), json::array()) << name;
  }
}

TEST(CliFiles, InputFormatOverridesTheExtension) {
  const std::string medit = write_temp("cube_as.txt", "MeshVersionFormatted 2\nDimension 3\nVertices\n4\n0 0 0 0\n1 0 0 0\n"
                                                      "0 1 0 0\n0 0 1 0\nTetrahedra\n1\n1 2 3 4 0\nEnd\n");
  expect_one_line_error({"info", medit}, {medit, "unknown mesh format '.txt'"});
  const json doc = run_json({"info", medit, "--input-format", "medit", "--json"});
  EXPECT_EQ(at(doc, "/input/format"), "medit");
  EXPECT_EQ(at(doc, "/complex/simplex_counts/3"), 1);
  expect_one_line_error({"info", medit, "--input-format", "nonsense"}, {medit, "unknown mesh format 'nonsense'"});
}

TEST(CliFiles, UnusedVerticesAreAWarningOnStderrAndInTheJson) {
  const std::string path = write_temp("unused.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 5 5 5\nf 1 2 3\n");
  const Result r = run({"info", path, "--json", "--topology-only"});
  ASSERT_EQ(r.status, 0) << show({"info", path}, r);
  EXPECT_NE(r.err.find("dec: warning: " + path + ": 1 of 4 vertices are used by no element"), std::string::npos)
      << r.err;
  const json doc = json::parse(r.out);
  ASSERT_EQ(at(doc, "/input/warnings").size(), 1u);
  EXPECT_EQ(at(doc, "/complex/unused_input_vertices"), 1);
  EXPECT_EQ(at(doc, "/input/renumbered"), false);
}

TEST(CliFiles, PolygonsAreAnErrorUnlessTriangulationIsAskedFor) {
  const std::string path = write_temp("quad.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n");
  // The file, its line, the face and the flag that fixes it.
  expect_one_line_error({"info", path}, {path + ":5: face 1: a polygon of 4 corners", "--triangulate"});
  // A polygon that crosses itself is refused even then, naming its line.
  const std::string bowtie = write_temp("bowtie.obj", "v 0 0 0\nv 1 1 0\nv 0 1 0\nv 1 0 0\n# crossed\nf 1 2 3 4\n");
  expect_one_line_error({"info", bowtie, "--triangulate"}, {bowtie + ":6: face 1: polygon [1 2 3 4]: zero area"});
  const Result r = run({"info", path, "--triangulate", "--json"});
  ASSERT_EQ(r.status, 0) << show({"info", path, "--triangulate"}, r);
  EXPECT_NE(r.err.find("dec: warning: "), std::string::npos);
  EXPECT_EQ(at(json::parse(r.out), "/complex/simplex_counts/2"), 2);
}

TEST(CliFiles, OneObjectOfSeveralIsPickedByNameOrIndex) {
  const std::string path =
      write_temp("two.obj", "o first\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"
                            "o second\nv 0 0 1\nv 1 0 1\nv 0 1 1\nv 1 1 1\nf 4 5 6\nf 5 7 6\n");
  EXPECT_EQ(at(run_json({"info", path, "--json", "--topology-only"}), "/complex/simplex_counts/2"), 3);
  EXPECT_EQ(at(run_json({"info", path, "--mesh", "second", "--json", "--topology-only"}), "/complex/simplex_counts/2"), 2);
  EXPECT_EQ(at(run_json({"info", path, "--mesh", "#0", "--json", "--topology-only"}), "/complex/simplex_counts/2"), 1);
  expect_one_line_error({"info", path, "--mesh", "#x"}, {"--mesh #x", "non-negative integer"});
  expect_one_line_error({"info", path, "--mesh", "third"}, {path, "third"});
}

// The lines of a text file, as written.
std::vector<std::string> file_lines(const std::string& path) {
  std::vector<std::string> lines;
  std::istringstream in(read_whole(path));
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

TEST(CliComponent, OneComponentIsKeptInTheFilesVertexNumbering) {
  // two_grids_obj: component 0 is the grid of the file's first vertex
  // (rows 0..15), though the other grid's faces come first.
  const std::string path = write_temp("two-grids-component.obj", two_grids_obj());
  for (int c = 0; c < 2; ++c) {
    const std::string dir = temp_path("component-export-" + std::to_string(c));
    const Result r = run({"export", path, "--component", std::to_string(c), "--ops", "d0", "--with", "vertex-map",
                          "-o", dir, "--json"});
    ASSERT_EQ(r.status, 0) << show({"export", path}, r);
    const json doc = json::parse(r.out);
    std::vector<std::string> expected;
    for (int v = 1; v <= 16; ++v) expected.push_back(std::to_string(16 * c + v));  // 1-based, as the OBJ counts
    EXPECT_EQ(file_lines(dir + "/vertex_map.txt"), expected) << "component " << c;
    EXPECT_EQ(at(doc, "/input/component"),
              json({{"requested", std::to_string(c)}, {"index", c}, {"count", 2}, {"top_simplices", 18},
                    {"all_top_simplices", 36}, {"vertices", 16}, {"all_vertices", 32}}));
    // Said on stderr (and in input.warnings): nothing dropped silently.
    EXPECT_NE(r.err.find("kept connected component " + std::to_string(c) + " of 2, 18 of 36 triangles"),
              std::string::npos) << r.err;
    fs::remove_all(dir);
  }
  // info counts the component; the other grid's rows are unused rows.
  const json info = run_json({"info", path, "--component", "1", "--json", "--topology-only"});
  EXPECT_EQ(at(info, "/complex/simplex_counts"), json({16, 33, 18}));
  EXPECT_EQ(at(info, "/complex/unused_input_vertices"), 16);
  EXPECT_EQ(at(info, "/boundary_loops/0/vertex"), 17);
  EXPECT_FALSE(at(run_json({"info", path, "--json", "--topology-only"}), "/input").contains("component"));
}

TEST(CliComponent, LargestPicksTheMostElementsAndBadChoicesAreOneLineErrors) {
  // A lone triangle first (component 0), then an annulus of 2·8·2 triangles.
  std::string text = "v 10 10 0\nv 11 10 0\nv 10 11 0\n";
  std::istringstream annulus(annulus_obj(8, 2, 1, 2));
  std::string faces = "f 1 2 3\n";
  for (std::string line; std::getline(annulus, line);) {
    if (line.rfind("v ", 0) == 0) {
      text += line + "\n";
    } else {
      std::istringstream f(line.substr(2));
      faces += "f";
      for (int v; f >> v;) faces += " " + std::to_string(v + 3);
      faces += "\n";
    }
  }
  const std::string path = write_temp("triangle-and-annulus.obj", text + faces);
  const json doc = run_json({"info", path, "--component", "largest", "--json", "--topology-only"});
  EXPECT_EQ(at(doc, "/input/component/index"), 1);
  EXPECT_EQ(at(doc, "/input/component/requested"), "largest");
  EXPECT_EQ(at(doc, "/complex/simplex_counts/2"), 32);
  EXPECT_EQ(at(doc, "/boundary_loops").size(), 2u);
  expect_one_line_error({"info", path, "--component", "2"},
                        {path, "--component 2", "has 2 connected components", "0..1", "first vertex in the file",
                         "largest"});
  expect_one_line_error({"info", path, "--component", "big"}, {path, "--component big", "'largest'"});
  expect_one_line_error({"info", path, "--component", "-1"}, {path, "--component -1"});
}

TEST(CliInfoLoops, EachBoundaryLoopHasItsVerticesLengthAndAFileVertex) {
  const int m = 12;
  const double pi = 3.14159265358979323846;
  const std::string path = write_temp("annulus-info.obj", annulus_obj(m, 3, 1, 2));
  const json doc = run_json({"info", path, "--json", "--topology-only"});
  ASSERT_EQ(at(doc, "/boundary_loops").size(), 2u) << doc.dump(1);
  for (int l = 0; l < 2; ++l) {
    const json& loop = doc["boundary_loops"][l];
    const double radius = l == 0 ? 1 : 2;  // loop 0 holds the file's first edge: the inner circle
    EXPECT_EQ(at(loop, "/index"), l);
    EXPECT_EQ(at(loop, "/vertices"), m);
    EXPECT_EQ(at(loop, "/facets"), m);
    EXPECT_NEAR(at(loop, "/measure").get<double>(), 2 * m * radius * std::sin(pi / m), 1e-12 * radius);
    EXPECT_EQ(at(loop, "/vertex"), l == 0 ? 1 : 3 * m + 1) << "1-based, as the OBJ counts";
  }
  const Result text = run({"info", path, "--topology-only"});
  EXPECT_NE(text.out.find("boundary loops (--dirichlet loop:N): 2"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("loop:1: 12 vertices, length "), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("vertex 37 of the file"), std::string::npos) << text.out;
  // A closed surface has none; a hollow ball two boundary surfaces, by area.
  EXPECT_EQ(at(run_json({"info", std::string(DEC_SOURCE_DIR) + "/meshes/sphere.obj", "--json", "--topology-only"}),
               "/boundary_loops"),
            json::array());
  const std::string hollow = std::string(DEC_SOURCE_DIR) + "/meshes/hollow-ball.mesh";
  const json ball = run_json({"info", hollow, "--json", "--topology-only"});
  ASSERT_EQ(at(ball, "/boundary_loops").size(), 2u);
  EXPECT_GT(at(ball, "/boundary_loops/0/measure").get<double>(), at(ball, "/boundary_loops/1/measure").get<double>());
  EXPECT_NE(run({"info", hollow, "--topology-only"}).out.find("boundary surfaces (--dirichlet loop:N): 2"),
            std::string::npos);
}

TEST(CliInfoLoops, ARealScanWithElevenHolesListsElevenLoops) {
  const std::string path = std::string(DEC_REAL_MESHES) + "/beetle-alt.obj";
  if (!fs::exists(path)) GTEST_SKIP() << path << " is not here: not applicable";
  const json doc = run_json({"info", path, "--json", "--topology-only"});
  ASSERT_EQ(at(doc, "/boundary_loops").size(), 11u);
  long long vertices = 0;
  for (const json& loop : doc["boundary_loops"]) {
    vertices += loop["vertices"].get<long long>();
    EXPECT_GT(loop["measure"].get<double>(), 0.0);
  }
  EXPECT_EQ(vertices, at(doc, "/complex/boundary/simplex_counts/0").get<long long>()) << "11 disjoint loops";
}

TEST(CliFiles, StlIsRenumberedAndSaysSo) {
  const std::string stl = temp_path("sphere.stl");
  ASSERT_EQ(run({"generate", "icosphere", "--level", "1", "-o", stl, "--binary"}).status, 0);
  const Result r = run({"info", stl, "--json", "--topology-only"});
  ASSERT_EQ(r.status, 0) << r.err;
  const json doc = json::parse(r.out);
  EXPECT_EQ(at(doc, "/input/renumbered"), true);
  EXPECT_EQ(at(doc, "/complex/simplex_counts/0"), 42);
  EXPECT_NE(r.err.find("merged 240 corners into 42 vertices"), std::string::npos) << r.err;
}

TEST(CliFiles, FormatsListsWhatThisBuildReadsAndWrites) {
  const json doc = run_json({"formats", "--json"});
  for (const std::string f : {"medit", "obj", "off", "ply", "stl", "gmsh", "tetgen"})
    EXPECT_NE(std::find(doc["read"].begin(), doc["read"].end(), f), doc["read"].end()) << f;
  for (const std::string f : {"medit", "obj", "off", "ply", "stl", "vtu"})
    EXPECT_NE(std::find(doc["write"].begin(), doc["write"].end(), f), doc["write"].end()) << f;
  const bool assimp = std::find(doc["read"].begin(), doc["read"].end(), "assimp") != doc["read"].end();
  EXPECT_EQ(assimp, DEC_WITH_ASSIMP == 1);
}

#if DEC_WITH_ASSIMP
TEST(CliFiles, AssimpReadsWhatTheCoreDoesNotAndRenumbers) {
  const std::string path = write_temp("tri.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  const json doc = run_json({"info", path, "--input-format", "assimp", "--json", "--topology-only"});
  EXPECT_EQ(at(doc, "/input/renumbered"), true);
  EXPECT_EQ(at(doc, "/complex/simplex_counts/2"), 1);
  // assimp reads a triangle strip as one triangle: refused, not exit 0.
  const std::string strips = write_temp("strips.ply",
                                        "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
                                        "property float z\nelement tristrips 1\nproperty list int int vertex_indices\n"
                                        "end_header\n0 0 0\n1 0 0\n0 1 0\n1 1 0\n4 0 1 2 3\n");
  expect_one_line_error({"info", strips, "--input-format", "assimp", "--topology-only"},
                        {strips, "element tristrips 1", "assimp read 1 face", "dec's own reader"});
  EXPECT_EQ(at(run_json({"info", strips, "--json", "--topology-only"}), "/complex/simplex_counts/2"), 2);
  const std::string dae = write_temp("broken.dae", "<COLLADA>not really</COLLADA>");
  expect_one_line_error({"info", dae}, {dae, "assimp"});
}
#endif

}  // namespace
