// `dec harmonic <poisson|laplace|spectrum|hodge>` as a user runs it
// (docs/harmonic.md, docs/cli-json.md): the JSON runs and checks, the
// CSV and SVG outputs, invariance under scaling and translation, the
// Laplace problem on labelled boundary parts of a file, and bad input
// as one-line errors. Small meshes only: the whole suite takes seconds.

#include "cli_support.hpp"
#include "svg_support.hpp"
#include "vtu_support.hpp"

#include <nlohmann/json.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iterator>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using namespace dec::test;

// A successful run's document (cli_support.hpp); with --quiet nothing on stderr.
json run_quiet_json(const std::vector<std::string>& args) {
  const Result r = run(args);
  if (std::find(args.begin(), args.end(), "--quiet") != args.end()) EXPECT_EQ(r.err, "") << show(args, r);
  return json_of(args, r);
}

bool close(double a, double b, double relative) { return std::abs(a - b) <= relative * std::max(std::abs(a), std::abs(b)); }

void expect_all_checks_passed(const json& doc) {
  EXPECT_EQ(at(doc, "/passed"), true) << doc.dump(1);
  ASSERT_TRUE(at(doc, "/checks").is_array()) << doc.dump(1);
  EXPECT_FALSE(doc["checks"].empty());
  for (const json& c : doc["checks"]) EXPECT_EQ(c.value("passed", false), true) << c.dump();
}

const json* find_check(const json& doc, const std::string& fragment) {
  if (!at(doc, "/checks").is_array()) return nullptr;
  for (const json& c : doc["checks"])
    if (c.value("name", "").find(fragment) != std::string::npos) return &c;
  return nullptr;
}

// One CSV record split into fields (RFC 4180 quoting: "a, b" and "").
std::vector<std::string> csv_fields(const std::string& line) {
  std::vector<std::string> fields(1);
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') fields.back() += '"', ++i;
      else if (c == '"') quoted = false;
      else fields.back() += c;
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      fields.emplace_back();
    } else {
      fields.back() += c;
    }
  }
  return fields;
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);)
    if (!line.empty()) lines.push_back(line);
  return lines;
}

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto p = text.find(what); p != std::string::npos; p = text.find(what, p + what.size())) ++n;
  return n;
}

// --- 1. Poisson: the runs of the JSON document ---------------------------------

TEST(CliHarmonicPoisson, TwoSolversOnThreeLevelsConvergeAtOrderTwoAndAgree) {
  const json doc = run_quiet_json({"harmonic", "poisson", "--n", "2", "--refine", "2", "--solver", "cholmod,cg", "--json",
                             "--quiet"});
  EXPECT_EQ(at(doc, "/command"), "harmonic");
  EXPECT_EQ(at(doc, "/problem"), "poisson");
  EXPECT_EQ(at(doc, "/star"), "automatic");
  // The Kuhn boxes' stars are positive (⋆1 ≥ 0 suffices for the stiffness):
  // automatic keeps them.
  EXPECT_EQ(at(doc, "/inner_products/0/inner_product"), "diagonal");
  EXPECT_TRUE(at(doc, "/schema").is_string());
  expect_all_checks_passed(doc);
  const json runs = at(doc, "/runs");
  ASSERT_TRUE(runs.is_array());
  ASSERT_EQ(runs.size(), 6u) << runs.dump(1);

  for (const std::string solver : {"cholmod", "cg"}) {
    SCOPED_TRACE(solver);
    std::vector<json> mine;
    for (const json& r : runs)
      if (r.value("solver", "") == solver) mine.push_back(r);
    ASSERT_EQ(mine.size(), 3u);
    for (int level = 0; level < 3; ++level) {
      const json& r = mine[level];
      SCOPED_TRACE("level " + std::to_string(level));
      EXPECT_EQ(r.value("status", ""), "ok") << r.dump();
      EXPECT_EQ(r.value("level", -1), level);
      // The box n = 2·2^level has (n − 1)³ interior vertices, the unknowns.
      const long long n = 2LL << level;
      EXPECT_EQ(at(r, "/dofs"), (n - 1) * (n - 1) * (n - 1));
      EXPECT_EQ(at(r, "/vertices"), (n + 1) * (n + 1) * (n + 1));
      const json s = r["seconds"];
      ASSERT_TRUE(s["build"].is_number() && s["factor"].is_number() && s["solve"].is_number() && s["total"].is_number())
          << r.dump();
      const double sum = s["build"].get<double>() + s["factor"].get<double>() + s["solve"].get<double>();
      EXPECT_NEAR(s["total"].get<double>(), sum, 1e-12) << r.dump();
      EXPECT_GE(s["build"].get<double>(), 0);
      ASSERT_TRUE(at(r, "/error/relative_l2").is_number()) << r.dump();
      if (level > 0) {
        EXPECT_LT(r["error"]["relative_l2"].get<double>(), mine[level - 1]["error"]["relative_l2"].get<double>());
        EXPECT_LT(r["h"].get<double>(), mine[level - 1]["h"].get<double>());
      } else {
        EXPECT_TRUE(at(r, "/order/l2").is_null()) << "no previous level to compare with: " << r.dump();
      }
    }
    ASSERT_TRUE(at(mine[2], "/order/l2").is_number()) << mine[2].dump();
    const double order = mine[2]["order"]["l2"].get<double>();
    EXPECT_GE(order, 1.7);
    EXPECT_LE(order, 2.3);
  }
  // Same system, same error: a direct and an iterative solver (CG to its
  // default tolerance, which is far below the discretisation error).
  for (std::size_t i = 0; i < runs.size(); i += 2) {
    ASSERT_EQ(runs[i].value("solver", ""), "cholmod");
    ASSERT_EQ(runs[i + 1].value("solver", ""), "cg");
    ASSERT_EQ(runs[i]["level"], runs[i + 1]["level"]);
    for (const std::string key : {"l2", "max", "relative_l2", "relative_max"})
      EXPECT_TRUE(close(runs[i]["error"][key].get<double>(), runs[i + 1]["error"][key].get<double>(), 1e-8))
          << key << ": " << runs[i]["error"].dump() << " vs " << runs[i + 1]["error"].dump();
  }
}

// --- 2. --csv and --plot ----------------------------------------------------------

TEST(CliHarmonicPoisson, CsvHasOneRowPerRunAndThePlotOneCurvePerSolver) {
  const std::string csv = temp_path("poisson.csv"), svg = temp_path("poisson.svg");
  fs::remove(csv);
  fs::remove(svg);
  const json doc = run_quiet_json({"harmonic", "poisson", "--n", "2", "--refine", "2", "--solver", "cholmod,cg", "--csv", csv,
                             "--plot", svg, "--json", "--quiet"});
  ASSERT_TRUE(at(doc, "/runs").is_array());
  const json& runs = doc["runs"];

  const std::vector<std::string> lines = lines_of(read_whole(csv));
  ASSERT_EQ(lines.size(), runs.size() + 1) << read_whole(csv);
  const std::vector<std::string> header = csv_fields(lines[0]);
  ASSERT_GE(header.size(), 5u) << lines[0];
  EXPECT_EQ(std::vector<std::string>(header.begin(), header.begin() + 4),
            (std::vector<std::string>{"problem", "mesh", "level", "h"}))
      << lines[0];
  const auto column = [&](const std::string& name) {
    return static_cast<std::size_t>(std::find(header.begin(), header.end(), name) - header.begin());
  };
  for (const std::string name : {"solver", "status", "total_s", "relative_l2", "order_l2"})
    EXPECT_LT(column(name), header.size()) << "no column " << name << " in " << lines[0];
  EXPECT_LT(column("h"), column("order_l2"));
  if (column("relative_l2") >= header.size() || column("solver") >= header.size()) return;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const std::vector<std::string> f = csv_fields(lines[i + 1]);
    ASSERT_EQ(f.size(), header.size()) << lines[i + 1];  // the mesh "box(n=2, kuhn)" is quoted
    EXPECT_EQ(f[0], "poisson");
    EXPECT_EQ(f[1], runs[i]["mesh"].get<std::string>());
    EXPECT_EQ(f[2], std::to_string(runs[i]["level"].get<int>()));
    EXPECT_EQ(f[column("solver")], runs[i]["solver"].get<std::string>());
    EXPECT_EQ(f[column("status")], "ok");
    EXPECT_TRUE(close(std::stod(f[column("relative_l2")]), runs[i]["error"]["relative_l2"].get<double>(), 1e-12))
        << lines[i + 1];
    // order_l2 empty on the first level, a number after.
    EXPECT_EQ(f[column("order_l2")].empty(), runs[i]["level"].get<int>() == 0) << lines[i + 1];
  }

  const std::string plot = read_whole(svg);
  ASSERT_FALSE(plot.empty()) << svg;
  EXPECT_TRUE(plot.rfind("<?xml", 0) == 0 || plot.rfind("<svg", 0) == 0) << plot.substr(0, 80);
  EXPECT_NE(plot.find("</svg>"), std::string::npos);
  EXPECT_EQ(count(plot, "<polyline"), 2u) << "one curve per solver";
  EXPECT_NE(plot.find("cholmod"), std::string::npos);
  EXPECT_NE(plot.find(">cg<"), std::string::npos) << "a legend entry for cg";
}

// --- 2b. --residual-plot and runs[].residual_history -------------------------------

// Each run's history as the JSON has it: a CG run from 1 (x₀ = 0) over
// iterations + 1 entries, a direct run one entry; the last is the run's
// residual (the same double: JSON keeps 17 digits).
void expect_history_ends_at_residual(const json& run, bool iterative) {
  SCOPED_TRACE(run.dump());
  ASSERT_TRUE(at(run, "/residual_history").is_array());
  const std::vector<double> history = run["residual_history"].get<std::vector<double>>();
  ASSERT_FALSE(history.empty());
  EXPECT_EQ(history.back(), run["residual"].get<double>());
  if (iterative) {
    EXPECT_EQ(history.size(), run["iterations"].get<std::size_t>() + 1);
    EXPECT_EQ(history.front(), 1.0);
    EXPECT_LE(history.back(), 1e-10);
  } else {
    EXPECT_EQ(history.size(), 1u);
    EXPECT_EQ(run["iterations"], 0);
  }
}

TEST(CliHarmonicPoisson, ResidualPlotOfCgHasOneCurvePerRunWithItsWholeHistory) {
  const std::string svg = temp_path("poisson-residuals.svg");
  fs::remove(svg);
  const json doc = run_quiet_json({"harmonic", "poisson", "--n", "3", "--refine", "2", "--solver", "cg",
                                   "--residual-plot", svg, "--json", "--quiet"});
  expect_all_checks_passed(doc);
  const json& runs = doc["runs"];
  ASSERT_EQ(runs.size(), 3u);
  for (const json& r : runs) expect_history_ends_at_residual(r, true);
  const std::string plot = read_whole(svg);
  ASSERT_FALSE(plot.empty()) << svg;
  EXPECT_EQ(plot.rfind("<?xml", 0), 0u);
  EXPECT_EQ(xml_problem(plot), "");
  const auto curves = polylines(plot);
  ASSERT_EQ(curves.size(), runs.size()) << "one curve per run";
  for (std::size_t i = 0; i < runs.size(); ++i) {
    // Every iteration drawn (but an exact 0, which log axes cannot show).
    const std::vector<double> history = runs[i]["residual_history"].get<std::vector<double>>();
    EXPECT_EQ(curves[i].size(), static_cast<std::size_t>(std::count_if(history.begin(), history.end(),
                                                                       [](double v) { return v > 0; })));
    EXPECT_GT(curves[i].size(), 1u);
    EXPECT_NE(plot.find(">level " + std::to_string(i) + ", cg</text>"), std::string::npos) << "legend: level × solver";
  }
  EXPECT_NE(plot.find("relative residual against iteration"), std::string::npos);
}

TEST(CliHarmonicPoisson, ResidualPlotOfDirectSolvesShowsTheirOnePoint) {
  const std::string svg = temp_path("poisson-direct-residuals.svg");
  fs::remove(svg);
  const json doc = run_quiet_json({"harmonic", "poisson", "--n", "4", "--refine", "1", "--solver", "cholmod",
                                   "--residual-plot", svg, "--json", "--quiet"});
  const json& runs = doc["runs"];
  ASSERT_EQ(runs.size(), 2u);
  for (const json& r : runs) expect_history_ends_at_residual(r, false);
  const std::string plot = read_whole(svg);
  EXPECT_EQ(xml_problem(plot), "");
  const auto curves = polylines(plot);
  ASSERT_EQ(curves.size(), 2u) << "the direct points, not an empty frame";
  for (const auto& c : curves) EXPECT_EQ(c.size(), 1u);
  for (std::size_t i = 1; i < curves.size(); ++i) EXPECT_EQ(curves[i][0].first, curves[0][0].first) << "iteration 0";
  EXPECT_EQ(plot.find("no data to plot"), std::string::npos);
  EXPECT_NE(plot.find("no run kept a history"), std::string::npos) << "the note says why there are only points";
}

// --- 3. scale and translation invariance --------------------------------------

TEST(CliHarmonicPoisson, RelativeErrorsDoNotDependOnScaleOrPosition) {
  // n = 3: vertex coordinates k/3 and k/6, not binary fractions, so a
  // translated mesh is really rounded (a dyadic box at 1e8 is exact).
  const std::vector<std::string> base{"harmonic", "poisson", "--n", "3", "--refine", "1", "--solver", "cholmod",
                                      "--json", "--quiet"};
  const auto relative_l2 = [&](std::vector<std::string> extra) {
    std::vector<std::string> args = base;
    args.insert(args.end(), extra.begin(), extra.end());
    const json doc = run_quiet_json(args);
    std::vector<double> e;
    if (at(doc, "/runs").is_array())
      for (const json& r : doc["runs"]) {
        EXPECT_EQ(r.value("status", ""), "ok") << r.dump();
        e.push_back(at(r, "/error/relative_l2").is_number() ? r["error"]["relative_l2"].get<double>() : -1);
      }
    return e;
  };
  const std::vector<double> plain = relative_l2({});
  const std::vector<double> scaled = relative_l2({"--scale", "1e-6"});
  const std::vector<double> moved = relative_l2({"--translate", "1e8"});
  ASSERT_EQ(plain.size(), 2u);
  ASSERT_EQ(scaled.size(), plain.size());
  ASSERT_EQ(moved.size(), plain.size());
  // Tolerance 1e-6 relative. Scaling by 1e-6 only rounds each coordinate
  // once (relative 1e-16). At 1e8 a coordinate is representable to half
  // an ulp, 1.5e-8 / 2 absolute (ulp(1e8) = 2^-26 ≈ 1.5e-8): against the
  // edges of 1/6 that perturbs the geometry by ~1e-7 relative, and the
  // relative errors (about 1e-2) move by about as much relatively (8e-8
  // observed). A solver or a geometry computed on absolute coordinates
  // (cancellation in circumcentres, |x|² terms) would lose far more.
  for (std::size_t i = 0; i < plain.size(); ++i) {
    EXPECT_GT(plain[i], 0);
    EXPECT_TRUE(close(scaled[i], plain[i], 1e-6)) << "level " << i << ": " << scaled[i] << " vs " << plain[i];
    EXPECT_TRUE(close(moved[i], plain[i], 1e-6)) << "level " << i << ": " << moved[i] << " vs " << plain[i];
  }
}

// --- 8. the Galerkin star --------------------------------------------------------

TEST(CliHarmonicPoisson, GalerkinStarConvergesAtOrderTwoWithItsOwnErrors) {
  const auto runs_of = [](const std::string& star) {
    const json doc = run_quiet_json({"harmonic", "poisson", "--n", "4", "--refine", "2", "--solver", "cholmod", "--star",
                               star, "--json", "--quiet"});
    EXPECT_EQ(at(doc, "/star"), star);
    expect_all_checks_passed(doc);
    return at(doc, "/runs");
  };
  const json galerkin = runs_of("galerkin"), diagonal = runs_of("diagonal");
  ASSERT_TRUE(galerkin.is_array() && diagonal.is_array());
  ASSERT_EQ(galerkin.size(), 3u);
  ASSERT_EQ(diagonal.size(), 3u);
  for (std::size_t i = 0; i < galerkin.size(); ++i) {
    EXPECT_EQ(galerkin[i].value("status", ""), "ok") << galerkin[i].dump();
    // Same stiffness on the Kuhn box (cotan = P1), but the load is M0 f,
    // not ⋆0 f: the errors differ.
    const double g = galerkin[i]["error"]["relative_l2"].get<double>(),
                 d = diagonal[i]["error"]["relative_l2"].get<double>();
    EXPECT_FALSE(close(g, d, 1e-3)) << "level " << i << ": galerkin " << g << ", diagonal " << d;
  }
  ASSERT_TRUE(at(galerkin[2], "/order/l2").is_number());
  EXPECT_GE(galerkin[2]["order"]["l2"].get<double>(), 1.7);
  EXPECT_LE(galerkin[2]["order"]["l2"].get<double>(), 2.3);
}

TEST(CliHarmonicPoisson, GalerkinStarOnTheSmallestBoxesSolvesEveryLevel) {
  // n = 2 starts with one unknown, before the asymptotic range of the
  // Galerkin load (per-level orders 1.26, 1.83): every solve is fine and
  // the last order is about 2. The exit status is not asserted here: the
  // fitted order over all three levels includes the one-unknown mesh.
  const std::vector<std::string> args{"harmonic", "poisson", "--n",    "2",      "--refine", "2",
                                      "--star",   "galerkin", "--json", "--quiet"};
  const Result r = run(args);
  ASSERT_TRUE(r.status == 0 || r.status == 1) << show(args, r);
  const json doc = json::parse(r.out);
  ASSERT_EQ(at(doc, "/runs").size(), 3u) << r.out;
  for (const json& run : doc["runs"]) EXPECT_EQ(run.value("status", ""), "ok") << run.dump();
  ASSERT_TRUE(at(doc, "/runs/2/order/l2").is_number());
  EXPECT_GE(doc["runs"][2]["order"]["l2"].get<double>(), 1.7);
  EXPECT_LE(doc["runs"][2]["order"]["l2"].get<double>(), 2.3);
  EXPECT_EQ(r.status == 0, at(doc, "/passed") == true) << "exit status and \"passed\" agree";
}

// --- 4. Laplace: reproduction of (piecewise) linear solutions --------------------

TEST(CliHarmonicLaplace, LinearSolutionIsReproducedToRoundOff) {
  const json doc = run_quiet_json({"harmonic", "laplace", "--n", "3", "--refine", "1", "--json", "--quiet"});
  EXPECT_EQ(at(doc, "/problem"), "laplace");
  expect_all_checks_passed(doc);
  ASSERT_EQ(at(doc, "/runs").size(), 2u);
  for (const json& r : doc["runs"]) {
    EXPECT_EQ(r.value("status", ""), "ok") << r.dump();
    ASSERT_TRUE(at(r, "/error/relative_max").is_number()) << r.dump();
    EXPECT_LE(r["error"]["relative_max"].get<double>(), 1e-10) << r.dump();
  }
  EXPECT_NE(find_check(doc, "reproduced to round-off"), nullptr) << doc.dump(1);
}

TEST(CliHarmonicLaplace, LayeredCoefficientOfContrastMillionIsReproducedToRoundOff) {
  const json doc = run_quiet_json({"harmonic", "laplace", "--coefficient", "layered", "--contrast", "1e6", "--n", "4",
                             "--solver", "cholmod", "--json", "--quiet"});
  EXPECT_EQ(at(doc, "/coefficient"), "layered");
  EXPECT_EQ(at(doc, "/contrast"), 1e6);
  expect_all_checks_passed(doc);
  ASSERT_EQ(at(doc, "/runs").size(), 1u);
  const json& r = doc["runs"][0];
  EXPECT_EQ(r.value("solver", ""), "cholmod");
  EXPECT_EQ(r.value("status", ""), "ok") << r.dump();
  ASSERT_TRUE(at(r, "/error/relative_max").is_number()) << r.dump();
  EXPECT_LE(r["error"]["relative_max"].get<double>(), 1e-8) << r.dump();
  const json* check = find_check(doc, "reproduced to round-off");
  ASSERT_NE(check, nullptr) << doc.dump(1);
  EXPECT_EQ(check->value("passed", false), true) << check->dump();
}

// An odd n puts the interface z = ½ inside the elements: the piecewise-
// linear solution is not in the discrete space, so the run warns and
// makes no round-off claim, and its error is a discretisation error.
TEST(CliHarmonicLaplace, LayersNotAlignedWithTheMeshAreWarnedAboutAndNotCheckedAsExact) {
  const json doc = run_quiet_json({"harmonic", "laplace", "--coefficient", "layered", "--n", "3", "--solver", "cholmod",
                             "--json", "--quiet"});
  expect_all_checks_passed(doc);
  EXPECT_EQ(find_check(doc, "reproduced to round-off"), nullptr) << doc.dump(1);
  ASSERT_EQ(at(doc, "/warnings").size(), 1u);
  EXPECT_NE(doc["warnings"][0].get<std::string>().find("interface cuts through elements"), std::string::npos);
  EXPECT_GT(doc["runs"][0]["error"]["relative_max"].get<double>(), 1e-3) << "not round-off";
}

// --- 5. Laplace on a file's labelled boundary parts -------------------------------

// The unit cube as 2×2×2 cubes, each split into the 6 Kuhn tetrahedra
// (positively oriented), with the boundary triangles on z = 0 (label 1,
// "bottom") and on z = 1 (label 2, "top"). Vertex (i, j, k) is number
// 1 + i + 3j + 9k.
struct LabelledCube {
  std::vector<std::array<double, 3>> vertices;
  std::vector<std::array<int, 4>> tetrahedra;
  std::vector<std::array<int, 3>> bottom, top;

  LabelledCube() {
    const int n = 2;
    const auto id = [](int i, int j, int k) { return 1 + i + 3 * j + 9 * k; };
    for (int k = 0; k <= n; ++k)
      for (int j = 0; j <= n; ++j)
        for (int i = 0; i <= n; ++i) vertices.push_back({i / 2.0, j / 2.0, k / 2.0});
    const std::array<std::array<int, 3>, 6> orders{{{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}}};
    for (int k = 0; k < n; ++k)
      for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
          for (const auto& order : orders) {
            std::array<int, 3> p{i, j, k};
            std::array<int, 4> t{};
            std::array<std::array<int, 3>, 4> c{};
            c[0] = p;
            t[0] = id(p[0], p[1], p[2]);
            for (int s = 0; s < 3; ++s) {
              ++p[order[s]];
              c[s + 1] = p;
              t[s + 1] = id(p[0], p[1], p[2]);
            }
            std::array<std::array<int, 3>, 3> e{};
            for (int r = 0; r < 3; ++r)
              for (int a = 0; a < 3; ++a) e[r][a] = c[r + 1][a] - c[0][a];
            const int det = e[0][0] * (e[1][1] * e[2][2] - e[1][2] * e[2][1]) -
                            e[0][1] * (e[1][0] * e[2][2] - e[1][2] * e[2][0]) +
                            e[0][2] * (e[1][0] * e[2][1] - e[1][1] * e[2][0]);
            if (det < 0) std::swap(t[2], t[3]);
            tetrahedra.push_back(t);
          }
          if (k == 0) {
            bottom.push_back({id(i, j, 0), id(i + 1, j, 0), id(i + 1, j + 1, 0)});
            bottom.push_back({id(i, j, 0), id(i, j + 1, 0), id(i + 1, j + 1, 0)});
          }
          if (k == n - 1) {
            top.push_back({id(i, j, n), id(i + 1, j, n), id(i + 1, j + 1, n)});
            top.push_back({id(i, j, n), id(i, j + 1, n), id(i + 1, j + 1, n)});
          }
        }
  }

  std::string medit() const {
    std::ostringstream s;
    s << "MeshVersionFormatted 2\nDimension 3\nVertices\n" << vertices.size() << "\n";
    for (const auto& v : vertices) s << v[0] << " " << v[1] << " " << v[2] << " 0\n";
    s << "Triangles\n" << bottom.size() + top.size() << "\n";
    for (const auto& t : bottom) s << t[0] << " " << t[1] << " " << t[2] << " 1\n";
    for (const auto& t : top) s << t[0] << " " << t[1] << " " << t[2] << " 2\n";
    s << "Tetrahedra\n" << tetrahedra.size() << "\n";
    for (const auto& t : tetrahedra) s << t[0] << " " << t[1] << " " << t[2] << " " << t[3] << " 0\n";
    s << "End\n";
    return s.str();
  }

  std::string gmsh22() const {
    std::ostringstream s;
    s << "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$PhysicalNames\n3\n2 1 \"bottom\"\n2 2 \"top\"\n3 3 \"solid\"\n"
         "$EndPhysicalNames\n$Nodes\n"
      << vertices.size() << "\n";
    for (std::size_t i = 0; i < vertices.size(); ++i)
      s << i + 1 << " " << vertices[i][0] << " " << vertices[i][1] << " " << vertices[i][2] << "\n";
    s << "$EndNodes\n$Elements\n" << bottom.size() + top.size() + tetrahedra.size() << "\n";
    int e = 0;
    for (const auto& t : bottom) s << ++e << " 2 2 1 1 " << t[0] << " " << t[1] << " " << t[2] << "\n";
    for (const auto& t : top) s << ++e << " 2 2 2 2 " << t[0] << " " << t[1] << " " << t[2] << "\n";
    for (const auto& t : tetrahedra) s << ++e << " 4 2 3 3 " << t[0] << " " << t[1] << " " << t[2] << " " << t[3] << "\n";
    s << "$EndElements\n";
    return s.str();
  }
};

TEST(CliHarmonicLaplace, LabelledPartsOfAMeditFileCarryTheDirichletData) {
  const std::string path = write_temp("labelled-cube.mesh", LabelledCube().medit());
  const json doc = run_quiet_json({"harmonic", "laplace", path, "--dirichlet", "label:1=0", "--dirichlet", "label:2=1",
                             "--json", "--quiet"});
  expect_all_checks_passed(doc);
  EXPECT_EQ(at(doc, "/input/file"), path) << at(doc, "/input").dump();
  EXPECT_EQ(at(doc, "/input/format"), "medit");
  ASSERT_EQ(at(doc, "/runs").size(), 1u) << doc.dump(1);
  const json& r = doc["runs"][0];
  EXPECT_EQ(r.value("status", ""), "ok") << r.dump();
  EXPECT_EQ(at(r, "/vertices"), 27);
  EXPECT_EQ(at(r, "/dofs"), 27 - 18) << "9 vertices at z = 1/2 are free (the sides are natural)";
  // No exact solution in the document, but the maximum principle: u = z
  // on this mesh, between the data 0 and 1 and reaching both.
  const std::string note = r.value("note", "");
  EXPECT_NE(note.find("u in [0, 1]"), std::string::npos) << note;
  EXPECT_NE(note.find("data in [0, 1]"), std::string::npos) << note;
  EXPECT_EQ(note.find("outside the data"), std::string::npos) << note;
}

TEST(CliHarmonicLaplace, NamedPartsOfAGmshFileCarryTheDirichletData) {
  const std::string path = write_temp("labelled-cube.msh", LabelledCube().gmsh22());
  const json doc = run_quiet_json({"harmonic", "laplace", path, "--dirichlet", "name:bottom=0", "--dirichlet", "name:top=1",
                             "--json", "--quiet"});
  expect_all_checks_passed(doc);
  ASSERT_EQ(at(doc, "/runs").size(), 1u) << doc.dump(1);
  EXPECT_EQ(at(doc, "/runs/0/status"), "ok");
  EXPECT_EQ(at(doc, "/runs/0/dofs"), 9);
  EXPECT_NE(at(doc, "/runs/0/note").get<std::string>().find("u in [0, 1]"), std::string::npos)
      << at(doc, "/runs/0/note");
  expect_one_line_error({"harmonic", "laplace", path, "--dirichlet", "name:inlet=1"},
                        {"name:inlet", "label:1 (name:bottom)", "label:2 (name:top)"});
}

TEST(CliHarmonicLaplace, UnknownOrMissingLabelsAreErrorsListingTheMeshLabels) {
  const std::string path = write_temp("labelled-cube-2.mesh", LabelledCube().medit());
  expect_one_line_error({"harmonic", "laplace", path, "--dirichlet", "label:7=1"}, {"label:7", "label:1", "label:2"});
  expect_one_line_error({"harmonic", "laplace", path}, {path, "--dirichlet", "label:1", "label:2"});
  expect_one_line_error({"harmonic", "laplace", path, "--dirichlet", "label:1=abc"}, {"label:1=abc", "'abc'"});
  expect_one_line_error({"harmonic", "laplace", path, "--dirichlet", "inlet"}, {"inlet", "PART=VALUE"});
  expect_one_line_error({"harmonic", "laplace", path, "--dirichlet", "nowhere=1"}, {"nowhere"});
}

// --- 5b. Laplace on parts no bounding box can express: loops, components, where --

// u per vertex row of a laplace run's -o OUT.vtu (NaN: a row left out).
std::vector<double> solution_rows(const std::vector<std::string>& args, const std::string& out, json* doc = nullptr) {
  std::vector<std::string> all = args;
  for (const char* a : {"-o", "", "--json", "--quiet"}) all.push_back(a);
  all[all.size() - 3] = out;
  const json d = run_quiet_json(all);
  if (doc) *doc = d;
  const VtuFile file = read_vtu(out);
  fs::remove(out);
  return file.point_data.count("u") ? file.point_data.at("u") : std::vector<double>();
}

TEST(CliHarmonicLaplace, TwoLoopsOfAnAnnulusGiveTheLogarithmicProfileWithinTheData) {
  const int m = 32, rings = 8;
  const double R0 = 1, R1 = 2;
  const std::string path = write_temp("annulus.obj", annulus_obj(m, rings, R0, R1));
  json doc;
  const std::vector<double> u = solution_rows({"harmonic", "laplace", path, "--dirichlet", "loop:0=0", "--dirichlet",
                                               "loop:1=1"},
                                              temp_path("annulus-u.vtu"), &doc);
  expect_all_checks_passed(doc);
  ASSERT_EQ(u.size(), static_cast<std::size_t>(m * (rings + 1)));
  EXPECT_EQ(at(doc, "/runs/0/dofs"), m * (rings - 1)) << "both circles are constrained, nothing else";
  // loop:0 is the inner circle (it holds the file's first edge): u = 0
  // there, 1 on the outer one; inside, strictly between (maximum
  // principle) and near ln(r/R0)/ln(R1/R0), the continuous solution.
  double worst = 0;
  for (int r = 0; r <= rings; ++r)
    for (int k = 0; k < m; ++k) {
      const double value = u[static_cast<std::size_t>(r * m + k)];
      const double radius = R0 + (R1 - R0) * r / rings, exact = std::log(radius / R0) / std::log(R1 / R0);
      if (r == 0 || r == rings) {
        EXPECT_EQ(value, r == 0 ? 0.0 : 1.0) << "row " << r * m + k;
      } else {
        EXPECT_GT(value, 0.0);
        EXPECT_LT(value, 1.0);
      }
      worst = std::max(worst, std::abs(value - exact));
    }
  EXPECT_LT(worst, 1e-3) << "the discrete solution is not the logarithmic profile (1.2e-4 measured)";
  // boundary=0 would give u = 0: the loops are two different parts.
  const json zero = run_quiet_json({"harmonic", "laplace", path, "--dirichlet", "boundary=0", "--json", "--quiet"});
  EXPECT_NE(at(zero, "/runs/0/note").get<std::string>().find("u in [0, 0]"), std::string::npos) << zero.dump(1);
}

TEST(CliHarmonicLaplace, WhereSelectsTheBoundaryVerticesSatisfyingEveryComparison) {
  const int m = 32, rings = 4;
  const std::string text = annulus_obj(m, rings, 1, 2);
  const std::string path = write_temp("annulus-where.obj", text);
  // Count in the file what where:x>=0&y>0.5 and where:x<-1.5 pick among the
  // boundary vertices (the two circles), as the program must.
  std::vector<std::array<double, 2>> xy;
  std::istringstream in(text);
  for (std::string tag; in >> tag;) {
    double x = 0, y = 0, z = 0;
    if (tag == "v" && in >> x >> y >> z) xy.push_back({x, y});
    else std::getline(in, tag);
  }
  std::size_t quadrant = 0, left_outer = 0;
  for (std::size_t v = 0; v < xy.size(); ++v) {
    const bool boundary = v < static_cast<std::size_t>(m) || v >= static_cast<std::size_t>(m * rings);
    quadrant += boundary && xy[v][0] >= 0 && xy[v][1] > 0.5;
    left_outer += boundary && xy[v][0] < -1.5;
  }
  ASSERT_GT(quadrant, 0u);
  ASSERT_GT(left_outer, 0u);
  json doc;
  const std::vector<double> u =
      solution_rows({"harmonic", "laplace", path, "--dirichlet", "where:x>=0&y>0.5=1", "--dirichlet",
                     "where: x < -1.5 =0"},
                    temp_path("annulus-where-u.vtu"), &doc);
  expect_all_checks_passed(doc);
  EXPECT_EQ(at(doc, "/runs/0/dofs"), static_cast<long long>(xy.size() - quadrant - left_outer));
  for (std::size_t v = 0; v < xy.size(); ++v) {
    const bool boundary = v < static_cast<std::size_t>(m) || v >= static_cast<std::size_t>(m * rings);
    if (boundary && xy[v][0] >= 0 && xy[v][1] > 0.5) EXPECT_EQ(u[v], 1.0) << "row " << v;
    if (boundary && xy[v][0] < -1.5) EXPECT_EQ(u[v], 0.0) << "row " << v;
    EXPECT_GE(u[v], 0.0);
    EXPECT_LE(u[v], 1.0);
  }
}

TEST(CliHarmonicLaplace, ComponentPartsAreTheBoundaryOfOneConnectedComponentNumberedByItsFirstVertex) {
  const std::string path = write_temp("two-grids.obj", two_grids_obj());
  json doc;
  const std::vector<double> u = solution_rows(
      {"harmonic", "laplace", path, "--dirichlet", "component:0=5", "--dirichlet", "component:1=-1"},
      temp_path("two-grids-u.vtu"), &doc);
  expect_all_checks_passed(doc);
  EXPECT_EQ(at(doc, "/runs/0/dofs"), 8) << "the 4 inner vertices of each grid";
  ASSERT_EQ(u.size(), 32u);
  // Component 0 holds the file's first vertex: the right grid (rows 0..15),
  // though the left grid's faces come first. Each is constant.
  for (std::size_t v = 0; v < 32; ++v) EXPECT_NEAR(u[v], v < 16 ? 5.0 : -1.0, 1e-12) << "row " << v;
}

// A component no part holds has only zero flux: u is not determined there.
// The refusal names it (it used to reach the solver as a failed pivot).
TEST(CliHarmonicLaplace, AComponentWithoutAPartIsRefusedNamingIt) {
  const std::string grids = write_temp("two-grids-free.obj", two_grids_obj());
  expect_one_line_error({"harmonic", "laplace", grids, "--dirichlet", "component:0=1"},
                        {"1 of its 2 connected components hold no --dirichlet part", "component 1",
                         "vertex 17 of the file", "--component N"});
  const json doc = run_json({"harmonic", "laplace", grids, "--json", "--quiet", "--component", "0", "--dirichlet",
                             "component:0=1"});
  expect_all_checks_passed(doc);
}

TEST(CliHarmonicLaplace, BadLoopComponentAndWherePartsAreOneLineErrorsNamingTheReason) {
  const std::string annulus = write_temp("annulus-errors.obj", annulus_obj(8, 2, 1, 2));
  const std::string grids = write_temp("two-grids-errors.obj", two_grids_obj());
  const std::string sphere = std::string(DEC_SOURCE_DIR) + "/meshes/sphere.obj";
  const auto laplace = [](const std::string& mesh, const std::string& part) {
    return std::vector<std::string>{"harmonic", "laplace", mesh, "--dirichlet", part};
  };
  expect_one_line_error(laplace(annulus, "loop:7=1"),
                        {"loop:7=1", annulus, "has 2 boundary loops", "loop:0 (8 vertices", "loop:1 (8 vertices",
                         "vertex 1 of the file", "vertex 17 of the file"});
  expect_one_line_error(laplace(annulus, "loop:x=1"), {"loop:x=1", "loop:N needs a non-negative integer"});
  expect_one_line_error(laplace(annulus, "loop:-1=1"), {"loop:-1=1", "non-negative"});
  expect_one_line_error(laplace(sphere, "loop:0=1"), {"loop:0=1", "no boundary loop", "closed"});
  expect_one_line_error(laplace(grids, "component:2=1"), {"component:2=1", "has 2 connected components",
                                                          "component:0..1", "first vertex in the file"});
  expect_one_line_error(laplace(sphere, "component:0=1"), {"component:0=1", "is closed", "no boundary vertex"});
  expect_one_line_error(laplace(annulus, "where:x<0&q>1=1"), {"where:x<0&q>1=1", "'q>1'", "AXIS OP NUMBER"});
  expect_one_line_error(laplace(annulus, "where:x=1=1"), {"'x=1'", "AXIS OP NUMBER"});
  expect_one_line_error(laplace(annulus, "where:x<one=1"), {"'x<one'", "'one' is not a finite number"});
  expect_one_line_error(laplace(annulus, "where:x<1&=1"), {"where:x<1&=1", "empty comparison"});
  expect_one_line_error(laplace(annulus, "where:x<=1"), {"where:x<=1", "PART=VALUE"});
  expect_one_line_error(laplace(annulus, "where:x<-9=1"),
                        {"where:x<-9=1", "no boundary vertex satisfies x<-9", "x in [-2, 2]"});
  expect_one_line_error(laplace(annulus, "ring:1=1"), {"unknown part 'ring:1'", "loop:N", "component:N", "where:EXPR"});
}

TEST(CliHarmonicLaplace, TwoLoopsOfARealScanCarryTheData) {
  const std::string path = std::string(DEC_REAL_MESHES) + "/beetle-alt.obj";
  if (!fs::exists(path)) GTEST_SKIP() << path << " is not here: not applicable";
  const json doc = run_quiet_json({"harmonic", "laplace", path, "--dirichlet", "loop:0=0", "--dirichlet", "loop:1=1",
                                   "--json", "--quiet"});
  expect_all_checks_passed(doc);
  const std::string note = at(doc, "/runs/0/note").get<std::string>();
  EXPECT_NE(note.find("u in [0, 1], data in [0, 1]"), std::string::npos) << note;
  EXPECT_EQ(note.find("outside the data"), std::string::npos) << note;
}

// --- 5c. --component: one connected component of a file, in its numbering ---------

// meshes/sphere.obj twice: first a copy moved by +5 in x (its vertices
// first: component 0), then the sphere itself, centred at the origin
// (component 1), whose faces come first.
std::string two_spheres_obj(std::size_t* rows_per_sphere) {
  std::istringstream in(read_whole(std::string(DEC_SOURCE_DIR) + "/meshes/sphere.obj"));
  std::vector<std::string> vertices;
  std::vector<std::vector<int>> faces;
  for (std::string line; std::getline(in, line);) {
    std::istringstream l(line);
    std::string tag;
    l >> tag;
    if (tag == "v") vertices.push_back(line.substr(2));
    if (tag == "f") faces.emplace_back(std::istream_iterator<int>(l), std::istream_iterator<int>());
  }
  std::ostringstream s;
  s << std::setprecision(17);
  for (const std::string& v : vertices) {
    std::istringstream p(v);
    double x = 0, y = 0, z = 0;
    p >> x >> y >> z;
    s << "v " << x + 5 << " " << y << " " << z << "\n";
  }
  for (const std::string& v : vertices) s << "v " << v << "\n";
  const int n = static_cast<int>(vertices.size());
  for (int offset : {n, 0})
    for (const auto& f : faces) s << "f " << f[0] + offset << " " << f[1] + offset << " " << f[2] + offset << "\n";
  *rows_per_sphere = vertices.size();
  return s.str();
}

TEST(CliHarmonicComponent, PoissonOnOneClosedComponentSolvesTheMeanZeroProblemInTheFilesNumbering) {
  std::size_t rows = 0;
  const std::string path = write_temp("two-spheres.obj", two_spheres_obj(&rows));
  expect_one_line_error({"harmonic", "poisson", path}, {path, "2 connected components", "--component N"});
  const std::string out = temp_path("two-spheres-u.vtu");
  const json doc = run_quiet_json({"harmonic", "poisson", path, "--component", "1", "-o", out, "--json", "--quiet"});
  expect_all_checks_passed(doc);
  EXPECT_NE(at(doc, "/solution").get<std::string>().find("u = r^2 z / 2 exactly"), std::string::npos)
      << "the component centred at the origin: " << at(doc, "/solution");
  EXPECT_LT(at(doc, "/runs/0/error/relative_l2").get<double>(), 1e-3) << at(doc, "/runs/0").dump();
  EXPECT_EQ(at(doc, "/input/component/index"), 1);
  EXPECT_EQ(at(doc, "/input/component/count"), 2);
  // The output keeps every row of the file: the moved sphere's rows are
  // NaN (no simplex of the complex uses them), the kept ones carry u.
  const VtuFile file = read_vtu(out);
  fs::remove(out);
  ASSERT_EQ(file.point_data.count("u"), 1u);
  const std::vector<double>& u = file.point_data.at("u");
  ASSERT_EQ(u.size(), 2 * rows);
  for (std::size_t v = 0; v < 2 * rows; ++v) EXPECT_EQ(std::isnan(u[v]), v < rows) << "row " << v;
}

TEST(CliHarmonicComponent, OneClosedComponentOfARealModelSolvesPoisson) {
  const std::string path = std::string(DEC_REAL_MESHES) + "/ogre.obj";
  if (!fs::exists(path)) GTEST_SKIP() << path << " is not here: not applicable";
  expect_one_line_error({"harmonic", "poisson", path}, {path, "39 of its 44", "--component N"});
  const json doc = run_quiet_json({"harmonic", "poisson", path, "--component", "3", "--json", "--quiet"});
  expect_all_checks_passed(doc);
  EXPECT_NE(at(doc, "/solution").get<std::string>().find("closed surface"), std::string::npos) << at(doc, "/solution");
  EXPECT_EQ(at(doc, "/input/component/count"), 44);
}

// --- 6. bad input ----------------------------------------------------------------

TEST(CliHarmonicPoisson, ClosedSphereSolvesTheMeanZeroProblemAtOrderTwo) {
  // No boundary: −∇²u = f − f̄ with mean(u) = 0. f = z on the sphere of
  // radius 1 centred at the origin has u = z/2 exactly (−Δ_S z = 2z).
  const std::string sphere = std::string(DEC_SOURCE_DIR) + "/meshes/sphere.obj";
  const json doc = run_quiet_json({"harmonic", "poisson", sphere, "--refine", "2", "--json"});
  EXPECT_EQ(at(doc, "/passed"), true) << at(doc, "/checks").dump(1);
  EXPECT_NE(at(doc, "/solution").get<std::string>().find("mean(u) = 0"), std::string::npos);
  const json runs = at(doc, "/runs");
  ASSERT_EQ(runs.size(), 3u);
  for (std::size_t i = 1; i < runs.size(); ++i) {
    EXPECT_GT(runs[i]["order"]["l2"].get<double>(), 1.8) << runs[i].dump();
    EXPECT_LT(runs[i]["error"]["relative_l2"].get<double>(), runs[i - 1]["error"]["relative_l2"].get<double>());
  }
  // Dirichlet data has nowhere to go on a closed surface; several closed
  // components have a kernel of several constants.
  expect_one_line_error({"harmonic", "poisson", sphere, "--boundary-data", "zero"}, {sphere, "closed"});
}

TEST(CliHarmonicErrors, SourceFilesAreCheckedAgainstTheMesh) {
  const std::string disk = std::string(DEC_SOURCE_DIR) + "/meshes/disk.off";  // 49 vertices
  const std::string three = write_temp("three.txt", "1 2 3\n");
  expect_one_line_error({"harmonic", "poisson", disk, "--source", three}, {three, "3 ", "49 "});
  const std::string word = write_temp("word.txt", "1 2 abc\n");
  expect_one_line_error({"harmonic", "poisson", disk, "--source", word}, {word, "'abc'"});
  expect_one_line_error({"harmonic", "poisson", disk, "--boundary-data", three}, {three, "49 "});
  expect_one_line_error({"harmonic", "poisson", disk, "--source", three, "--refine", "1"}, {"--refine"});
  expect_one_line_error({"harmonic", "poisson", disk, "--source", temp_path("no-such-file.txt")},
                        {temp_path("no-such-file.txt")});
}

TEST(CliHarmonicErrors, ASourceFileOfOnesIsTheSourceOne) {
  const std::string disk = std::string(DEC_SOURCE_DIR) + "/meshes/disk.off";
  std::string ones;
  for (int i = 0; i < 49; ++i) ones += "1\n";
  const std::string file = write_temp("ones.txt", ones);
  const json from_file = run_quiet_json({"harmonic", "poisson", disk, "--source", file, "--boundary-data", "zero", "--json",
                                   "--quiet"});
  const json one = run_quiet_json({"harmonic", "poisson", disk, "--source", "one", "--boundary-data", "zero", "--json",
                             "--quiet"});
  ASSERT_EQ(at(from_file, "/runs").size(), 1u);
  ASSERT_EQ(at(one, "/runs").size(), 1u);
  EXPECT_EQ(at(from_file, "/runs/0/status"), "ok");
  EXPECT_TRUE(at(from_file, "/runs/0/error/l2").is_null()) << "no exact solution for data from files";
  // -lap u = 1, u = 0 on the boundary: u > 0 inside, the same u either way.
  const std::string note = at(from_file, "/runs/0/note").get<std::string>();
  EXPECT_EQ(note, at(one, "/runs/0/note").get<std::string>());
  EXPECT_EQ(note.rfind("u in [0, ", 0), 0u) << note;
}

TEST(CliHarmonicErrors, UnknownSolverListsTheMethods) {
  expect_one_line_error({"harmonic", "poisson", "--n", "1", "--refine", "0", "--solver", "nosuch"},
                        {"nosuch", "cholmod", "umfpack", "cg", "cg-ic", "ldlt", "spqr", "all"});
  expect_one_line_error({"harmonic", "spectrum", "--n", "1", "--refine", "0", "--solver", "nosuch"},
                        {"nosuch", "cholmod"});
}

TEST(CliHarmonicErrors, MoreModesThanVerticesIsAnError) {
  const std::string ico = temp_path("ico1.obj");
  ASSERT_EQ(run({"generate", "icosphere", "--level", "1", "-o", ico}).status, 0);
  expect_one_line_error({"harmonic", "spectrum", ico, "--modes", "100"}, {"--modes 100", "42 vertices"});
  expect_one_line_error({"harmonic", "spectrum", "--n", "1", "--refine", "0", "--modes", "42"}, {"42 vertices"});
  // Beyond the option's range (1..400) it is a usage error (docs/cli-json.md:
  // status 2), in one line too.
  const std::vector<std::string> args{"harmonic", "spectrum", ico, "--modes", "1000"};
  const Result r = run(args);
  EXPECT_EQ(r.status, 2) << show(args, r);
  EXPECT_EQ(r.out, "") << show(args, r);
  EXPECT_EQ(r.err.rfind("dec: error: --modes", 0), 0u) << show(args, r);
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << show(args, r);
}

TEST(CliHarmonicErrors, TransformationsAreChecked) {
  expect_one_line_error({"harmonic", "poisson", "--n", "1", "--refine", "0", "--stretch", "1,2"},
                        {"--stretch", "(3)"});
  expect_one_line_error({"harmonic", "poisson", "--n", "1", "--refine", "0", "--stretch", "1,0,1"},
                        {"--stretch", "positive"});
  expect_one_line_error({"harmonic", "poisson", "--n", "1", "--refine", "0", "--scale", "-1"}, {"--scale"});
  expect_one_line_error({"harmonic", "laplace", "--n", "2", "--contrast", "0", "--coefficient", "layered"},
                        {"--contrast"});
}

// --- 7. spectrum of the icosphere ------------------------------------------------

TEST(CliHarmonicSpectrum, IcosphereEigenvaluesApproachLTimesLPlusOne) {
  const json doc = run_quiet_json({"harmonic", "spectrum", "--n", "1", "--refine", "2", "--json", "--quiet"});
  EXPECT_EQ(at(doc, "/problem"), "spectrum");
  expect_all_checks_passed(doc);
  ASSERT_TRUE(at(doc, "/sphere_radius").is_number());
  EXPECT_NEAR(doc["sphere_radius"].get<double>(), 1.0, 1e-9);
  int multiplicity_checks = 0;
  for (const json& c : doc["checks"])
    if (c.value("name", "").find("multiplicity") != std::string::npos) {
      ++multiplicity_checks;
      EXPECT_EQ(c.value("passed", false), true) << c.dump();
    }
  EXPECT_EQ(multiplicity_checks, 3) << "one per level";

  ASSERT_EQ(at(doc, "/runs").size(), 3u);
  const json& finest = doc["runs"][2];
  EXPECT_EQ(finest.value("status", ""), "ok") << finest.dump();
  EXPECT_EQ(at(finest, "/vertices"), 642) << "icosphere with 3 subdivisions";
  ASSERT_TRUE(at(finest, "/error/relative_max").is_number()) << finest.dump();
  EXPECT_LT(finest["error"]["relative_max"].get<double>(), 0.02);
  EXPECT_LT(finest["error"]["relative_max"].get<double>(), doc["runs"][0]["error"]["relative_max"].get<double>());

  ASSERT_TRUE(at(doc, "/spectra").is_array());
  ASSERT_EQ(doc["spectra"].size(), 3u);
  const json& last = doc["spectra"].back();
  EXPECT_EQ(at(last, "/level"), 2);
  EXPECT_EQ(at(last, "/verified"), true);
  const json& values = last["eigenvalues"];
  ASSERT_EQ(values.size(), 16u) << "--modes defaults to 16";
  EXPECT_LT(std::abs(values[0]["value"].get<double>()), 1e-8) << values[0].dump();
  for (int i = 1; i <= 3; ++i) EXPECT_NEAR(values[i]["value"].get<double>(), 2.0, 0.05 * 2.0) << values[i].dump();
  for (std::size_t i = 1; i < values.size(); ++i)
    EXPECT_LE(values[i - 1]["value"].get<double>(), values[i]["value"].get<double>() + 1e-12) << "ascending";
}

// --- 9. the harmonic section of dec demo; the subcommands' help ------------------

TEST(CliHarmonicDemo, DemoReportsPoissonAtOrderTwo) {
  const json doc = run_quiet_json({"demo", "--json"});
  ASSERT_TRUE(at(doc, "/harmonic").is_object()) << doc.dump(1);
  EXPECT_EQ(at(doc, "/harmonic/problem"), "poisson");
  ASSERT_TRUE(at(doc, "/harmonic/order_l2").is_number());
  EXPECT_GE(doc["harmonic"]["order_l2"].get<double>(), 1.8);
  ASSERT_TRUE(at(doc, "/harmonic_checks").is_array());
  ASSERT_FALSE(doc["harmonic_checks"].empty());
  for (const json& c : doc["harmonic_checks"]) EXPECT_EQ(c.value("passed", false), true) << c.dump();
  EXPECT_EQ(at(doc, "/passed"), true);
}

// A tiny demo box still gets a meaningful order: the harmonic section
// starts at 4 cubes per side.
TEST(CliHarmonicDemo, SmallDemoBoxStartsThePoissonSectionAtFourCubes) {
  const json doc = run_quiet_json({"demo", "--n", "2", "--json"});
  EXPECT_EQ(at(doc, "/passed"), true) << doc.dump(1);
  // The closing time covers the solver sections, which this build runs.
  EXPECT_EQ(at(doc, "/skipped"), json::array());
  const double parts = at(doc, "/seconds/verify").get<double>() + at(doc, "/seconds/harmonic").get<double>() +
                       at(doc, "/seconds/cavity").get<double>();
  EXPECT_GE(at(doc, "/seconds/total").get<double>(), parts);
  EXPECT_GT(at(doc, "/seconds/harmonic").get<double>(), 0);
  ASSERT_EQ(at(doc, "/harmonic/runs").size(), 2u);
  EXPECT_EQ(doc["harmonic"]["runs"][0]["n"], 4);
  EXPECT_EQ(doc["harmonic"]["runs"][1]["n"], 8);
}

TEST(CliHarmonicHodge, HarmonicMethodChoosesHowEachBasisIsFoundAndKeepsTheCounts) {
  const std::string mesh = std::string(DEC_SOURCE_DIR) + "/meshes/solid-torus.mesh";
  const json automatic = run_quiet_json({"harmonic", "hodge", mesh, "--json"});
  const json spectral = run_quiet_json({"harmonic", "hodge", mesh, "--json", "--harmonic-method", "spectral"});
  ASSERT_EQ(at(automatic, "/passed"), true) << automatic.dump(1);
  ASSERT_EQ(at(spectral, "/passed"), true) << spectral.dump(1);
  const json a = at(automatic, "/levels/0/harmonic_forms"), s = at(spectral, "/levels/0/harmonic_forms");
  ASSERT_EQ(a.size(), 4u);
  for (int k = 0; k <= 3; ++k)
    for (const char* bc : {"natural", "dirichlet"}) {
      SCOPED_TRACE(std::to_string(k) + " " + bc);
      EXPECT_EQ(a[k][bc]["method"], k == 2 ? "spectral" : "projection");
      EXPECT_EQ(s[k][bc]["method"], "spectral");
      EXPECT_EQ(a[k][bc]["count"], s[k][bc]["count"]);
      EXPECT_EQ(a[k][bc]["gap"].is_null(), k != 2);
      EXPECT_FALSE(s[k][bc]["gap"].is_null());
    }
  const double ea = at(automatic, "/levels/0/decomposition/reconstruction_error").get<double>(),
               es = at(spectral, "/levels/0/decomposition/reconstruction_error").get<double>();
  EXPECT_LE(ea, 1e-8);
  EXPECT_LE(es, 1e-8);
  // The exact part's residual history, then the coexact part's: at least one
  // entry per iteration, one start per CG solve, one per direct solve.
  for (const json& r : automatic["runs"]) {
    ASSERT_TRUE(at(r, "/residual_history").is_array()) << r.dump();
    EXPECT_FALSE(r["residual_history"].empty()) << r.dump();
    EXPECT_GT(r["residual_history"].size(), r["iterations"].get<std::size_t>()) << r.dump();
    EXPECT_LE(r["residual_history"].size(), r["iterations"].get<std::size_t>() + 6) << r.dump();
  }
  const Result bad = run({"harmonic", "hodge", mesh, "--harmonic-method", "lanczos"});
  EXPECT_NE(bad.status, 0);
  EXPECT_NE(bad.err.find("lanczos"), std::string::npos) << bad.err;
}

TEST(CliHarmonicProgress, JsonKeepsStderrSilentUnlessProgressIsAsked) {
  const std::string disk = std::string(DEC_SOURCE_DIR) + "/meshes/disk.off";
  const Result silent = run({"harmonic", "poisson", disk, "--json"});
  EXPECT_EQ(silent.status, 0) << silent.err;
  EXPECT_EQ(silent.err, "");
  const Result shown = run({"harmonic", "poisson", disk, "--json", "--progress"});
  EXPECT_EQ(shown.status, 0) << shown.err;
  EXPECT_NE(shown.err.find("[1/1] poisson: "), std::string::npos) << shown.err;
  EXPECT_TRUE(nlohmann::json::parse(shown.out).is_object());
  const Result text = run({"harmonic", "poisson", disk});
  EXPECT_NE(text.err.find("[1/1] poisson: "), std::string::npos) << text.err;
}

TEST(CliHarmonicOrders, LevelsBelowAThousandUnknownsFitNoOrderAndTheCheckSaysNotApplicable) {
  // disk.off (49 vertices) refined twice: every level has fewer than 1,000
  // unknowns, where the per-level orders are not yet asymptotic; no "pass"
  // may rest on them. Refined four times the finest levels qualify.
  const std::string disk = std::string(DEC_SOURCE_DIR) + "/meshes/disk.off";
  const auto order_check = [](const json& doc) {
    for (const json& c : at(doc, "/checks"))
      if (c.value("name", "").find("observed L2 order") != std::string::npos) return c;
    return json();
  };
  const json coarse = run_quiet_json({"harmonic", "poisson", disk, "--refine", "2", "--json"});
  const json c = order_check(coarse);
  ASSERT_TRUE(c.is_object()) << at(coarse, "/checks").dump(1);
  EXPECT_EQ(c.value("applicable", true), false) << c.dump();
  EXPECT_NE(c["detail"].get<std::string>().find("0 of 3 levels"), std::string::npos) << c.dump();
  EXPECT_TRUE(at(coarse, "/order_l2").begin()->is_null());
  const json fine = run_quiet_json({"harmonic", "poisson", disk, "--refine", "4", "--json"});
  const json f = order_check(fine);
  ASSERT_TRUE(f.is_object());
  EXPECT_EQ(f.value("applicable", true), true) << f.dump();
  EXPECT_NE(f["detail"].get<std::string>().find("h ratios"), std::string::npos) << f.dump();
}

TEST(CliHarmonicSpectrum, WithoutReferenceValuesThePlotShowsTheSpectrumAgainstWeylsLaw) {
  // torus.ply has no exact spectrum here: the work-precision diagram would
  // be an empty frame; instead λ_k against k with Weyl's 4πk/|M|.
  const std::string torus = std::string(DEC_SOURCE_DIR) + "/meshes/torus.ply";
  const std::string plot = temp_path("weyl_" + std::to_string(::getpid()) + ".svg");
  const json doc = run_quiet_json({"harmonic", "spectrum", torus, "--json", "--plot", plot});
  EXPECT_EQ(at(doc, "/passed"), true);
  std::ifstream in(plot);
  const std::string svg((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(svg.find("Weyl"), std::string::npos);  // "Weyl's law", XML-escaped
  EXPECT_NE(svg.find("against their index"), std::string::npos);
  EXPECT_EQ(svg.find("no data to plot"), std::string::npos);
  std::size_t polylines = 0;
  for (std::size_t at = 0; (at = svg.find("<polyline", at)) != std::string::npos; ++at) ++polylines;
  EXPECT_EQ(polylines, 2u);
  std::filesystem::remove(plot);
}

TEST(CliHarmonicSpectrum, RenderDrawsTheFirstModeAboveTheConstantsOnTheSurface) {
  const std::string torus = std::string(DEC_SOURCE_DIR) + "/meshes/torus.ply";  // 576 triangles
  const std::string picture = temp_path("mode_" + std::to_string(::getpid()) + ".svg");
  const json doc = run_quiet_json({"harmonic", "spectrum", torus, "--json", "--render", picture});
  EXPECT_EQ(at(doc, "/passed"), true);
  std::ifstream in(picture);
  const std::string svg((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::size_t polygons = 0;
  for (std::size_t at = 0; (at = svg.find("<polygon", at)) != std::string::npos; ++at) ++polygons;
  EXPECT_EQ(polygons, 576u);
  EXPECT_NE(svg.find("mode 1, lambda = "), std::string::npos);
  std::filesystem::remove(picture);
  const std::string cube = std::string(DEC_SOURCE_DIR) + "/meshes/cube.mesh";
  const Result volume = run({"harmonic", "spectrum", cube, "--render", picture});
  EXPECT_NE(volume.status, 0);
  EXPECT_NE(volume.err.find("triangle surfaces"), std::string::npos) << volume.err;
}

TEST(CliHarmonicHodge, TheUsersFieldOrFormIsDecomposed) {
  // On the solid torus (b1 = 1): the gradient of x² is exact, so its
  // decomposition has no coexact or harmonic part; the circulating field
  // (−y, x, 0) has a harmonic part. The same 1-form given as values per
  // edge (--form, in simplices1.txt order) decomposes as the field does.
  const std::string mesh = std::string(DEC_SOURCE_DIR) + "/meshes/solid-torus.mesh";
  const json info = run_json({"info", mesh, "--json", "--topology-only"});
  const long long V = at(info, "/complex/simplex_counts/0").get<long long>();
  const std::string dir = temp_path("hodge_user_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  // Positions and edges, as dec export writes them (no unused rows here).
  ASSERT_EQ(run({"export", mesh, "--ops", "d0", "--with", "positions", "-o", dir}).status, 0);
  std::ifstream positions(dir + "/positions.txt");
  std::vector<std::array<double, 3>> x;
  for (std::array<double, 3> p; positions >> p[0] >> p[1] >> p[2];) x.push_back(p);
  ASSERT_EQ(static_cast<long long>(x.size()), V);
  std::ofstream gradient(dir + "/gradient.txt"), circulation(dir + "/circulation.txt");
  for (const auto& p : x) {
    gradient << 2 * p[0] << " 0 0\n";
    circulation << -p[1] << ' ' << p[0] << " 0\n";
  }
  gradient.close();
  circulation.close();
  const auto shares = [](const json& doc) { return at(doc, "/levels/0/decomposition/energy_share"); };
  const json exact = run_quiet_json({"harmonic", "hodge", mesh, "--json", "--field", dir + "/gradient.txt"});
  EXPECT_EQ(at(exact, "/passed"), true);
  EXPECT_GT(shares(exact)["exact"].get<double>(), 1 - 1e-10);
  EXPECT_LT(shares(exact)["harmonic"].get<double>(), 1e-10);
  const json circulating = run_quiet_json({"harmonic", "hodge", mesh, "--json", "--field", dir + "/circulation.txt"});
  EXPECT_EQ(at(circulating, "/passed"), true);
  EXPECT_GT(shares(circulating)["harmonic"].get<double>(), 0.1);
  // The same form per edge: ω(e) = the mean of the ends' vectors · (x_b − x_a).
  std::ifstream edge_list(dir + "/simplices1.txt");
  std::ofstream form(dir + "/form.txt");
  for (int a, b; edge_list >> a >> b;) {
    const double mx = 0.5 * (-x[a][1] - x[b][1]), my = 0.5 * (x[a][0] + x[b][0]);
    form << std::setprecision(17) << mx * (x[b][0] - x[a][0]) + my * (x[b][1] - x[a][1]) << "\n";
  }
  form.close();
  const json given = run_quiet_json({"harmonic", "hodge", mesh, "--json", "--form", dir + "/form.txt"});
  EXPECT_NEAR(shares(given)["harmonic"].get<double>(), shares(circulating)["harmonic"].get<double>(), 1e-9);
  const Result wrong = run({"harmonic", "hodge", mesh, "--form", dir + "/gradient.txt"});
  EXPECT_NE(wrong.status, 0);
  EXPECT_NE(wrong.err.find("simplices1.txt"), std::string::npos) << wrong.err;
  std::filesystem::remove_all(dir);
}

TEST(CliHarmonicSpectrum, DirichletSpectrumHasNoKernelOnABoundedDiskAndDominatesTheNeumannOne) {
  const std::string disk = std::string(DEC_SOURCE_DIR) + "/meshes/disk.off";
  const json neumann = run_quiet_json({"harmonic", "spectrum", disk, "--refine", "2", "--json"});
  const json dirichlet = run_quiet_json({"harmonic", "spectrum", disk, "--refine", "2", "--json", "--boundary", "dirichlet"});
  ASSERT_EQ(at(neumann, "/passed"), true);
  ASSERT_EQ(at(dirichlet, "/passed"), true) << at(dirichlet, "/checks").dump(1);
  EXPECT_EQ(at(dirichlet, "/boundary"), "dirichlet");
  const json n = at(neumann, "/spectra"), d = at(dirichlet, "/spectra");
  ASSERT_EQ(n.size(), 3u);
  ASSERT_EQ(d.size(), 3u);
  for (std::size_t level = 0; level < 3; ++level) {
    EXPECT_EQ(n[level]["betti0"], 1);
    EXPECT_EQ(d[level]["betti0"], 0);  // u = 0 on the boundary: no constant
    const double first = d[level]["eigenvalues"][0]["value"].get<double>();
    EXPECT_GT(first, 0);
    // Friedlander: λ_{k+1} (Neumann) <= λ_k (Dirichlet) on a planar domain.
    for (int k = 0; k + 1 < 8; ++k)
      EXPECT_LE(n[level]["eigenvalues"][k + 1]["value"].get<double>(), d[level]["eigenvalues"][k]["value"].get<double>())
          << level << " " << k;
  }
  // Converging: the first eigenvalue moves less at each refinement.
  const auto lambda1 = [&](std::size_t level) { return d[level]["eigenvalues"][0]["value"].get<double>(); };
  EXPECT_LT(std::abs(lambda1(2) - lambda1(1)), std::abs(lambda1(1) - lambda1(0)));
  // A closed surface has no boundary: the two spectra agree.
  const std::string sphere = std::string(DEC_SOURCE_DIR) + "/meshes/sphere.obj";
  const json a = run_quiet_json({"harmonic", "spectrum", sphere, "--json"});
  const json b = run_quiet_json({"harmonic", "spectrum", sphere, "--json", "--boundary", "dirichlet"});
  EXPECT_EQ(at(b, "/spectra/0/betti0"), 1);
  EXPECT_EQ(at(a, "/spectra/0/eigenvalues"), at(b, "/spectra/0/eigenvalues"));
}

TEST(CliHarmonicHelp, EverySubcommandHasHelpWithItsOptions) {
  const std::vector<std::pair<std::string, std::vector<std::string>>> expected{
      {"poisson", {"--refine", "--solver", "--star", "--csv", "--plot", "--residual-plot", "--json", "--source",
                   "--boundary-data", "--coefficient"}},
      {"laplace", {"--refine", "--solver", "--dirichlet", "--coefficient", "--contrast"}},
      {"spectrum", {"--refine", "--solver", "--modes", "--boundary", "--render"}},
      {"hodge", {"--degree", "--harmonic-method", "--star"}},
  };
  for (const auto& [name, options] : expected) {
    const std::vector<std::string> args{"harmonic", name, "--help"};
    const Result r = run(args);
    EXPECT_EQ(r.status, 0) << show(args, r);
    EXPECT_NE(r.out.find("harmonic " + name), std::string::npos) << show(args, r);
    for (const std::string& o : options) EXPECT_NE(r.out.find(o), std::string::npos) << o << "\n" << r.out;
  }
  const Result none = run({"harmonic"});
  EXPECT_NE(none.status, 0) << "a problem is required";
}

}  // namespace
