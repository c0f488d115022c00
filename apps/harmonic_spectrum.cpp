// `dec harmonic spectrum` (docs/harmonic.md): the smallest eigenvalues of
// the Laplace–Beltrami operator, the generalized problem
//     d0ᵀ ⋆1 d0 u = λ ⋆0 u
// (Δ0 = ⋆0⁻¹ d0ᵀ ⋆1 d0, DEC paper §6), by shift-invert Lanczos with a shift
// just below 0 (dec::solvers::smallest_eigenpairs). On a sphere of radius r
// centred at the origin the exact values are l(l+1)/r², multiplicity 2l+1:
// each computed value is compared with the exact one of the same rank.

#include "harmonic.hpp"
#include "report.hpp"

#include <dec/error.hpp>
#include <dec/geometry.hpp>
#include <dec/refine.hpp>
#include <dec/solvers/eigen.hpp>
#include <dec/whitney.hpp>

#include <cmath>
#include <iostream>
#include <map>
#include <sstream>

namespace dec::cli::harmonic {
namespace {

// Radius of a sphere centred at the origin through every vertex (to 1e-9
// relative), or 0.
double sphere_radius(const SimplicialComplex& K) {
  if (K.dimension() != 2 || K.ambient_dimension() != 3) return 0;
  const Eigen::VectorXd r = K.positions().rowwise().norm();
  const double mean = r.mean();
  return mean > 0 && (r.array() - mean).abs().maxCoeff() <= 1e-9 * mean ? mean : 0;
}

// l of the exact eigenvalue of rank i (0-based): l² ≤ i < (l+1)².
int degree_of_rank(Index i) {
  int l = 0;
  while ((l + 1) * (l + 1) <= i) ++l;
  return l;
}

}  // namespace

int run_spectrum(const Options& o) {
  const bool from_file = !o.input.path.empty();
  std::optional<Mesh> file_mesh;
  if (from_file) file_mesh = load_mesh(o.input, o.json);
  const int levels = 1 + (o.refine >= 0 ? o.refine : (from_file ? 0 : 3));
  const bool galerkin = o.star == "galerkin";
  const std::vector<std::string> names = solver_names(o, {"cholmod", "umfpack", "ldlt"});
  std::vector<solvers::Method> methods;
  for (const std::string& s : names) methods.push_back(solvers::method_from_name(s));

  std::vector<Row> rows;
  std::vector<Check> checks;
  nlohmann::json spectra = nlohmann::json::array();
  Progress progress("spectrum", levels * static_cast<int>(names.size()), !o.quiet);
  double radius = 0;
  for (int level = 0; level < levels; ++level) {
    const auto start = std::chrono::steady_clock::now();
    Mesh mesh;
    if (file_mesh && level > 0) {
      // A sphere stays a sphere: new vertices are projected onto it.
      const SimplicialComplex K0 = file_mesh->complex();
      RefineOptions r;
      r.radius = sphere_radius(K0);
      r.project_to_sphere = r.radius > 0;
      Options plain = o;
      plain.input.path.clear();
      mesh = refine(*file_mesh, level, r);
      mesh = level_mesh(plain, &mesh, 0, "spectrum");
    } else {
      mesh = level_mesh(o, file_mesh ? &*file_mesh : nullptr, level, "spectrum");
    }
    const SimplicialComplex K = mesh.complex();
    if (K.dimension() < 1) throw InputError(mesh.source + ": a spectrum needs edges");
    if (o.modes >= K.num_vertices())
      throw InputError("--modes " + std::to_string(o.modes) + ": " + mesh.source + " has only " +
                       std::to_string(K.num_vertices()) + " vertices, so fewer eigenvalues");
    radius = sphere_radius(K);
    const Geometry G(K);
    const SparseMatrix stiffness = galerkin ? p1_stiffness(G) : G.weak_laplacian(0);
    const SparseMatrix mass = galerkin ? whitney_mass_matrix(G, 0) : G.hodge_star_matrix(0);
    const double build = seconds_since(start);
    const double h = longest_edge(K);
    for (std::size_t s = 0; s < names.size(); ++s) {
      progress.step(mesh.source + " (" + std::to_string(K.num_vertices()) + " vertices), " + names[s]);
      Row row;
      row.problem = "spectrum";
      row.mesh = mesh.source;
      row.solver = names[s];
      row.level = level;
      row.h = h;
      row.vertices = row.dofs = K.num_vertices();
      row.build_s = build;
      try {
        solvers::EigenOptions e;
        e.method = methods[s];
        const solvers::EigenResult r = solvers::smallest_eigenpairs(stiffness, mass, o.modes, e);
        row.factor_s = r.factor_seconds;
        row.solve_s = r.total_seconds - r.factor_seconds;
        row.iterations = static_cast<int>(r.operator_applications);
        row.residual = r.relative_residuals.maxCoeff();
        if (names[s] == "automatic") row.solver = std::string("auto:") + solvers::to_string(r.factorization.method);
        nlohmann::json values = nlohmann::json::array();
        double worst = 0;
        for (Index i = 0; i < r.eigenvalues.size(); ++i) {
          nlohmann::json v{{"value", r.eigenvalues[i]}};
          if (radius > 0) {
            const int l = degree_of_rank(i);
            const double exact = l * (l + 1.0) / (radius * radius);
            v["l"] = l;
            v["exact"] = exact;
            if (l > 0) {
              v["relative_error"] = std::abs(r.eigenvalues[i] - exact) / exact;
              worst = std::max(worst, std::abs(r.eigenvalues[i] - exact) / exact);
            } else {
              v["absolute_error"] = std::abs(r.eigenvalues[i]);
            }
          }
          values.push_back(v);
        }
        if (radius > 0 && o.modes > 1) row.error_l2 = row.error_max = row.relative_l2 = row.relative_max = worst;
        std::ostringstream note;
        note << (r.verified ? "deflation check passed" : "deflation check NOT passed") << ", "
             << r.deflation_rounds << " rounds";
        row.note = note.str();
        spectra.push_back({{"level", level}, {"solver", row.solver}, {"eigenvalues", values}, {"verified", r.verified}});

        // Multiplicities: each computed value to the nearest exact degree.
        if (radius > 0 && s == 0) {
          std::map<int, int> found;
          for (Index i = 0; i < r.eigenvalues.size(); ++i) {
            const double l = 0.5 * (std::sqrt(1 + 4 * std::max(0.0, r.eigenvalues[i]) * radius * radius) - 1);
            ++found[static_cast<int>(std::lround(l))];
          }
          int complete = -1;  // the largest l whose 2l+1 copies are all among the modes
          while ((complete + 2) * (complete + 2) <= o.modes) ++complete;
          bool match = true;
          std::ostringstream d;
          for (int l = 0; l <= complete; ++l) {
            match = match && found[l] == 2 * l + 1;
            d << (l ? ", " : "") << "l=" << l << ": " << found[l] << "/" << 2 * l + 1;
          }
          if (complete >= 0)
            checks.push_back({"level " + std::to_string(level) + ": multiplicity 2l+1 for every complete l", match, d.str()});
        }
      } catch (const solvers::SolverError& e) {
        row.status = "failed";
        row.note = e.what();
      }
      row.total_s = row.build_s + row.factor_s + row.solve_s;
      rows.push_back(row);
    }
  }
  progress.done();
  fill_orders(rows);
  bool all_ok = true;
  for (const Row& r : rows) all_ok = all_ok && r.status == "ok";
  checks.push_back({"every eigensolve converged", all_ok, std::to_string(rows.size()) + " runs"});
  const nlohmann::json orders = fitted_orders(rows, "observed order of the eigenvalue error of ", &checks);
  bool passed = true;
  for (const Check& c : checks) passed = passed && c.passed;
  write_outputs(o, "spectrum", rows, "max eigenvalue error");
  if (o.json) {
    nlohmann::json doc{{"schema", schema},  {"command", "harmonic"}, {"problem", "spectrum"},
                       {"mesh", rows.front().mesh}, {"star", o.star}, {"modes", o.modes},
                       {"sphere_radius", radius > 0 ? nlohmann::json(radius) : nlohmann::json()},
                       {"runs", rows_json(rows)}, {"spectra", spectra}, {"order", orders},
                       {"checks", to_json(checks)}, {"passed", passed}};
    if (file_mesh) doc["input"] = describe_input(o.input, *file_mesh);
    print_json(doc);
  } else {
    std::cout << "dec harmonic spectrum: d0^T star1 d0 u = lambda star0 u, " << o.modes << " smallest; star " << o.star;
    if (radius > 0) std::cout << "; sphere of radius " << radius << ": exact l(l+1)/r^2";
    std::cout << "\n";
    print_rows(rows, "rel_err");
    if (!spectra.empty()) {
      const nlohmann::json& last = spectra.back();
      std::cout << "  eigenvalues, level " << last["level"].get<int>() << " (" << last["solver"].get<std::string>()
                << "):";
      for (const auto& v : last["eigenvalues"]) std::cout << " " << v["value"].get<double>();
      std::cout << "\n";
    }
    print_checks(checks);
  }
  return passed ? 0 : 1;
}

}  // namespace dec::cli::harmonic
