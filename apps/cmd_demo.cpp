// `dec demo`: build a tetrahedralised cube (no input file) and verify the
// exact identities of the combinatorial calculus and of the homotopy
// operator on it (what `dec verify` checks, plus what only holds on the box).

#include "commands.hpp"
#include "resources.hpp"

#include <dec/cochain.hpp>
#include <dec/generators.hpp>
#include <dec/geometry.hpp>
#include <dec/version.hpp>
#if DEC_WITH_SUITESPARSE
#include "harmonic.hpp"
#include "maxwell.hpp"
#endif

#include <Eigen/LU>

#include <algorithm>
#include <chrono>
#include <iostream>
#include <cmath>
#include <random>
#include <sstream>

namespace dec::cli {
namespace {

// The checks that only hold on the built-in box.
std::vector<Check> verify_box(const SimplicialComplex& K) {
  std::vector<Check> checks;
  const int n = K.dimension();
  const long long chi = K.euler_characteristic();
  checks.push_back({"Euler characteristic of the ball is 1", chi == 1, "chi = " + std::to_string(chi)});

  const OrientationReport& o = K.orientation();
  int positive = 0;
  const IndexMatrixView tets = K.simplices(n);
  for (Index t = 0; t < tets.rows(); ++t) {
    Eigen::Matrix3d e;
    for (int i = 0; i < 3; ++i) e.row(i) = K.positions().row(tets(t, i + 1)) - K.positions().row(tets(t, 0));
    positive += o.sign[t] * e.determinant() > 0;
  }
  checks.push_back({"consistent orientation is the geometric one", o.orientable && positive == tets.rows(),
                    o.message + "; " + std::to_string(positive) + " of " + std::to_string(tets.rows()) +
                        " positively oriented"});

  // A tiling: a triangle lies in one tetrahedron iff it is on the box's surface.
  const IndexMatrixView tri = K.simplices(2);
  const Eigen::VectorXi& cofaces = K.coface_count(2);
  Index wrong = 0;
  for (Index f = 0; f < tri.rows(); ++f) {
    bool surface = false;
    for (int a = 0; a < 3; ++a)
      for (double side : {0.0, 1.0}) {
        bool all = true;
        for (int i = 0; i < 3; ++i) all = all && K.positions()(tri(f, i), a) == side;
        surface = surface || all;
      }
    wrong += cofaces[f] != (surface ? 1 : 2);
  }
  checks.push_back({"every interior triangle in two tetrahedra, every surface one in one", wrong == 0,
                    std::to_string(wrong) + " triangles wrong of " + std::to_string(tri.rows())});

  const auto S = K.boundary_complex();
  const bool sphere = S && S->euler_characteristic() == 2 && S->orientation().orientable &&
                      !S->boundary_complex() && S->vertex_components().count == 1;
  checks.push_back({"boundary is a closed, connected, orientable surface with chi = 2", sphere,
                    S ? "chi = " + std::to_string(S->euler_characteristic()) : "no boundary"});

  // Geometry: support volumes tile the unit box in every degree, and the
  // circumcentric Laplacian of |x|² is −2n at interior vertices.
  const Geometry G(K);
  double worst_sum = 0;
  for (int k = 0; k <= n; ++k) worst_sum = std::max(worst_sum, std::abs(G.support_volume(k).sum() - 1.0));
  std::ostringstream tiles;
  tiles << "max |sum |V_s| - 1| = " << worst_sum << " over degrees";
  checks.push_back({"support volumes sum to the volume of the box in every degree", worst_sum < 1e-12, tiles.str()});
  Eigen::VectorXd r2(K.num_vertices());
  for (Index v = 0; v < r2.size(); ++v) r2[v] = K.positions().row(v).squaredNorm();
  const Eigen::VectorXd lap = G.laplacian(0) * r2;
  double worst_lap = 0;
  for (Index v = 0; v < r2.size(); ++v)
    if (!K.on_boundary(0)[v]) worst_lap = std::max(worst_lap, std::abs(lap[v] + 2.0 * n));
  std::ostringstream laplace;
  laplace << "max error " << worst_lap << " at interior vertices; star1 has " << G.star_report(1).zero << " of "
          << K.num_simplices(1) << " entries zero (cube diagonals)";
  checks.push_back({"Laplacian of |x|^2 is -2n inside", worst_lap < 1e-10, laplace.str()});
  return checks;
}

}  // namespace

Run add_demo(CLI::App& app) {
  auto* cmd = app.add_subcommand("demo", "Verify the calculus on a built-in tetrahedralised cube (no input file)");
  struct Options {
    int n = 8;
    std::string split = "ex42";
    bool json = false, force = false;
  };
  auto o = std::make_shared<Options>();
  cmd->add_option("--n", o->n, "Cubes per side")->check(CLI::Range(1, 200));
  cmd->add_option("--split", o->split, "ex42 or kuhn")->check(CLI::IsMember({"ex42", "kuhn"}));
  cmd->add_flag("--json", o->json, "Print one JSON document (docs/cli-json.md)");
  cmd->add_flag("--force", o->force, "Run even when the memory estimate exceeds what the machine has available "
                                     "(docs/harmonic.md, \"Resource limits\")");
  return [=] {
    // The memory estimate before the box is built (resources.hpp): the
    // calculus on box(n), then (solver component) Poisson on box(2n) and
    // the cavity on box(n), one after the other.
    {
      const resources::Size mesh{6 * std::pow(o->n, 3.0), 3};
      resources::Size largest = mesh;
      double bytes = resources::estimate_bytes(mesh, resources::Work::complex);
#if DEC_WITH_SUITESPARSE
      largest = resources::refined(mesh, 1);
      bytes = std::max(bytes + resources::estimate_bytes(largest, resources::Work::solve),
                       resources::estimate_bytes(mesh, resources::Work::eigensolve));
#endif
      resources::check_memory("--n " + std::to_string(o->n), bytes, largest, o->force);
    }
    const auto start = std::chrono::steady_clock::now();
    const Mesh mesh = box(o->n, parse_cube_split(o->split));
    const SimplicialComplex K = mesh.complex();
    for (int k = 1; k <= K.dimension(); ++k) K.boundary(k);
    const double build = seconds_since(start);
    const auto checked = std::chrono::steady_clock::now();
    std::vector<Check> checks = verify_calculus(K, 42);
    for (Check& c : verify_box(K)) checks.push_back(std::move(c));
    const nlohmann::json homotopy = verify_homotopy(K, MatchingOptions{}, 42, checks).json;
    const double verify_time = seconds_since(checked);
    // The harmonic section (solver component): Poisson on this box and
    // its refinement, error and time.
    nlohmann::json harmonic_json;
    std::vector<Check> harmonic_checks;
    const auto solvers_start = std::chrono::steady_clock::now();
#if DEC_WITH_SUITESPARSE
    harmonic_checks.push_back(harmonic::demo_poisson(o->n, parse_cube_split(o->split), harmonic_json));
#endif
    const double harmonic_time = seconds_since(solvers_start);
    // The cavity section: the first resonances of this box.
    nlohmann::json cavity_json;
    std::vector<Check> cavity_checks;
    const auto cavity_start = std::chrono::steady_clock::now();
#if DEC_WITH_SUITESPARSE
    cavity_checks = maxwell::demo_cavity(o->n, parse_cube_split(o->split), cavity_json);
#endif
    const double cavity_time = seconds_since(cavity_start), total_time = seconds_since(start);
    // Sections a build without the solver component cannot run are named,
    // not silently absent.
    std::vector<std::string> skipped;
#if !DEC_WITH_SUITESPARSE
    skipped = {"harmonic", "cavity"};
    const std::string skip_reason = "dec was built without the solver component (DEC_WITH_SUITESPARSE=OFF; "
                                    "./scripts/dev demo installs libsuitesparse-dev and builds it)";
#else
    const std::string skip_reason;
#endif
    bool all = true;
    for (const Check& c : checks) all = all && c.passed;
    for (const Check& c : harmonic_checks) all = all && c.passed;
    for (const Check& c : cavity_checks) all = all && c.passed;
    if (o->json) {
      print_json({{"schema", schema}, {"command", "demo"}, {"mesh", mesh.source}, {"complex", describe_complex(K)},
                  {"homotopy", homotopy}, {"checks", to_json(checks)}, {"harmonic", harmonic_json},
                  {"harmonic_checks", to_json(harmonic_checks)}, {"cavity", cavity_json},
                  {"cavity_checks", to_json(cavity_checks)}, {"passed", all},
                  {"skipped", skipped},
                  {"seconds", {{"build", build}, {"verify", verify_time}, {"harmonic", harmonic_time},
                               {"cavity", cavity_time}, {"total", total_time}}}});
    } else {
      std::cout << "dec demo: " << mesh.source << ", " << K.num_vertices() << " vertices, "
                << K.num_top_simplices() << " tetrahedra (built with all boundary operators in " << build << " s)\n";
      print_checks(checks);
      if (!harmonic_checks.empty()) {
        std::cout << "harmonic (dec harmonic poisson):\n";
        print_checks(harmonic_checks);
      }
      if (!cavity_checks.empty()) {
        std::cout << "cavity (dec maxwell cavity):\n";
        print_checks(cavity_checks);
      }
      for (const std::string& section : skipped) std::cout << section << " section skipped: " << skip_reason << "\n";
      std::cout << (all ? "all checks passed" : "SOME CHECKS FAILED") << " in " << total_time << " s (calculus "
                << verify_time << " s";
      if (skipped.empty()) std::cout << ", harmonic " << harmonic_time << " s, cavity " << cavity_time << " s";
      std::cout << ")\n";
    }
    std::vector<Check> every = checks;
    every.insert(every.end(), harmonic_checks.begin(), harmonic_checks.end());
    every.insert(every.end(), cavity_checks.begin(), cavity_checks.end());
    return exit_status(mesh.source, every);
  };
}

}  // namespace dec::cli
