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
#include <dec/inner_product.hpp>
#include <dec/whitney.hpp>

#include <cmath>
#include <limits>
#include <iostream>
#include <map>
#include <sstream>

namespace dec::cli::harmonic {
namespace {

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
  const std::vector<std::string> names = solver_names(o, {"cholmod", "umfpack", "ldlt"});
  std::vector<solvers::Method> methods;
  for (const std::string& s : names) methods.push_back(solvers::method_from_name(s));

  std::vector<Row> rows;
  std::vector<Check> checks;
  nlohmann::json spectra = nlohmann::json::array();
  Progress progress("spectrum", levels * static_cast<int>(names.size()), show_progress(o));
  double radius = 0;
  int modes_used = o.modes;
  nlohmann::json output;  // what -o wrote (null without -o)
  // The finest level's first eigenvalues and |M|, for the plot without a reference.
  std::vector<double> finest_values;
  double finest_measure = 0;
  std::size_t finest_kernel = 0;  // b0: the zero eigenvalues, not drawn
  int dimension = 2;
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
    if (level == 0) check_output(o, K.dimension()), check_render(o, K.dimension());
    // The kernel is the constants of each component: b0 eigenvalues 0,
    // exactly b0 (no tolerance), then the spectrum proper. Dirichlet
    // (u = 0 on the boundary vertices): the constants of the components
    // without boundary only.
    const bool dirichlet = o.boundary == "dirichlet";
    Index b0 = K.vertex_components().count;
    if (dirichlet) {
      const Components parts = K.vertex_components();
      std::vector<char> bounded(static_cast<std::size_t>(parts.count), 0);
      for (Index v = 0; v < K.num_vertices(); ++v)
        if (K.on_boundary(0)[v]) bounded[static_cast<std::size_t>(parts.label[v])] = 1;
      b0 = std::count(bounded.begin(), bounded.end(), 0);
    }
    Index interior = 0;
    for (Index v = 0; v < K.num_vertices(); ++v) interior += dirichlet ? !K.on_boundary(0)[v] : 1;
    const int modes = o.modes > 0 ? o.modes : static_cast<int>(std::max<Index>(16, b0 + 15));
    if (modes <= b0)
      throw InputError("--modes " + std::to_string(modes) + ": " + mesh.source + " has " + std::to_string(b0) +
                       " connected components" + (dirichlet ? " without boundary" : "") + ", so its first " +
                       std::to_string(b0) + " eigenvalues are 0 (the constants of each): ask for more than " +
                       std::to_string(b0));
    if (modes >= interior)
      throw InputError("--modes " + std::to_string(modes) + ": " + mesh.source + " has only " +
                       std::to_string(interior) + (dirichlet ? " interior" : "") + " vertices, so fewer eigenvalues");
    modes_used = modes;
    radius = sphere_radius(K);
    // d0ᵀ W1 d0 u = λ W0 u: W0 a mass (positive definite), W1 a stiffness
    // weight (nonnegative will do); on triangles d0ᵀ M1 d0 is the P1
    // stiffness, the cotan Laplacian, whatever the signs of ⋆1.
    const Discretization D(K, o.star, {0}, {1});
    if (!D.galerkin(0)) {
      const NonPositiveEntries bad = nonpositive_star_entries(D.geometry(), 0);
      if (bad.count > 0) {
        std::ostringstream message;
        message << mesh.source << ": the diagonal star ⋆0 (--star " << to_string(o.star) << ") has " << bad.count
                << " zero or negative entries, e.g. " << D.geometry().hodge_star(0)[bad.example] << " at "
                << D.complex().describe(0, bad.example)
                << ", so it is no mass matrix: use --star automatic (or intrinsic, galerkin)";
        throw InputError(message.str());
      }
    }
    const SimplicialComplex& C = D.complex();
    const SparseMatrix d0 = C.coboundary(0);
    SparseMatrix stiffness = SparseMatrix(d0.transpose()) * D.mass_matrix(1) * d0;
    SparseMatrix mass = D.mass_matrix(0);
    // Dirichlet: the rows and columns of the interior vertices of the
    // complex computed on (its boundary split vertices are boundary too);
    // eigenvectors are extended by 0 on the boundary.
    SparseMatrix extend;  // #V × unknowns
    if (dirichlet) {
      std::vector<Eigen::Triplet<double>> t;
      Index unknowns = 0;
      for (Index v = 0; v < C.num_vertices(); ++v)
        if (!C.on_boundary(0)[v]) t.emplace_back(v, unknowns++, 1.0);
      extend.resize(C.num_vertices(), unknowns);
      extend.setFromTriplets(t.begin(), t.end());
      const SparseMatrix restrict_ = SparseMatrix(extend.transpose());
      stiffness = restrict_ * stiffness * extend;
      mass = restrict_ * mass * extend;
    }
    const auto full = [&](const Eigen::VectorXd& u) { return dirichlet ? Eigen::VectorXd(extend * u) : u; };
    const double build = seconds_since(start);
    const double h = longest_edge(K);
    for (std::size_t s = 0; s < names.size(); ++s) {
      progress.step(mesh.source + " (" + std::to_string(C.num_vertices()) + " vertices), " + names[s]);
      Row row;
      row.problem = "spectrum";
      row.mesh = mesh.source;
      row.solver = names[s];
      row.level = level;
      row.h = h;
      row.vertices = C.num_vertices();
      row.dofs = stiffness.rows();
      row.build_s = build;
      try {
        solvers::EigenOptions e;
        e.method = methods[s];
        const solvers::EigenResult r = solvers::smallest_eigenpairs(stiffness, mass, modes, e);
        row.factor_s = r.factor_seconds;
        row.solve_s = r.total_seconds - r.factor_seconds;
        row.iterations = static_cast<int>(r.operator_applications);
        row.residual = r.relative_residuals.maxCoeff();
        row.residual_history = {row.residual};  // Lanczos: no per-iteration residual, the final one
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
        if (s == 0 && level == levels - 1) {
          finest_values.assign(r.eigenvalues.data(), r.eigenvalues.data() + r.eigenvalues.size());
          finest_kernel = static_cast<std::size_t>(b0);
          dimension = C.dimension();
          finest_measure = D.geometry().volume(dimension).sum();
        }
        if (s == 0 && level == levels - 1 && !o.render.empty()) {
          std::ostringstream title;
          title << "spectrum: mode " << b0 << ", lambda = " << r.eigenvalues[b0] << " (" << mesh.source << ")";
          write_render(o, K, D.to_input(0, full(r.eigenvectors.col(b0))), title.str(), "mode " + std::to_string(b0));
        }
        if (s == 0 && level == levels - 1 && !o.output.empty()) {
          // The eigenvectors on the user's mesh, W0-normalised, mode_i with
          // λ_i as in "eigenvalues" (split vertices dropped).
          std::vector<io::Field> fields;
          for (Index i = 0; i < r.eigenvectors.cols(); ++i)
            fields.push_back({"mode_" + std::to_string(i), 0, D.to_input(0, full(r.eigenvectors.col(i)))});
          output = write_output(o, mesh, K, fields);
        }
        if (radius > 0 && modes > 1) row.error_l2 = row.error_max = row.relative_l2 = row.relative_max = worst;
        // The kernel: the first b0 values against the first one above them.
        const double kernel = b0 > 0 ? r.eigenvalues.head(b0).cwiseAbs().maxCoeff() : 0.0, above = r.eigenvalues[b0];
        const double gap = above > 0 ? kernel / above : std::numeric_limits<double>::infinity();
        std::ostringstream note;
        note << (r.verified ? "deflation check passed" : "deflation check NOT passed") << ", "
             << r.deflation_rounds << " rounds";
        row.note = note.str();
        spectra.push_back({{"level", level},
                           {"solver", row.solver},
                           {"eigenvalues", values},
                           {"verified", r.verified},
                           {"inner_product", D.name()},
                           {"inner_product_summary", D.summary()},
                           {"betti0", b0},
                           {"boundary", dirichlet ? "dirichlet" : "natural"},
                           {"kernel_gap", gap}});
        if (s == 0) {
          std::ostringstream kd;
          kd << "b0 = " << b0 << (dirichlet ? " (components without boundary; u = 0 on the boundary)" : " (components)")
             << ": max |lambda| over the kernel " << kernel << ", first above " << above << ", ratio " << gap;
          checks.push_back({"level " + std::to_string(level) + ": exactly b0 zero eigenvalues, then a gap (ratio <= 1e-8)",
                            gap <= 1e-8, kd.str()});
        }

        // Multiplicities: each computed value to the nearest exact degree.
        if (radius > 0 && s == 0) {
          std::map<int, int> found;
          for (Index i = 0; i < r.eigenvalues.size(); ++i) {
            const double l = 0.5 * (std::sqrt(1 + 4 * std::max(0.0, r.eigenvalues[i]) * radius * radius) - 1);
            ++found[static_cast<int>(std::lround(l))];
          }
          int complete = -1;  // the largest l whose 2l+1 copies are all among the modes
          while ((complete + 2) * (complete + 2) <= modes) ++complete;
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
  if (radius > 0 || o.plot.empty()) {
    write_outputs(o, "spectrum", rows, "max eigenvalue error");
  } else {
    // No exact values: the plot shows the spectrum itself against Weyl's law.
    Options without_plot = o;
    without_plot.plot.clear();
    write_outputs(without_plot, "spectrum", rows, "max eigenvalue error");
    write_text_file(o.plot, weyl_plot_svg("dec harmonic spectrum: eigenvalues of " + rows.back().mesh +
                                              " against their index, and Weyl's law",
                                          finest_values, finest_measure, dimension, 1, finest_kernel));
  }
  if (o.json) {
    nlohmann::json doc{{"schema", schema},  {"command", "harmonic"}, {"problem", "spectrum"},
                       {"mesh", rows.front().mesh}, {"star", to_string(o.star)}, {"modes", modes_used}, {"boundary", o.boundary},
                       {"sphere_radius", radius > 0 ? nlohmann::json(radius) : nlohmann::json()},
                       {"runs", rows_json(rows)}, {"spectra", spectra}, {"order", orders},
                       {"checks", to_json(checks)}, {"passed", passed}};
    if (file_mesh) doc["input"] = describe_input(o.input, *file_mesh);
    if (!output.is_null()) doc["output"] = output;
    print_json(doc);
  } else {
    std::cout << "dec harmonic spectrum: d0^T W1 d0 u = lambda W0 u, " << modes_used << " smallest; star "
              << to_string(o.star);
    if (radius > 0) std::cout << "; sphere of radius " << radius << ": exact l(l+1)/r^2";
    std::cout << "\n";
    if (!spectra.empty())
      std::cout << "  inner product: " << spectra.back()["inner_product_summary"].get<std::string>() << "\n";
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
