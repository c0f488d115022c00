// `dec verify MESH`: the exact identities (d∘d = 0, Stokes, p∂ + ∂p = I)
// in integer arithmetic, and the floating-point residuals of the cocone
// (Hd + dH = I, dHα = α), with the critical cells, Betti numbers, integral
// homology (torsion), what is proven about contractibility, and timings.
// A non-contractible mesh is a finding, not a failure.

#include "commands.hpp"
#include "mesh_input.hpp"

#include <dec/cochain.hpp>
#include <dec/error.hpp>
#include <dec/io/mesh_io.hpp>

#include <iostream>
#include <limits>
#include <random>
#include <sstream>

namespace dec::cli {

using LongVector = Eigen::Matrix<long long, Eigen::Dynamic, 1>;

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

namespace {

template <class V>
V random_integers(Index size, std::mt19937& rng, int bound) {
  std::uniform_int_distribution<int> u(-bound, bound);
  V v(size);
  for (Index i = 0; i < size; ++i) v[i] = u(rng);
  return v;
}

Eigen::VectorXd random_reals(Index size, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1, 1);
  Eigen::VectorXd v(size);
  for (Index i = 0; i < size; ++i) v[i] = u(rng);
  return v;
}

// ∂ (or d = ∂ᵀ) applied in integers.
LongVector apply(const SparseMatrix& B, const LongVector& x, bool transpose) {
  LongVector y = LongVector::Zero(transpose ? B.cols() : B.rows());
  for (Index c = 0; c < B.cols(); ++c)
    for (Index i = B.outerIndexPtr()[c]; i < B.outerIndexPtr()[c + 1]; ++i) {
      const long long v = static_cast<long long>(B.valuePtr()[i]);
      if (transpose) y[c] += v * x[B.innerIndexPtr()[i]]; else y[B.innerIndexPtr()[i]] += v * x[c];
    }
  return y;
}

std::string figure(double x) {
  std::ostringstream s;
  s.precision(3);
  s << x;
  return s.str();
}

double relative(const Eigen::VectorXd& residual, const Eigen::VectorXd& scale) {
  return residual.cwiseAbs().maxCoeff() / std::max(scale.cwiseAbs().maxCoeff(), std::numeric_limits<double>::min());
}

// "H0 = Z, H1 = Z + Z/2, H2 = 0" (ASCII, as the other text lines).
std::string describe_homology(const IntegralHomology& h) {
  std::ostringstream s;
  for (std::size_t k = 0; k < h.betti.size(); ++k) {
    s << (k ? ", " : "") << "H" << k << " = ";
    std::vector<std::string> parts;
    if (h.betti[k] == 1) parts.push_back("Z");
    if (h.betti[k] > 1) parts.push_back("Z^" + std::to_string(h.betti[k]));
    for (long long t : h.torsion[k]) parts.push_back("Z/" + std::to_string(t));
    if (parts.empty()) parts.push_back("0");
    for (std::size_t i = 0; i < parts.size(); ++i) s << (i ? " + " : "") << parts[i];
  }
  return s.str();
}

// What the homology and the matching say, in words: acyclicity over R and
// over Z are separate facts, and "contractible" is said only when proven.
std::string describe_contractibility(const IntegralHomology& h, Contractibility c) {
  const std::string acyclic = h.acyclic_over_integers() ? "acyclic over R and Z"
                              : h.acyclic_over_reals()  ? "acyclic over R, not over Z"
                                                        : "not acyclic";
  switch (c) {
    case Contractibility::collapsible: return acyclic + "; contractible: the matching is a collapse";
    case Contractibility::not_contractible: return acyclic + ": NOT contractible";
    case Contractibility::not_established:
      return acyclic + "; contractibility not established: no collapse found";
  }
  return acyclic;
}

std::string list(const std::vector<int>& values) {
  std::ostringstream s;
  for (std::size_t i = 0; i < values.size(); ++i) s << (i ? "," : "[") << values[i];
  s << (values.empty() ? "[]" : "]");
  return s.str();
}

}  // namespace

std::vector<Check> verify_calculus(const SimplicialComplex& K, unsigned seed) {
  std::vector<Check> checks;
  const int n = K.dimension();
  std::mt19937 rng(seed);
  for (int k = 0; k + 2 <= n; ++k) {
    // d_{k+1} d_k a on random integer a: every entry exactly 0.
    const LongVector a = random_integers<LongVector>(K.num_simplices(k), rng, 1000);
    const LongVector dda = apply(K.boundary(k + 2), apply(K.boundary(k + 1), a, true), true);
    const long long worst = dda.cwiseAbs().maxCoeff();
    checks.push_back({"d" + std::to_string(k + 1) + " d" + std::to_string(k) + " = 0", worst == 0,
                      "max |d d a| = " + std::to_string(worst) + " on random integer a"});
  }
  for (int k = 0; k < n; ++k) {
    const Cochain alpha(K, k, random_integers<Eigen::VectorXd>(K.num_simplices(k), rng, 1000));
    const Chain c(K, k + 1, random_integers<Eigen::VectorXd>(K.num_simplices(k + 1), rng, 1000));
    const double lhs = pairing(exterior_derivative(K, alpha), c), rhs = pairing(alpha, boundary(K, c));
    checks.push_back({"Stokes <d a, c> = <a, del c> in degree " + std::to_string(k), lhs == rhs,
                      std::to_string(static_cast<long long>(lhs)) + " = " + std::to_string(static_cast<long long>(rhs))});
  }
  return checks;
}

HomotopyReport verify_homotopy(const SimplicialComplex& K, const MatchingOptions& options, unsigned seed,
                               std::vector<Check>& checks) {
  const int n = K.dimension();
  std::mt19937 rng(seed);
  auto start = std::chrono::steady_clock::now();
  const HomotopyOperator H(K, options);
  const double matching_s = seconds_since(start);
  nlohmann::json j;
  std::vector<int> critical;
  for (const auto& c : H.critical()) critical.push_back(static_cast<int>(c.size()));
  std::vector<int> longest;
  for (int k = 0; k < n; ++k) longest.push_back(H.longest_path(k));
  const IntegralHomology& homology = H.integral_homology();
  const Contractibility contractibility = H.contractibility();
  j["root"] = H.root();
  j["perfect_matching"] = H.perfect();
  // True only when proven (a collapse); "contractibility" says why not.
  j["contractible"] = contractibility == Contractibility::collapsible;
  j["collapsible"] = contractibility == Contractibility::collapsible;
  j["contractibility"] = to_string(contractibility);
  j["acyclic_real"] = homology.acyclic_over_reals();
  j["acyclic_integral"] = homology.acyclic_over_integers();
  j["torsion"] = homology.torsion;
  j["attempts"] = H.attempts();
  j["critical"] = critical;
  j["betti"] = H.betti_numbers();
  j["longest_path"] = longest;
  std::ostringstream summary;
  summary << "critical cells per degree " << list(critical) << ", Betti numbers " << list(H.betti_numbers())
          << ", integral homology " << describe_homology(homology) << " ("
          << describe_contractibility(homology, contractibility) << "), root " << H.root()
          << ", longest gradient path " << list(longest);

  // Exact: p∂ + ∂p = I (degree 0: I minus the augmentation onto the root)
  // on random integer chains, matrix-free. With extra critical cells the
  // identity is I − π instead; then π = π² and dπ = πd are checked.
  if (H.perfect()) {
    for (int k = 0; k <= n; ++k) {
      const LongVector c = random_integers<LongVector>(K.num_simplices(k), rng, 9);
      LongVector lhs = LongVector::Zero(c.size());
      if (k < n) lhs += apply(K.boundary(k + 1), H.cone_exact(k, c), false);
      if (k > 0) lhs += H.cone_exact(k - 1, apply(K.boundary(k), c, false));
      LongVector expected = c;
      if (k == 0) expected[H.root()] -= c.sum();
      const long long defect = (lhs - expected).cwiseAbs().maxCoeff();
      checks.push_back({"p del + del p = I in degree " + std::to_string(k), defect == 0,
                        "max defect " + std::to_string(defect) + " on random integer chains"});
    }
  } else {
    for (int k = 0; k <= n; ++k) {
      const Eigen::VectorXd a = random_integers<Eigen::VectorXd>(K.num_simplices(k), rng, 9);
      const Eigen::VectorXd pa = H.projection(k, a);
      double defect = (H.projection(k, pa) - pa).cwiseAbs().maxCoeff();
      if (k < n) defect = std::max(defect, (K.coboundary(k) * pa - H.projection(k + 1, K.coboundary(k) * a)).cwiseAbs().maxCoeff());
      checks.push_back({"pi = I - dH - Hd is a chain projection in degree " + std::to_string(k), defect == 0.0,
                        "max |pi pi a - pi a|, |d pi a - pi d a| = " + figure(defect) + " on random integer a"});
    }
  }

  // Floating point: residuals against a tolerance of 100 (L + 1) ε, L the
  // longest gradient path behind the sweep (docs/homotopy.md).
  nlohmann::json homotopy = nlohmann::json::array(), plain = nlohmann::json::array(),
                 exact = nlohmann::json::array(), gain = nlohmann::json::array(), cocone_s = nlohmann::json::array();
  constexpr double eps = std::numeric_limits<double>::epsilon();
  for (int k = 1; k <= n; ++k) {
    const double tolerance = 100.0 * (longest[k - 1] + 1) * eps;
    const Eigen::VectorXd a = random_reals(K.num_simplices(k - 1), rng);
    if (H.perfect()) {
      Eigen::VectorXd r = H.cocone(k - 1, K.coboundary(k - 1) * a) - a;
      if (k - 1 > 0) r += K.coboundary(k - 2) * H.cocone(k - 2, a);
      if (k - 1 == 0) r.array() += a[H.root()];
      const double res = relative(r, a);
      homotopy.push_back(res);
      checks.push_back({"Hd + dH = I on random " + std::to_string(k - 1) + "-cochains", res <= tolerance,
                        "relative residual " + figure(res) + " (tolerance " + figure(tolerance) + ")"});
    } else {
      homotopy.push_back(nullptr);
    }
    // Closed α = dγ: plain dHα − α and the corrected primitive.
    const Cochain alpha(K, k, K.coboundary(k - 1) * a);
    start = std::chrono::steady_clock::now();
    const Eigen::VectorXd h = H.cocone(k - 1, alpha.values());
    cocone_s.push_back(seconds_since(start));
    const double plain_res = relative(K.coboundary(k - 1) * h - alpha.values(), alpha.values());
    const Primitive p = H.primitive(alpha);
    plain.push_back(plain_res);
    exact.push_back(p.residual);
    gain.push_back(relative(h, alpha.values()));
    checks.push_back({"d beta = alpha for closed " + std::to_string(k) + "-cochains alpha = d gamma",
                      p.exact && p.residual <= tolerance,
                      "relative residual " + figure(p.residual) + (H.perfect() ? "" : " (with the Morse correction; plain dH alpha: " + figure(plain_res) + ")") +
                          ", tolerance " + figure(tolerance)});
  }
  j["residuals"] = {{"homotopy", homotopy}, {"exactness_plain", plain}, {"exactness", exact}, {"cocone_gain", gain}};
  j["seconds"] = {{"matching", matching_s}, {"cocone", cocone_s}};
  return {j, summary.str(), matching_s};
}

Run add_verify(CLI::App& app) {
  auto* cmd = app.add_subcommand("verify", "Check d d = 0, Stokes, p del + del p = I and Hd + dH = I on a mesh");
  struct Options {
    MeshInput input;
    std::string root;  // parsed here: CLI11 2.1 wraps an integer too large for the type
    unsigned seed = 1;
    int retries = 3;
    bool json = false;
  };
  auto o = std::make_shared<Options>();
  add_mesh_input(cmd, o->input);
  cmd->add_option("--root", o->root, "Root vertex of the cone (0-based; default: a centre of the mesh)");
  cmd->add_option("--seed", o->seed, "Seed of the random test data");
  cmd->add_option("--retries", o->retries, "Further matchings to try when one leaves extra critical cells")
      ->check(CLI::Range(0, 100));
  cmd->add_flag("--json", o->json, "Print one JSON document (docs/cli-json.md)");
  return [=] {
    auto start = std::chrono::steady_clock::now();
    const Mesh mesh = load_mesh(o->input);
    const SimplicialComplex K = mesh.complex();
    for (int k = 1; k <= K.dimension(); ++k) K.boundary(k);
    const double build_s = seconds_since(start);
    start = std::chrono::steady_clock::now();
    MatchingOptions m;
    if (!o->root.empty()) {
      long long root = -1;
      std::size_t used = 0;
      try {
        root = std::stoll(o->root, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used != o->root.size() || root < 0 || root >= K.num_vertices())
        throw InputError("--root " + o->root + ": " + o->input.path + " has " + std::to_string(K.num_vertices()) +
                         " vertices, so the root is a vertex number 0.." + std::to_string(K.num_vertices() - 1));
      m.root = static_cast<Index>(root);
    }
    m.retries = o->retries;
    std::vector<Check> checks = verify_calculus(K, o->seed);
    const HomotopyReport homotopy = verify_homotopy(K, m, o->seed, checks);
    const double verify_s = seconds_since(start);
    bool all = true;
    for (const Check& c : checks) all = all && c.passed;
    if (o->json) {
      print_json({{"schema", schema}, {"command", "verify"}, {"file", o->input.path}, {"input", describe_input(o->input, mesh)},
                  {"complex", describe_complex(K)},
                  {"homotopy", homotopy.json}, {"checks", to_json(checks)}, {"passed", all},
                  {"seconds", {{"read_and_build", build_s}, {"verify", verify_s}}}});
    } else {
      std::cout << o->input.path << ": " << K.dimension() << "-dimensional, " << K.num_top_simplices() << " top simplices\n";
      std::cout << "  " << homotopy.summary << "\n";
      print_checks(checks);
      std::cout << (all ? "all identities hold" : "AN IDENTITY IS BROKEN") << " (read " << build_s << " s, verify "
                << verify_s << " s, matching " << homotopy.matching_seconds << " s)\n";
    }
    return exit_status(o->input.path, checks);
  };
}

}  // namespace dec::cli
