// `dec tetrahedralize` as a user runs it (docs/cli-tetrahedralize.md): the
// built program (DEC_CLI) as a subprocess, built with the CGAL component.
// Surfaces are made with `dec generate` or written here; meshes are small.

#include "cli_support.hpp"

#include <nlohmann/json.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using namespace dec::test;  // cli_support.hpp

// Exit status `status`, nothing on stderr, one JSON document of the command.
json document(const std::vector<std::string>& args, const std::string& command, int status = 0) {
  const Result r = run(args);
  EXPECT_EQ(r.status, status) << show(args, r);
  if (status == 0) {
    EXPECT_EQ(r.err, "") << show(args, r);
  } else {  // a failed --check: the report, then the first defect as one error line
    EXPECT_EQ(r.err.rfind("dec: error: ", 0), 0u) << show(args, r);
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << show(args, r);
  }
  try {
    const json doc = json::parse(r.out);
    EXPECT_EQ(at(doc, "/schema"), "dec-cli/1");
    EXPECT_EQ(at(doc, "/command"), command);
    return doc;
  } catch (const json::exception& e) {
    ADD_FAILURE() << "stdout is not JSON (" << e.what() << ")\n" << show(args, r);
    return json::object();
  }
}

// Exit 1, nothing on stdout, one line "dec: error: ..." with every fragment.
void expect_error(const std::vector<std::string>& args, const std::vector<std::string>& fragments) {
  const Result r = run(args);
  EXPECT_EQ(r.status, 1) << show(args, r);
  EXPECT_EQ(r.out, "") << show(args, r);
  EXPECT_EQ(r.err.rfind("dec: error: ", 0), 0u) << show(args, r);
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << show(args, r);
  for (const auto& f : fragments) EXPECT_NE(r.err.find(f), std::string::npos) << "lacks '" << f << "'\n" << show(args, r);
}

std::string generated(const std::string& name, const std::vector<std::string>& shape) {
  const std::string path = temp_path(name);
  std::vector<std::string> args{"generate"};
  args.insert(args.end(), shape.begin(), shape.end());
  args.insert(args.end(), {"-o", path});
  const Result r = run(args);
  EXPECT_EQ(r.status, 0) << show(args, r);
  return path;
}

// A tetrahedron's surface without its fourth face: 3 triangles, open.
std::string open_surface() {
  const std::string path = temp_path("open.mesh");
  std::ofstream(path) << "MeshVersionFormatted 2\nDimension 3\nVertices\n4\n"
                         "0 0 0 0\n1 0 0 0\n0 1 0 0\n0 0 1 0\n"
                         "Triangles\n3\n1 3 2 0\n1 2 4 0\n1 4 3 0\nEnd\n";
  return path;
}

TEST(CliTetrahedralize, IcosphereGivesABallFileThatInfoReadsBack) {
  const std::string surface = generated("sphere.mesh", {"icosphere", "--level", "2"});
  const std::string out = temp_path("ball.mesh");
  const json doc = document({"tetrahedralize", surface, "-o", out, "--size", "0.3", "--json"}, "tetrahedralize");
  EXPECT_EQ(at(doc, "/file"), out);
  EXPECT_EQ(at(doc, "/format"), "medit");
  EXPECT_EQ(at(doc, "/input/kind"), "surface");
  EXPECT_EQ(at(doc, "/input/file"), surface);
  EXPECT_EQ(at(doc, "/surface/meshable"), true) << doc.dump(2);
  EXPECT_EQ(at(doc, "/surface/closed"), true);
  EXPECT_EQ(at(doc, "/surface/outward_oriented"), true);
  EXPECT_EQ(at(doc, "/surface/problem"), json());
  EXPECT_EQ(at(doc, "/options/size"), 0.3);
  EXPECT_EQ(at(doc, "/options/optimize"), json({"perturb", "exude"}));
  EXPECT_EQ(at(doc, "/mesh/dimension"), 3);
  EXPECT_GT(at(doc, "/mesh/simplices").get<int>(), 100);
  EXPECT_GT(at(doc, "/mesh/min_dihedral_angle").get<double>(), 0);
  EXPECT_TRUE(at(doc, "/cgal_version").is_string());
  EXPECT_TRUE(at(doc, "/seconds/refine").is_number());
  const json info = document({"info", out, "--topology-only", "--json"}, "info");
  EXPECT_EQ(at(info, "/complex/euler_characteristic"), 1) << info.dump(2);
  EXPECT_EQ(at(info, "/complex/boundary/euler_characteristic"), 2);
  EXPECT_EQ(at(info, "/complex/simplex_counts/3"), at(doc, "/mesh/simplices"));
  fs::remove(surface);
  fs::remove(out);
}

TEST(CliTetrahedralize, SameSeedWritesTheSameFile) {
  const std::string surface = generated("sphere1.mesh", {"icosphere", "--level", "1"});
  const std::string a = temp_path("a.mesh"), b = temp_path("b.mesh");
  for (const std::string& out : {a, b}) {
    const std::vector<std::string> args{"tetrahedralize", surface, "-o", out, "--size", "0.5", "--seed", "3"};
    const Result r = run(args);
    EXPECT_EQ(r.status, 0) << show(args, r);
    EXPECT_NE(r.out.find("wrote " + out), std::string::npos) << show(args, r);
  }
  EXPECT_FALSE(read_whole(a).empty());
  EXPECT_EQ(read_whole(a), read_whole(b));
  for (const auto& p : {surface, a, b}) fs::remove(p);
}

TEST(CliTetrahedralize, DefaultSizeIsALocalFeatureSizeFieldReportedInJson) {
  const std::string surface = generated("sphere2.mesh", {"icosphere", "--level", "2"});
  const std::string out = temp_path("ball_field.mesh");
  const json doc = document({"tetrahedralize", surface, "-o", out, "--json"}, "tetrahedralize");
  EXPECT_EQ(at(doc, "/options/size_field"), "lfs");
  EXPECT_EQ(at(doc, "/size_field/kind"), "lfs");
  const double min = at(doc, "/size_field/min"), median = at(doc, "/size_field/median"),
               max = at(doc, "/size_field/max"), h_max = at(doc, "/size_field/max_size");
  EXPECT_LE(at(doc, "/size_field/min_size").get<double>(), min);
  EXPECT_LE(min, median);
  EXPECT_LE(median, max);
  EXPECT_LE(max, h_max);
  EXPECT_NEAR(h_max, 2 * std::sqrt(3.0) / 10, 1e-3);  // a tenth of the unit sphere's box diagonal
  EXPECT_EQ(at(doc, "/options/size"), median);
  EXPECT_GT(at(doc, "/size_field/lfs/median").get<double>(), 0.8);  // the unit sphere: lfs 1
  EXPECT_EQ(at(doc, "/size_field/vertex_budget"), 20000);
  EXPECT_LE(at(doc, "/mesh/vertices").get<int>(), 2 * 20000);
  for (const char* name : {"perturb", "exude"}) EXPECT_EQ(at(doc, std::string("/options/time_limits/") + name), 10.0);
  for (const char* name : {"odt", "lloyd"}) EXPECT_EQ(at(doc, std::string("/options/time_limits/") + name), 20.0);
  const json uniform = document({"tetrahedralize", surface, "-o", out, "--size", "0.3", "--json"}, "tetrahedralize");
  EXPECT_EQ(at(uniform, "/options/size_field"), "uniform");
  EXPECT_EQ(at(uniform, "/size_field"), json({{"kind", "uniform"}, {"min", 0.3}, {"median", 0.3}, {"max", 0.3}}));
}

TEST(CliTetrahedralize, TimeLimitZeroIsNoneAndAReachedLimitIsWarned) {
  const std::string surface = generated("sphere3.mesh", {"icosphere", "--level", "3"});
  const std::string out = temp_path("ball_limit.mesh");
  const json none =
      document({"tetrahedralize", surface, "-o", out, "--size", "0.3", "--time-limit", "0", "--json"}, "tetrahedralize");
  for (const char* name : {"odt", "lloyd", "perturb", "exude"})
    EXPECT_EQ(at(none, std::string("/options/time_limits/") + name), 0.0);
  EXPECT_EQ(at(none, "/warnings"), json::array());
  const std::vector<std::string> args{"tetrahedralize", surface, "-o", out, "--size", "0.2", "--time-limit", "1e-6"};
  std::vector<std::string> with_json = args;
  with_json.push_back("--json");
  const json limited = document(with_json, "tetrahedralize");
  bool reached = false;
  for (const json& o : at(limited, "/optimisers")) reached = reached || o.at("result") == "TIME_LIMIT_REACHED";
  EXPECT_TRUE(reached) << limited.dump(2);
  const std::string warnings = at(limited, "/warnings").dump();
  EXPECT_NE(warnings.find("depends on the machine's speed"), std::string::npos) << warnings;
  const Result text = run(args);  // without --json: on stderr, after the mesh is written
  EXPECT_EQ(text.status, 0) << show(args, text);
  EXPECT_NE(text.err.find("dec: warning: "), std::string::npos) << show(args, text);
  EXPECT_NE(text.err.find("depends on the machine's speed"), std::string::npos) << show(args, text);
}

TEST(CliTetrahedralize, BoxKeepsItsEightCornersAndVolume) {
  const std::string out = temp_path("box.mesh");
  const json doc = document({"tetrahedralize", "--box", "0,0,0,1,1,2", "--size", "0.5", "-o", out, "--json"},
                            "tetrahedralize");
  EXPECT_EQ(at(doc, "/input/kind"), "box");
  EXPECT_EQ(at(doc, "/input/box"), json({0, 0, 0, 1, 1, 2}));
  EXPECT_EQ(at(doc, "/mesh/corners"), 8);
  EXPECT_NEAR(at(doc, "/mesh/volume").get<double>(), 2.0, 1e-12);
  fs::remove(out);
}

TEST(CliTetrahedralize, PointsGiveTheirDelaunayTriangulationInInputOrder) {
  const std::string cube = generated("grid.mesh", {"cube", "--n", "2"});
  const std::string out = temp_path("delaunay.mesh");
  const json doc = document({"tetrahedralize", "--points", cube, "-o", out, "--json"}, "tetrahedralize");
  EXPECT_EQ(at(doc, "/input/kind"), "points");
  EXPECT_EQ(at(doc, "/mesh/dimension"), 3);
  EXPECT_EQ(at(doc, "/mesh/vertices"), 27);
  EXPECT_EQ(at(doc, "/surface"), json());  // no surface was checked
  const json info = document({"info", out, "--json"}, "info");
  EXPECT_EQ(at(info, "/complex/euler_characteristic"), 1) << info.dump(2);
  EXPECT_EQ(at(info, "/complex/unused_input_vertices"), 0);
  fs::remove(cube);
  fs::remove(out);
}

TEST(CliTetrahedralize, OpenSurfaceIsOneLineNamingFileFaceAndReason) {
  const std::string surface = open_surface();
  expect_error({"tetrahedralize", surface, "-o", temp_path("never.mesh")},
               {surface + ": Triangles 1 [1 3 2]: edge [", "not closed", "3 boundary edges"});
  EXPECT_FALSE(fs::exists(temp_path("never.mesh")));
  fs::remove(surface);
}

TEST(CliTetrahedralize, CheckReportsTheProblemAndExitsOne) {
  const std::string surface = open_surface();
  const json doc = document({"tetrahedralize", surface, "--check", "--json"}, "tetrahedralize", 1);
  EXPECT_EQ(at(doc, "/surface/meshable"), false) << doc.dump(2);
  EXPECT_EQ(at(doc, "/surface/closed"), false);
  EXPECT_EQ(at(doc, "/surface/boundary_edges/count"), 3);
  EXPECT_NE(at(doc, "/surface/problem").get<std::string>().find("not closed"), std::string::npos);
  const std::string sphere = generated("sphere0.mesh", {"icosphere", "--level", "0"});
  const json good = document({"tetrahedralize", sphere, "--check", "--json"}, "tetrahedralize", 0);
  EXPECT_EQ(at(good, "/surface/meshable"), true) << good.dump(2);
  EXPECT_EQ(at(good, "/surface/triangles"), 20);
  fs::remove(surface);
  fs::remove(sphere);
}

TEST(CliTetrahedralize, InconsistentArgumentsAreOneLineErrors) {
  const std::string cube = generated("grid1.mesh", {"cube", "--n", "1"});
  expect_error({"tetrahedralize", "-o", temp_path("x.mesh")}, {"exactly one input"});
  expect_error({"tetrahedralize", cube, "--points", cube, "-o", temp_path("x.mesh")}, {"exactly one input"});
  expect_error({"tetrahedralize", "--box", "0,0,0,1,1,1", "-o", temp_path("x.mesh")}, {"--box needs --size"});
  expect_error({"tetrahedralize", "--points", cube, "--size", "0.2", "-o", temp_path("x.mesh")},
               {"--size applies to a SURFACE or --box"});
  expect_error({"tetrahedralize", "--points", cube, "--component", "0", "-o", temp_path("x.mesh")},
               {"--component 0 applies to a SURFACE", "not to --points"});
  expect_error({"tetrahedralize", "--box", "0,0,0,1,1,1", "--size", "0.5"}, {"needs -o"});
  expect_error({"tetrahedralize", "--box", "0,0,0,1,1,1", "--size", "0.5", "-o", temp_path("x.foo")},
               {"unknown mesh format"});
  // A tetrahedral mesh is not a surface.
  expect_error({"tetrahedralize", cube, "-o", temp_path("x.mesh")}, {cube, "surface of triangles in R^3"});
  fs::remove(cube);
}

}  // namespace

// A size bomb is refused before meshing: 1e9 h³ of volume is about 4.4e9
// tetrahedra, above the default cap of 2e7 cells, in one line and fast;
// --max-cells lowers the cap, --force passes it.
TEST(CliTetrahedralize, EstimatedCellsAboveTheCapAreRefusedBeforeMeshing) {
  const std::string out = temp_path("bomb_box.mesh");
  const auto start = std::chrono::steady_clock::now();
  expect_one_line_error({"tetrahedralize", "--box", "0,0,0,1,1,1", "--size", "1e-3", "-o", out},
                        {"--box: about 4.4e9 tetrahedra", "cap of 2.0e7", "--max-cells N or --force"});
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 2.0);
  EXPECT_FALSE(std::filesystem::exists(out));
  expect_one_line_error({"tetrahedralize", "--box", "0,0,0,1,1,1", "--size", "0.25", "--max-cells", "100", "-o", out},
                        {"about 281 tetrahedra", "cap of 100"});
  const Result forced =
      run({"tetrahedralize", "--box", "0,0,0,1,1,1", "--size", "0.25", "--max-cells", "100", "--force", "-o", out});
  EXPECT_EQ(forced.status, 0) << forced.err;
}
