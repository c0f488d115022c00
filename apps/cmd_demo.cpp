// `dec demo`: build a tetrahedralised cube (no input file) and verify the
// exact identities of the combinatorial calculus on it. Later issues add
// their checks here.

#include "commands.hpp"

#include <dec/cochain.hpp>
#include <dec/generators.hpp>

#include <Eigen/LU>

#include <chrono>
#include <iostream>
#include <random>
#include <sstream>

namespace dec::cli {
namespace {

struct Check {
  std::string name;
  bool passed;
  std::string detail;
};

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

Eigen::VectorXd random_integers(Index size, std::mt19937& rng) {
  std::uniform_int_distribution<int> u(-1000, 1000);
  Eigen::VectorXd v(size);
  for (Index i = 0; i < size; ++i) v[i] = u(rng);
  return v;
}

std::vector<Check> verify(const SimplicialComplex& K) {
  std::vector<Check> checks;
  const int n = K.dimension();
  std::mt19937 rng(42);

  for (int k = 0; k + 2 <= n; ++k) {
    // d_{k+1} d_k α on random integer α: every entry must be exactly 0.
    const Eigen::VectorXd a = random_integers(K.num_simplices(k), rng);
    const Eigen::VectorXd dda = K.coboundary(k + 1) * (K.coboundary(k) * a);
    const double worst = dda.cwiseAbs().maxCoeff();
    std::ostringstream detail;
    detail << "max |d d a| = " << worst << " on random integer a";
    checks.push_back({"d" + std::to_string(k + 1) + " d" + std::to_string(k) + " = 0", worst == 0.0, detail.str()});
  }
  for (int k = 0; k < n; ++k) {
    const Cochain alpha(K, k, random_integers(K.num_simplices(k), rng));
    const Chain c(K, k + 1, random_integers(K.num_simplices(k + 1), rng));
    const double lhs = pairing(exterior_derivative(K, alpha), c), rhs = pairing(alpha, boundary(K, c));
    checks.push_back({"Stokes <d a, c> = <a, del c> in degree " + std::to_string(k), lhs == rhs,
                      std::to_string(static_cast<long long>(lhs)) + " = " + std::to_string(static_cast<long long>(rhs))});
  }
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
  return checks;
}

}  // namespace

Run add_demo(CLI::App& app) {
  auto* cmd = app.add_subcommand("demo", "Verify the calculus on a built-in tetrahedralised cube (no input file)");
  struct Options {
    int n = 8;
    std::string split = "ex42";
    bool json = false;
  };
  auto o = std::make_shared<Options>();
  cmd->add_option("--n", o->n, "Cubes per side")->check(CLI::Range(1, 200));
  cmd->add_option("--split", o->split, "ex42 or kuhn")->check(CLI::IsMember({"ex42", "kuhn"}));
  cmd->add_flag("--json", o->json, "Print one JSON document (docs/cli-json.md)");
  return [=] {
    const auto start = std::chrono::steady_clock::now();
    const Mesh mesh = box(o->n, parse_cube_split(o->split));
    const SimplicialComplex K = mesh.complex();
    for (int k = 1; k <= K.dimension(); ++k) K.boundary(k);
    const double build = seconds_since(start);
    const auto checked = std::chrono::steady_clock::now();
    const std::vector<Check> checks = verify(K);
    const double verify_time = seconds_since(checked);
    bool all = true;
    for (const Check& c : checks) all = all && c.passed;
    if (o->json) {
      nlohmann::json list = nlohmann::json::array();
      for (const Check& c : checks) list.push_back({{"name", c.name}, {"passed", c.passed}, {"detail", c.detail}});
      print_json({{"schema", schema}, {"command", "demo"}, {"mesh", mesh.source}, {"complex", describe_complex(K)},
                  {"checks", list}, {"passed", all},
                  {"seconds", {{"build", build}, {"verify", verify_time}}}});
    } else {
      std::cout << "dec demo: " << mesh.source << ", " << K.num_vertices() << " vertices, "
                << K.num_top_simplices() << " tetrahedra (built with all boundary operators in " << build << " s)\n";
      for (const Check& c : checks) std::cout << (c.passed ? "  ok    " : "  FAIL  ") << c.name << "  (" << c.detail << ")\n";
      std::cout << (all ? "all checks passed" : "SOME CHECKS FAILED") << " in " << verify_time << " s\n";
    }
    return all ? 0 : 1;
  };
}

}  // namespace dec::cli
