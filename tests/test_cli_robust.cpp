// The `dec` program loses no data on a failed write and reads no stream
// without bound (docs/io.md, "Writing files" and "Reading within bounds";
// docs/export.md): a full disk (RLIMIT_FSIZE in the child, which fails
// every write past it with EFBIG) keeps the previous output; every output
// path is checked before the run, so a bad one fails at once and touches
// no other output; /dev/zero as a mesh or a value file is refused in
// milliseconds under a 1 GiB address-space limit.

#include "cli_support.hpp"

#include <dec/version.hpp>

#include <sys/stat.h>

#include <chrono>
#include <thread>

namespace fs = std::filesystem;
using namespace dec::test;

namespace {

// Every file of a folder with its bytes.
std::map<std::string, std::string> contents(const std::string& dir) {
  std::map<std::string, std::string> files;
  for (const std::string& name : folder_entries(dir)) files[name] = read_whole(dir + "/" + name);
  return files;
}

// One failed run: exit 1, one line on stderr with every fragment, and
// nothing on stdout unless the run got as far as printing (`printed`).
void expect_one_line_failure(const std::vector<std::string>& args, const Result& r,
                             const std::vector<std::string>& fragments, bool printed = false) {
  EXPECT_EQ(r.status, 1) << show(args, r);
  if (!printed) EXPECT_EQ(r.out, "") << show(args, r);
  EXPECT_EQ(r.err.rfind("dec: error: ", 0), 0u) << show(args, r);
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << show(args, r);
  for (const std::string& f : fragments) EXPECT_NE(r.err.find(f), std::string::npos) << f << "\n" << show(args, r);
}

struct Timed {
  Result result;
  double seconds;
};
Timed timed_run(const std::vector<std::string>& args, const Limits& limits = {}) {
  const auto start = std::chrono::steady_clock::now();
  Result r = run(args, limits);
  return {r, std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count()};
}

void put(const std::string& path, const std::string& text) { std::ofstream(path, std::ios::binary) << text; }

// A folder's path as users type it, without a trailing separator.
std::string folder_path() { return fs::path(temp_path("x")).parent_path().string(); }

const Limits full_disk{8192, -1};          // no file may grow past 8 KiB
const Limits one_gibibyte{-1, 1ll << 30};  // a runaway read fails, not the machine

}  // namespace

// --- a failed write keeps the previous file -------------------------------------

TEST(CliRobustWrite, FailedWriteOfEveryMeshOutputKeepsThePreviousFile) {
  struct Case {
    const char* file;
    std::vector<std::string> args;  // the output path follows
    std::vector<std::string> set;   // every file the run writes (a VTU set: OUT.vtu, OUT.1-forms.vtu, OUT.vtm)
  };
  std::vector<Case> cases = {
      {"good.mesh", {"generate", "cube", "--n", "12", "-o"}, {"good.mesh"}},
      {"good.vtu", {"generate", "cube", "--n", "12", "-o"}, {"good.vtu"}},
  };
#if DEC_WITH_CGAL
  cases.push_back({"tet.mesh", {"tetrahedralize", "--box", "0,0,0,1,1,1", "--size", "0.2", "-o"}, {"tet.mesh"}});
#endif
#if DEC_WITH_SUITESPARSE
  cases.push_back({"pulse.vtu",
                   {"maxwell", "pulse", "--steps", "1000", "--quiet", "--vtu"},
                   {"pulse.vtu", "pulse.1-forms.vtu", "pulse.vtm"}});
#endif
  const std::string dir = fresh_folder("robust_meshes");
  std::vector<std::string> all;
  for (Case& c : cases) {
    const std::string path = dir + "/" + c.file;
    put(path, "the previous good file\n");
    c.args.push_back(path);
    const Result r = run(c.args, full_disk);
    expect_one_line_failure(c.args, r, {"cannot write '" + dir + "/", std::strerror(EFBIG), "left as it was"}, true);
    EXPECT_EQ(read_whole(path), "the previous good file\n") << c.file;
    EXPECT_EQ(folder_entries(dir).size(), all.size() + 1) << c.file << ": no temporary left behind";
    EXPECT_EQ(run(c.args).status, 0) << c.file << ": the same run without the limit";
    EXPECT_GT(fs::file_size(path), 8192u) << c.file;
    all.insert(all.end(), c.set.begin(), c.set.end());
  }
  std::sort(all.begin(), all.end());
  EXPECT_EQ(folder_entries(dir), all) << "no temporary left behind";
}

#if DEC_WITH_SUITESPARSE
TEST(CliRobustWrite, FailedCsvKeepsThePreviousOneAndThePlotOfTheSameRun) {
  // --csv and --plot are one set: neither is replaced unless both are written.
  const std::string dir = fresh_folder("robust_csv");
  const std::string csv = write_temp("robust_csv/good.csv", "previous,csv\n");
  const std::string plot = write_temp("robust_csv/good.svg", "<svg>previous</svg>\n");
  const std::vector<std::string> args{"harmonic", "poisson", "--refine", "2", "--quiet", "--csv", csv, "--plot", plot};
  const Result r = run(args, Limits{1024, -1});
  expect_one_line_failure(args, r, {"cannot write '", std::strerror(EFBIG)}, true);
  EXPECT_EQ(read_whole(csv), "previous,csv\n");
  EXPECT_EQ(read_whole(plot), "<svg>previous</svg>\n");
  EXPECT_EQ(folder_entries(dir), (std::vector<std::string>{"good.csv", "good.svg"}));
}
#endif

// --- every output path is checked before the run ----------------------------------

#if DEC_WITH_SUITESPARSE
TEST(CliRobustPreflight, PlotInAMissingFolderFailsBeforeTheRunAndLeavesTheCsv) {
  // Before, the 4.5 s run (--refine 4) finished, replaced good.csv, and only
  // then failed on the plot.
  const std::string csv = write_temp("preflight_good.csv", "previous,csv\n");
  const auto modified = fs::last_write_time(csv);
  const std::vector<std::string> args{"harmonic", "poisson", "--refine", "4",           "--quiet",
                                      "--csv",    csv,       "--plot",   "/nonexistent/x.svg"};
  const Timed t = timed_run(args);
  expect_one_line_failure(args, t.result,
                          {"dec: error: /nonexistent/x.svg: --plot: the folder '/nonexistent' does not exist"});
  EXPECT_LT(t.seconds, 2.0) << "checked before the computation";
  EXPECT_EQ(read_whole(csv), "previous,csv\n");
  EXPECT_EQ(fs::last_write_time(csv), modified);
}

TEST(CliRobustPreflight, CavityVtuInAMissingFolderFailsBeforeTheEigensolve) {
  // Before: a minute of eigensolves at --refine 3, then the error.
  const std::vector<std::string> args{"maxwell", "cavity", "--refine", "3", "--quiet", "--vtu", "/nonexistent/x.vtu"};
  const Timed t = timed_run(args);
  expect_one_line_failure(args, t.result, {"/nonexistent/x.vtu: --vtu: the folder '/nonexistent' does not exist"});
  EXPECT_LT(t.seconds, 2.0);
}
#endif

TEST(CliRobustPreflight, EveryOutputFlagIsCheckedBeforeTheInputIsRead) {
  // The input does not exist: an error about the output shows it was
  // checked first. A regular file as the folder fails for root too.
  const std::string plain = write_temp("preflight_plain.txt", "a file, not a folder\n");
  const std::string missing = temp_path("no-such-input.mesh");
  struct Case {
    std::vector<std::string> args;
    std::string flag, extension;
  };
  std::vector<Case> cases = {
      {{"generate", "cube"}, "-o", ".mesh"},
      {{"generate", "cube"}, "--output", ".vtu"},
      {{"export", missing, "--ops", "d0"}, "-o", ""},
  };
#if DEC_WITH_CGAL
  cases.push_back({{"tetrahedralize", missing}, "-o", ".mesh"});
#endif
#if DEC_WITH_SUITESPARSE
  for (const char* flag : {"-o", "--csv", "--plot", "--residual-plot", "--render"})
    cases.push_back({{"harmonic", "poisson", missing}, flag, ".svg"});
  cases.push_back({{"harmonic", "spectrum", missing}, "--plot", ".svg"});
  cases.push_back({{"harmonic", "hodge", missing}, "--csv", ".csv"});
  for (const char* flag : {"--vtu", "-o", "--output", "--slice", "--csv", "--plot", "--residual-plot"})
    cases.push_back({{"maxwell", "cavity", missing}, flag, ".vtu"});
  cases.push_back({{"maxwell", "pulse", missing}, "--probe-csv", ".csv"});
#endif
  for (Case& c : cases) {
    const std::string out = plain + "/x" + c.extension;
    std::vector<std::string> args = c.args;
    args.insert(args.end(), {c.flag, out});
    expect_one_line_failure(args, run(args), {out + ": " + c.flag + ": '" + plain + "' is not a folder"});
    // A folder where a file goes.
    if (c.args[0] == "export") continue;
    args.back() = folder_path();
    expect_one_line_failure(args, run(args), {folder_path() + ": " + c.flag + ": it is a folder"});
  }
  EXPECT_EQ(read_whole(plain), "a file, not a folder\n");
}

#if DEC_WITH_SUITESPARSE
TEST(CliRobustPreflight, TwoOutputsOfOneFileAreRefused) {
  const std::string path = temp_path("preflight_twice.csv");
  const std::vector<std::string> args{"harmonic", "poisson", "--csv", path, "--plot", path};
  expect_one_line_error(args, {path + ": --plot: --csv names the same file"});
  EXPECT_FALSE(fs::exists(path));
  // Devices are fine twice.
  EXPECT_EQ(run({"harmonic", "poisson", "--refine", "0", "--quiet", "--csv", "/dev/null", "--plot", "/dev/null"}).status,
            0);
}
#endif

// --- dec export: a folder written whole -------------------------------------------

TEST(CliRobustExport, FailedExportOverAnEarlierOneLeavesTheOldSetWhole) {
  const std::string parent = fresh_folder("robust_export");
  const std::string mesh = parent + "/cube.mesh", dir = parent + "/run";
  ASSERT_EQ(run({"generate", "cube", "--n", "4", "-o", mesh}).status, 0);
  ASSERT_EQ(run({"export", mesh, "--ops", "d0,star1", "-o", dir}).status, 0);
  const auto before = contents(dir);
  ASSERT_EQ(before.size(), 4u);  // d0.mtx, star1.mtx, simplices0.txt, simplices1.txt
  const std::vector<std::string> args{"export", mesh, "--ops", "d0,d1,d2,star0,star1", "-o", dir};
  const Result r = run(args, full_disk);
  expect_one_line_failure(args, r, {"cannot write '" + dir + "/", std::strerror(EFBIG), "left as it was"}, true);
  EXPECT_EQ(contents(dir), before) << "the earlier set, whole and alone";
  EXPECT_EQ(folder_entries(parent), (std::vector<std::string>{"cube.mesh", "run"})) << "no staging folder left";

  // Without the limit the new set replaces the old one whole: nothing of
  // the earlier export that this one does not write is left beside it.
  ASSERT_EQ(run({"export", mesh, "--ops", "d2", "-o", dir}).status, 0);
  EXPECT_EQ(folder_entries(dir), (std::vector<std::string>{"d2.mtx", "simplices2.txt", "simplices3.txt"}));
  EXPECT_EQ(folder_entries(parent), (std::vector<std::string>{"cube.mesh", "run"}));
}

TEST(CliRobustExport, FolderWithOtherFilesIsRefusedBeforeTheRunAndKept) {
  const std::string dir = fresh_folder("robust_export_foreign");
  write_temp("robust_export_foreign/notes.txt", "my notes\n");
  write_temp("robust_export_foreign/d0.mtx", "an earlier export\n");
  const std::vector<std::string> args{"export", temp_path("no-such-input.mesh"), "--ops", "d0", "-o", dir};
  expect_one_line_error(args, {dir + ": -o: it holds 'notes.txt', which replacing the folder would delete"});
  EXPECT_EQ(read_whole(dir + "/notes.txt"), "my notes\n");
  EXPECT_EQ(read_whole(dir + "/d0.mtx"), "an earlier export\n");
  EXPECT_EQ(folder_entries(dir), (std::vector<std::string>{"d0.mtx", "notes.txt"}));
}

// --- bounded reads ------------------------------------------------------------------

TEST(CliRobustRead, DevZeroAsAMeshIsRefusedInSecondsAndBoundedMemory) {
  // Before: each of these grew past 2 GB in 10 s and was still reading.
  if (!fs::exists("/dev/zero")) GTEST_SKIP() << "no /dev/zero";
  for (const char* format : {"stl", "ply", "medit", "obj", "off", "gmsh"}) {
    const std::vector<std::string> args{"info", "/dev/zero", "--input-format", format};
    const Timed t = timed_run(args, one_gibibyte);
    expect_one_line_failure(args, t.result, {"dec: error: /dev/zero: "});
    EXPECT_LT(t.seconds, 5.0) << format;
  }
}

#if DEC_WITH_SUITESPARSE
TEST(CliRobustRead, DevZeroAsAValueFileIsRefused) {
  if (!fs::exists("/dev/zero")) GTEST_SKIP() << "no /dev/zero";
  const std::string disk = std::string(DEC_SOURCE_DIR) + "/meshes/disk.off";
  const std::vector<std::string> args{"harmonic", "poisson", disk, "--source", "/dev/zero"};
  const Timed t = timed_run(args, one_gibibyte);
  expect_one_line_failure(args, t.result, {"dec: error: /dev/zero: not a text file"});
  EXPECT_LT(t.seconds, 5.0);
}
#endif

TEST(CliRobustRead, HugeTriangleCountInASmallStlIsRefusedAtOnce) {
  std::string bytes(100, '\0');
  const unsigned char count[4] = {0x00, 0x28, 0x6b, 0xee};  // 4,000,000,000 little-endian
  std::memcpy(bytes.data() + 80, count, 4);
  const std::string path = write_temp("robust_huge.stl", bytes);
  const std::vector<std::string> args{"info", path};
  const Timed t = timed_run(args, one_gibibyte);
  expect_one_line_failure(args, t.result, {path + ": binary STL: the header announces 4,000,000,000 triangles"});
  EXPECT_LT(t.seconds, 5.0);
}

TEST(CliRobustRead, SmallMeshThroughAFifoIsRead) {
  // `dec info <(cat mesh.obj)`: a pipe is a legitimate input.
  const std::string fifo = temp_path("robust_mesh.fifo");
  fs::remove(fifo);
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0) << std::strerror(errno);
  std::thread writer([&] { std::ofstream(fifo) << "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"; });
  const std::vector<std::string> args{"info", fifo, "--input-format", "obj", "--json"};
  const nlohmann::json doc = run_json(args);
  writer.join();
  EXPECT_EQ(at(doc, "/complex/simplex_counts"), nlohmann::json({3, 3, 1})) << doc.dump(1);
  fs::remove(fifo);
}

// --- numbers at the edges of double (docs/geometry.md, "Scales") --------------

#if DEC_WITH_SUITESPARSE
TEST(CliRobustScale, PoissonAtScale1e106EitherMatchesTheUnitRunOrRefusesInOneLine) {
  // Before: ⋆0 underflowed to subnormals and ⋆3 to inf, and the run printed
  // rel_L2 0 and "ok". The relative error does not depend on the scale.
  const std::vector<std::string> unit_args{"harmonic", "poisson", "--refine", "1", "--quiet", "--json"};
  const nlohmann::json unit = run_json(unit_args);
  for (const char* scale : {"1e-106", "1e106", "1e-100"}) {
    std::vector<std::string> args = unit_args;
    args.insert(args.end(), {"--scale", scale});
    const Result r = run(args);
    if (r.status != 0) {
      expect_one_line_failure(args, r, {"normal range"});
      continue;
    }
    const nlohmann::json doc = nlohmann::json::parse(r.out);
    ASSERT_EQ(doc["runs"].size(), unit["runs"].size()) << scale;
    for (std::size_t i = 0; i < doc["runs"].size(); ++i) {
      EXPECT_EQ(doc["runs"][i]["status"], "ok") << scale;
      const double expected = unit["runs"][i]["error"]["relative_l2"].get<double>();
      const double got = doc["runs"][i]["error"]["relative_l2"].get<double>();
      EXPECT_GT(expected, 0);
      EXPECT_LE(std::abs(got - expected), 1e-10 * expected) << scale << ": " << got << " vs " << expected;
    }
  }
}
#endif

namespace {
// One Kuhn tetrahedron [0 0 0] [1 0 0] [1 1 0] [1 1 1], times `scale`, as Medit text.
std::string scaled_tetrahedron(const std::string& scale) {
  return "MeshVersionFormatted 2\nDimension 3\nVertices\n4\n0 0 0 0\n" + scale + " 0 0 0\n" + scale + " " + scale +
         " 0 0\n" + scale + " " + scale + " " + scale + " 0\nTetrahedra\n1\n1 2 3 4 0\nEnd\n";
}
}  // namespace

TEST(CliRobustScale, ExportRefusesAStarThatOverflowsAndWritesTheOthersFinite) {
  // Edges of 1e-106: ⋆3 = 1/|T| ≈ 6e318 overflows (before: written as inf,
  // exit 0); ⋆1 and ⋆2 are in range and written as finite numbers.
  const std::string mesh = write_temp("scale_tiny.mesh", scaled_tetrahedron("1e-106"));
  const std::string out = temp_path("scale_tiny_export");
  fs::remove_all(out);
  const std::vector<std::string> refused{"export", mesh, "--ops", "star1,star3", "-o", out};
  expect_one_line_failure(refused, run(refused), {mesh, "star3", "⋆3", "normal range"});
  EXPECT_FALSE(fs::exists(out)) << "nothing written";
  const std::vector<std::string> args{"export", mesh, "--ops", "star1,star2,weaklaplacian0", "-o", out};
  const Result r = run(args);
  ASSERT_EQ(r.status, 0) << show(args, r);
  for (const char* name : {"star1.mtx", "star2.mtx", "weaklaplacian0.mtx"}) {
    const std::string text = read_whole(out + "/" + name);
    EXPECT_EQ(text.find("inf"), std::string::npos) << name;
    EXPECT_EQ(text.find("nan"), std::string::npos) << name;
  }
  // ⋆1 scales as length^1: the unit tetrahedron's entries (at most 1/4)
  // times 1e-106.
  std::istringstream star1(read_whole(out + "/star1.mtx"));
  std::string line;
  double largest = 0;
  bool header = true;
  while (std::getline(star1, line)) {
    if (line.empty() || line[0] == '%') continue;
    if (header) {
      header = false;
      continue;
    }
    std::istringstream entry(line);
    int i = 0, j = 0;
    double v = 0;
    entry >> i >> j >> v;
    largest = std::max(largest, std::abs(v));
  }
  EXPECT_GT(largest, 1e-108);
  EXPECT_LT(largest, 1e-105);
  // At 1e-100, ⋆3 ≈ 6e300 is in range: written, finite.
  const std::string fine = write_temp("scale_small.mesh", scaled_tetrahedron("1e-100"));
  const std::vector<std::string> in_range{"export", fine, "--ops", "star3", "-o", out};
  const Result s = run(in_range);
  ASSERT_EQ(s.status, 0) << show(in_range, s);
  EXPECT_EQ(read_whole(out + "/star3.mtx").find("inf"), std::string::npos);
}

TEST(CliRobustScale, InfoReportsStarsOutOfRangeWithTheUnitCounts) {
  const std::string mesh = write_temp("scale_huge.mesh", scaled_tetrahedron("1e150"));
  const nlohmann::json doc = run_json({"info", mesh, "--json"});
  const nlohmann::json& stars = doc["geometry"]["stars"];
  ASSERT_EQ(stars.size(), 4u) << doc.dump(1);
  // ⋆0 ~ length^3 and ⋆3 ~ length^-3 leave the range; ⋆1, ⋆2 do not.
  EXPECT_FALSE(stars[0]["in_range"].get<bool>());
  EXPECT_TRUE(stars[1]["in_range"].get<bool>());
  EXPECT_TRUE(stars[2]["in_range"].get<bool>());
  EXPECT_FALSE(stars[3]["in_range"].get<bool>());
  EXPECT_TRUE(stars[0]["min"].is_null());
  // The counts of zero and negative entries are the unit tetrahedron's.
  const std::string unit = write_temp("scale_unit.mesh", scaled_tetrahedron("1"));
  const nlohmann::json u = run_json({"info", unit, "--json"});
  for (int k = 0; k <= 3; ++k) {
    EXPECT_EQ(stars[k]["zero"], u["geometry"]["stars"][k]["zero"]) << k;
    EXPECT_EQ(stars[k]["negative"], u["geometry"]["stars"][k]["negative"]) << k;
  }
  EXPECT_NEAR(stars[1]["max"].get<double>() / 1e150, u["geometry"]["stars"][1]["max"].get<double>(), 1e-12);
}

// --- every failure says why in one line (issue 19) -------------------------------

namespace {

// A usage error: exit 2, nothing on stdout, one line "dec: error: ..." with
// every fragment and no number printed in full.
void expect_usage_error(const std::vector<std::string>& args, const std::vector<std::string>& fragments) {
  const Result r = run(args);
  EXPECT_EQ(r.status, 2) << show(args, r);
  EXPECT_EQ(r.out, "") << show(args, r);
  EXPECT_EQ(r.err.rfind("dec: error: ", 0), 0u) << show(args, r);
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << show(args, r);
  EXPECT_EQ(r.err.find("179769313486"), std::string::npos) << show(args, r);
  EXPECT_EQ(r.err.find(".000000"), std::string::npos) << show(args, r);
  for (const std::string& f : fragments) EXPECT_NE(r.err.find(f), std::string::npos) << f << "\n" << show(args, r);
}

// The lines of `err` that start "dec: error: ".
long error_lines(const std::string& err) {
  long count = 0;
  std::istringstream lines(err);
  for (std::string line; std::getline(lines, line);) count += line.rfind("dec: error: ", 0) == 0;
  return count;
}

}  // namespace

TEST(CliMessages, UsageErrorsAreOneLineWithTheFlagAndShortNumbers) {
  const std::string cube = std::string(DEC_SOURCE_DIR) + "/meshes/cube.mesh";
  // Before: CLI11's two lines, exit 105, "not in range 0.000000 to 1797693134862315708...".
  expect_usage_error({"info", cube, "--merge-tolerance", "-1"}, {"--merge-tolerance", "Value -1 must be >= 0"});
  // Before: accepted, then "ReadOptions::merge_tolerance nan must be finite" from an STL reader.
  expect_usage_error({"info", cube, "--merge-tolerance", "nan"}, {"--merge-tolerance", "nan is not a finite number"});
#if DEC_WITH_SUITESPARSE
  expect_usage_error({"maxwell", "pulse", "--jitter", "1e400"}, {"--jitter", "not in range 0 to 0.45"});
  expect_usage_error({"maxwell", "pulse", "--jitter", "nan"}, {"--jitter", "not a finite number"});
  expect_usage_error({"harmonic", "poisson", "--stretch", "1,inf,1"}, {"--stretch", "not a finite number"});
#endif
  expect_usage_error({"generate", "cube", "--n", "99999999999999999999", "-o", temp_path("u.mesh")},
                     {"--n", "(dec generate --help)"});
  // Before: "Value abc not in range 1 to 1000" for a value that is no integer at all.
  expect_usage_error({"generate", "cube", "--n", "abc", "-o", temp_path("u.mesh")},
                     {"--n: Value abc is not an integer (the range is 1 to 1000)"});
  expect_usage_error({"generate", "cube", "--n", "1.5", "-o", temp_path("u.mesh")}, {"1.5 is not an integer"});
  expect_usage_error({"info"}, {"mesh is required", "(dec info --help)"});
  // Before: "Could not convert: --seed = -1" and "Check bogus value in {algebraic->1,extrusion->0} OR {1,0} FAILED".
  expect_usage_error({"verify", cube, "--seed", "-1"}, {"--seed: Value -1 is not a non-negative integer"});
  expect_usage_error({"transport", "--contraction", "bogus"},
                     {"--contraction: Value bogus is not one of algebraic, extrusion"});
  expect_usage_error({"transport", "--flow", ""}, {"--flow: Value '' is not one of rotation, swirl"});
  expect_usage_error({"frobnicate"}, {"frobnicate"});
#if DEC_WITH_CGAL
  expect_usage_error({"tetrahedralize", "--box", "0,0,0,1,1,1", "--size", "0", "-o", temp_path("u.mesh")},
                     {"--size", "Value 0 must be > 0"});
#endif
  EXPECT_EQ(run({"info", "--help"}).status, 0);
}

TEST(CliMessages, ReaderMessagesNameTheFlagAndPrintNumbersShort) {
  // Two facets whose corners 1e-7 apart merge under --merge-tolerance 1e-3.
  // Before: "closer than merge_tolerance 0.001 × the bounding-box diagonal
  // 1.4142136330837751 = 0.0014142136330837752".
  const std::string stl = write_temp("messages_close.stl",
                                     "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\n"
                                     "vertex 0 1 0\nendloop\nendfacet\nfacet normal 0 0 1\nouter loop\n"
                                     "vertex 1.0000001 0 0\nvertex 1 1 0\nvertex 0 1 0\nendloop\nendfacet\n"
                                     "endsolid t\n");
  const std::vector<std::string> args{"info", stl, "--merge-tolerance", "0.001", "--topology-only"};
  const Result r = run(args);
  EXPECT_EQ(r.status, 0) << show(args, r);
  EXPECT_NE(r.err.find("closer than --merge-tolerance 0.001 × the bounding-box diagonal 1.41421 = 0.00141421\n"),
            std::string::npos)
      << show(args, r);
  EXPECT_EQ(r.err.find("merge_tolerance"), std::string::npos) << show(args, r);
}

TEST(CliMessages, GeometryErrorsNameTheFile) {
  // Before: "dec: error: geometry: edge 3 [2 3] has zero volume", no file.
  const std::string zero = write_temp("messages_zero_edge.obj", "v 0 0 0\nv 1 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 3 4\n");
#if DEC_WITH_SUITESPARSE
  expect_one_line_error({"harmonic", "poisson", zero, "--quiet"}, {zero + ": geometry: ", "zero volume"});
  expect_one_line_error({"harmonic", "hodge", zero, "--quiet"}, {zero + ": geometry: ", "zero volume"});
#endif
  expect_one_line_error({"info", zero}, {zero + ": geometry: ", "zero volume"});
}

#if DEC_WITH_SUITESPARSE
TEST(CliMessages, BuiltInMeshesTooSmallAreNamedByTheirOption) {
  // Before: "torus_surface_staggered: needs n_major ≥ 3 and an even n_minor ≥ 4 (got 1, 0)".
  expect_one_line_error({"harmonic", "hodge", "--n", "1", "--quiet"}, {"--n 1", "torus", "n ≥ 8"});
  // Before: "DirichletProblem: every unknown is constrained; nothing to solve".
  expect_one_line_error({"harmonic", "poisson", "--n", "1", "--refine", "0", "--quiet"},
                        {"box(n=1, kuhn): ", "every vertex carries Dirichlet data", "--n"});
  // Before: "cavity_modes: 11 modes asked, ..." (the cavity already said --modes).
  expect_one_line_error({"maxwell", "pulse", "--n", "2", "--refine", "0", "--quiet"},
                        {"--modes 11", "box(n=2, kuhn)", "nonzero cavity modes"});
}
#endif

TEST(CliMessages, OptionValuesThatDoNotFitAreNamedByTheFlag) {
  // Before: "dec: error: : -o: no file name given".
  expect_one_line_error({"generate", "cube", "-o", ""}, {"dec: error: -o: no file name given"});
#if DEC_WITH_CGAL
  // Before: "box_surface: need lower < upper in every coordinate (finite), ...".
  expect_one_line_error({"tetrahedralize", "--box", "1,1,1,0,0,0", "--size", "0.5", "-o", temp_path("t.mesh")},
                        {"--box 1,1,1,0,0,0: needs x0 < x1"});
#endif
#if DEC_WITH_CGAL
  // Before: 2147483648 wrapped to a negative Index ("meshing options: max_vertices is negative").
  expect_usage_error({"tetrahedralize", "--box", "0,0,0,1,1,1", "--size", "0.5", "--max-vertices", "2147483648", "-o",
                      temp_path("t.mesh")},
                     {"--max-vertices: Value 2147483648 not in range 0 to 2147483647"});
  // Before: "max_vertices = 16", "tetrahedralize_box: feature_angle 0 must be in (0, 90)".
  expect_one_line_error({"tetrahedralize", "--box", "0,0,0,1,1,1", "--size", "0.5", "--max-vertices", "16", "-o",
                         temp_path("t.mesh")},
                        {"--max-vertices = 16"});
  expect_one_line_error({"tetrahedralize", "--box", "0,0,0,1,1,1", "--size", "0.5", "--feature-angle", "0", "-o",
                         temp_path("t.mesh")},
                        {"--feature-angle 0 must be in (0, 90)"});
#endif
#if DEC_WITH_SUITESPARSE
  // Before: "cannot open 'ALL': No such file or directory", no flag.
  expect_one_line_error({"harmonic", "poisson", "--n", "2", "--refine", "0", "--source", "ALL", "--quiet"},
                        {"--source ALL: neither manufactured, zero, one nor a file of values"});
  // Before: "unknown solver method \"1\" (methods: ...)", no flag.
  expect_one_line_error({"maxwell", "cavity", "--n", "2", "--refine", "0", "--modes", "3", "--solver", "1", "--quiet"},
                        {"--solver 1: unknown factorisation"});
  // Before: ran both, then failed the order-in-dt check "not enough steps with a measurable error".
  expect_one_line_error({"maxwell", "pulse", "--n", "3", "--modes", "1", "--dt-fraction", "0.5,0.5", "--quiet"},
                        {"--dt-fraction: 0.5 is given twice"});
#endif
}

TEST(CliMessages, HugeCountsArePrintedShort) {
#if DEC_WITH_CGAL
  // Before: "about infe-2147483647 tetrahedra".
  expect_one_line_error({"tetrahedralize", "--box", "0,0,0,1,1,1", "--size", "1e-300", "-o", temp_path("t.mesh")},
                        {"more than 1e308 tetrahedra", "--max-cells"});
#endif
}

#if DEC_WITH_SUITESPARSE
TEST(CliMessages, AFailedCheckIsAnErrorLineAfterTheReport) {
  // --force runs a step above the stability bound (refused without it);
  // the run then grows and fails its check. Before: exit 1 with the
  // report, a "dec maxwell pulse:" line and no "dec: error:".
  const std::vector<std::string> args{"maxwell", "pulse", "--n", "3", "--dt-fraction", "1.5", "--force", "--quiet"};
  const Result r = run(args);
  EXPECT_EQ(r.status, 1) << show(args, r);
  EXPECT_NE(r.out.find("the run stays bounded"), std::string::npos) << show(args, r);
  EXPECT_EQ(error_lines(r.err), 1) << show(args, r);
  EXPECT_NE(r.err.find("dec: error: box(n=3, kuhn): 1 of 1 check failed: level 0, dt = 1.5 dt_max: the run stays "
                       "bounded (the energy grew"),
            std::string::npos)
      << show(args, r);
  EXPECT_EQ(r.err.find("dec maxwell pulse: the energy"), std::string::npos) << show(args, r);
}
#endif

TEST(CliMessages, AnUnstableTransportRunIsOneErrorLine) {
  // A time step that overflows at once. Before: "grew by a factor -nan",
  // twice (a "dec transport:" line, then the report's).
  const std::vector<std::string> t{"transport", "--domain", "square", "--n", "2", "--refine", "0", "--time", "1e308",
                                   "--quiet"};
  const Result tr = run(t);
  EXPECT_EQ(tr.status, 1) << show(t, tr);
  EXPECT_EQ(std::count(tr.err.begin(), tr.err.end(), '\n'), 1) << show(t, tr);
  EXPECT_NE(tr.err.find("no longer finite (nan or inf)"), std::string::npos) << show(t, tr);
}

#if DEC_WITH_SUITESPARSE
TEST(CliMessages, HodgeOnABowTieAndAMoebiusStripSucceedsOrSaysWhy) {
  // Before: exit 1 with a report and no error line (Lefschetz duality
  // "failed" on a non-manifold / non-orientable mesh; now n/a).
  const std::string bowtie =
      write_temp("messages_bowtie.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv -1 0 0\nv 0 -1 0\nf 1 2 3\nf 1 4 5\n");
  std::ostringstream mobius;
  const int n = 8;
  for (int k = 0; k < n; ++k)
    for (double t : {-0.3, 0.3}) {
      const double a = 2 * 3.14159265358979323846 * k / n, r = 1 + t * std::cos(a / 2);
      mobius << "v " << r * std::cos(a) << " " << r * std::sin(a) << " " << t * std::sin(a / 2) << "\n";
    }
  for (int k = 0; k < n; ++k) {
    const int a0 = 2 * k + 1, b0 = 2 * k + 2, a1 = k < n - 1 ? 2 * k + 3 : 2, b1 = k < n - 1 ? 2 * k + 4 : 1;
    mobius << "f " << a0 << " " << b0 << " " << b1 << "\nf " << a0 << " " << b1 << " " << a1 << "\n";
  }
  for (const std::string& mesh : {bowtie, write_temp("messages_mobius.obj", mobius.str())}) {
    const std::vector<std::string> args{"harmonic", "hodge", mesh, "--quiet"};
    const Result r = run(args);
    EXPECT_TRUE(r.status == 0 || (r.status == 1 && error_lines(r.err) == 1)) << show(args, r);
    EXPECT_EQ(error_lines(r.err), r.status == 0 ? 0 : 1) << show(args, r);
  }
}
#endif
