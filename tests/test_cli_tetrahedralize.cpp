// `dec tetrahedralize` as a user runs it (docs/cli-tetrahedralize.md): the
// built program (DEC_CLI) as a subprocess, built with the CGAL component.
// Surfaces are made with `dec generate` or written here; meshes are small.

#include <nlohmann/json.hpp>

#include <gtest/gtest.h>

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

extern char** environ;

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::string temp_path(const std::string& name) { return ::testing::TempDir() + "dec_tet_" + name; }

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

struct Result {
  int status = -1;
  std::string out, err;
};

// DEC_CLI with `args`, no shell; stdout and stderr through files.
Result dec(const std::vector<std::string>& args) {
  static int calls = 0;
  const std::string stem = temp_path(std::to_string(::getpid()) + "_" + std::to_string(calls++));
  std::vector<std::string> words{DEC_CLI};
  words.insert(words.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& w : words) argv.push_back(w.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t io;
  posix_spawn_file_actions_init(&io);
  posix_spawn_file_actions_addopen(&io, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&io, STDOUT_FILENO, (stem + ".out").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&io, STDERR_FILENO, (stem + ".err").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  pid_t pid = 0;
  const int spawned = posix_spawn(&pid, argv[0], &io, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&io);
  Result r;
  if (spawned != 0) {
    ADD_FAILURE() << "cannot start " << DEC_CLI << ": " << std::strerror(spawned);
    return r;
  }
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  r.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = slurp(stem + ".out");
  r.err = slurp(stem + ".err");
  fs::remove(stem + ".out");
  fs::remove(stem + ".err");
  return r;
}

std::string shown(const std::vector<std::string>& args, const Result& r) {
  std::string s = "dec";
  for (const auto& a : args) s += " " + a;
  return s + "\n  exit status " + std::to_string(r.status) + "\n  stdout: " + r.out + "\n  stderr: " + r.err;
}

json value(const json& doc, const std::string& pointer) {
  const json::json_pointer p(pointer);
  return doc.contains(p) ? doc.at(p) : json();
}

// Exit status `status`, nothing on stderr, one JSON document of the command.
json document(const std::vector<std::string>& args, const std::string& command, int status = 0) {
  const Result r = dec(args);
  EXPECT_EQ(r.status, status) << shown(args, r);
  EXPECT_EQ(r.err, "") << shown(args, r);
  try {
    const json doc = json::parse(r.out);
    EXPECT_EQ(value(doc, "/schema"), "dec-cli/1");
    EXPECT_EQ(value(doc, "/command"), command);
    return doc;
  } catch (const json::exception& e) {
    ADD_FAILURE() << "stdout is not JSON (" << e.what() << ")\n" << shown(args, r);
    return json::object();
  }
}

// Exit 1, nothing on stdout, one line "dec: error: ..." with every fragment.
void expect_error(const std::vector<std::string>& args, const std::vector<std::string>& fragments) {
  const Result r = dec(args);
  EXPECT_EQ(r.status, 1) << shown(args, r);
  EXPECT_EQ(r.out, "") << shown(args, r);
  EXPECT_EQ(r.err.rfind("dec: error: ", 0), 0u) << shown(args, r);
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << shown(args, r);
  for (const auto& f : fragments) EXPECT_NE(r.err.find(f), std::string::npos) << "lacks '" << f << "'\n" << shown(args, r);
}

std::string generated(const std::string& name, const std::vector<std::string>& shape) {
  const std::string path = temp_path(name);
  std::vector<std::string> args{"generate"};
  args.insert(args.end(), shape.begin(), shape.end());
  args.insert(args.end(), {"-o", path});
  const Result r = dec(args);
  EXPECT_EQ(r.status, 0) << shown(args, r);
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
  EXPECT_EQ(value(doc, "/file"), out);
  EXPECT_EQ(value(doc, "/format"), "medit");
  EXPECT_EQ(value(doc, "/input/kind"), "surface");
  EXPECT_EQ(value(doc, "/input/file"), surface);
  EXPECT_EQ(value(doc, "/surface/meshable"), true) << doc.dump(2);
  EXPECT_EQ(value(doc, "/surface/closed"), true);
  EXPECT_EQ(value(doc, "/surface/outward_oriented"), true);
  EXPECT_EQ(value(doc, "/surface/problem"), json());
  EXPECT_EQ(value(doc, "/options/size"), 0.3);
  EXPECT_EQ(value(doc, "/options/optimize"), json({"perturb", "exude"}));
  EXPECT_EQ(value(doc, "/mesh/dimension"), 3);
  EXPECT_GT(value(doc, "/mesh/simplices").get<int>(), 100);
  EXPECT_GT(value(doc, "/mesh/min_dihedral_angle").get<double>(), 0);
  EXPECT_TRUE(value(doc, "/cgal_version").is_string());
  EXPECT_TRUE(value(doc, "/seconds/refine").is_number());
  const json info = document({"info", out, "--topology-only", "--json"}, "info");
  EXPECT_EQ(value(info, "/complex/euler_characteristic"), 1) << info.dump(2);
  EXPECT_EQ(value(info, "/complex/boundary/euler_characteristic"), 2);
  EXPECT_EQ(value(info, "/complex/simplex_counts/3"), value(doc, "/mesh/simplices"));
  fs::remove(surface);
  fs::remove(out);
}

TEST(CliTetrahedralize, SameSeedWritesTheSameFile) {
  const std::string surface = generated("sphere1.mesh", {"icosphere", "--level", "1"});
  const std::string a = temp_path("a.mesh"), b = temp_path("b.mesh");
  for (const std::string& out : {a, b}) {
    const std::vector<std::string> args{"tetrahedralize", surface, "-o", out, "--size", "0.5", "--seed", "3"};
    const Result r = dec(args);
    EXPECT_EQ(r.status, 0) << shown(args, r);
    EXPECT_NE(r.out.find("wrote " + out), std::string::npos) << shown(args, r);
  }
  EXPECT_FALSE(slurp(a).empty());
  EXPECT_EQ(slurp(a), slurp(b));
  for (const auto& p : {surface, a, b}) fs::remove(p);
}

TEST(CliTetrahedralize, BoxKeepsItsEightCornersAndVolume) {
  const std::string out = temp_path("box.mesh");
  const json doc = document({"tetrahedralize", "--box", "0,0,0,1,1,2", "--size", "0.5", "-o", out, "--json"},
                            "tetrahedralize");
  EXPECT_EQ(value(doc, "/input/kind"), "box");
  EXPECT_EQ(value(doc, "/input/box"), json({0, 0, 0, 1, 1, 2}));
  EXPECT_EQ(value(doc, "/mesh/corners"), 8);
  EXPECT_NEAR(value(doc, "/mesh/volume").get<double>(), 2.0, 1e-12);
  fs::remove(out);
}

TEST(CliTetrahedralize, PointsGiveTheirDelaunayTriangulationInInputOrder) {
  const std::string cube = generated("grid.mesh", {"cube", "--n", "2"});
  const std::string out = temp_path("delaunay.mesh");
  const json doc = document({"tetrahedralize", "--points", cube, "-o", out, "--json"}, "tetrahedralize");
  EXPECT_EQ(value(doc, "/input/kind"), "points");
  EXPECT_EQ(value(doc, "/mesh/dimension"), 3);
  EXPECT_EQ(value(doc, "/mesh/vertices"), 27);
  EXPECT_EQ(value(doc, "/surface"), json());  // no surface was checked
  const json info = document({"info", out, "--json"}, "info");
  EXPECT_EQ(value(info, "/complex/euler_characteristic"), 1) << info.dump(2);
  EXPECT_EQ(value(info, "/complex/unused_input_vertices"), 0);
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
  EXPECT_EQ(value(doc, "/surface/meshable"), false) << doc.dump(2);
  EXPECT_EQ(value(doc, "/surface/closed"), false);
  EXPECT_EQ(value(doc, "/surface/boundary_edges/count"), 3);
  EXPECT_NE(value(doc, "/surface/problem").get<std::string>().find("not closed"), std::string::npos);
  const std::string sphere = generated("sphere0.mesh", {"icosphere", "--level", "0"});
  const json good = document({"tetrahedralize", sphere, "--check", "--json"}, "tetrahedralize", 0);
  EXPECT_EQ(value(good, "/surface/meshable"), true) << good.dump(2);
  EXPECT_EQ(value(good, "/surface/triangles"), 20);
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
  expect_error({"tetrahedralize", "--box", "0,0,0,1,1,1", "--size", "0.5"}, {"needs -o"});
  expect_error({"tetrahedralize", "--box", "0,0,0,1,1,1", "--size", "0.5", "-o", temp_path("x.foo")},
               {"unknown mesh format"});
  // A tetrahedral mesh is not a surface.
  expect_error({"tetrahedralize", cube, "-o", temp_path("x.mesh")}, {cube, "surface of triangles in R^3"});
  fs::remove(cube);
}

}  // namespace
