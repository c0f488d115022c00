// `dec maxwell cavity` (docs/maxwell.md): the resonances of a perfectly
// conducting cavity, d1ᵀ ⋆2(1/μ) d1 e = ω² ⋆1(ε) e on the edges off the
// wall (dec::solvers::cavity_modes: zero-⋆1 edges removed or condensed,
// the gradients projected out, the harmonic fields dropped, an inertia
// count of the modes below a shift past the last one), on a sequence of
// meshes against the exact values where they are known.

#include "maxwell.hpp"
#include "report.hpp"

#include <dec/error.hpp>
#include <dec/geometry.hpp>

#include <cmath>
#include <iomanip>
#include <iostream>
#include <map>
#include <sstream>

namespace dec::cli::maxwell {
namespace {

using harmonic::Row;

// Distinct exact values (relative gap > 1e-9) and their multiplicities.
struct Group {
  double omega2;
  int multiplicity;
  std::size_t first;  // rank of its first copy
};
std::vector<Group> groups_of(const std::vector<ExactMode>& exact) {
  std::vector<Group> groups;
  for (std::size_t i = 0; i < exact.size(); ++i) {
    if (!groups.empty() && std::abs(exact[i].omega2 - groups.back().omega2) <= 1e-9 * exact[i].omega2)
      ++groups.back().multiplicity;
    else
      groups.push_back({exact[i].omega2, 1, i});
  }
  return groups;
}

// For each complete group (all its copies among the first `count` exact
// values), the computed values nearer to it than to any other: a split
// degeneracy still counts, a spurious mode does not fit. Distinct exact
// values closer (relatively) than `merge` — twice the discretisation
// error — cannot be told apart on this mesh and are counted together.
struct MultiplicityCheck {
  bool passed = true;
  std::string detail;
  nlohmann::json json = nlohmann::json::array();
};
MultiplicityCheck multiplicities(const Eigen::VectorXd& computed, const std::vector<ExactMode>& exact,
                                 const std::vector<ExactMode>& beyond, double merge) {
  std::vector<ExactMode> all = exact;
  all.insert(all.end(), beyond.begin(), beyond.end());
  std::vector<Group> groups;
  for (const Group& g : groups_of(all)) {
    if (!groups.empty() && g.omega2 <= groups.back().omega2 * (1 + merge)) {
      groups.back().multiplicity += g.multiplicity;
      groups.back().omega2 = g.omega2;  // the cluster's largest value, for the next comparison
    } else {
      groups.push_back(g);
    }
  }
  std::vector<double> lowest(groups.size());
  for (std::size_t g = 0; g < groups.size(); ++g) lowest[g] = all[groups[g].first].omega2;
  auto distance = [&](double v, std::size_t g) {
    return std::min(std::abs(std::log(v / lowest[g])), std::abs(std::log(v / groups[g].omega2)));
  };
  std::vector<int> found(groups.size(), 0);
  for (Eigen::Index i = 0; i < computed.size(); ++i) {
    std::size_t best = 0;
    for (std::size_t g = 1; g < groups.size(); ++g)
      if (distance(computed[i], g) < distance(computed[i], best)) best = g;
    ++found[best];
  }
  MultiplicityCheck check;
  std::ostringstream d;
  for (std::size_t g = 0; g < groups.size(); ++g) {
    const bool complete = groups[g].first + static_cast<std::size_t>(groups[g].multiplicity) <= exact.size();
    if (!complete) {
      if (found[g] > 0) d << "; " << found[g] << " in the group cut by the mode count at " << lowest[g] << "";
      continue;
    }
    check.passed = check.passed && found[g] == groups[g].multiplicity;
    d << (g ? ", " : "") << lowest[g];
    if (groups[g].omega2 > lowest[g]) d << ".." << groups[g].omega2;
    d << ": " << found[g] << "/" << groups[g].multiplicity;
    check.json.push_back({{"omega2", lowest[g]}, {"omega2_last", groups[g].omega2},
                          {"expected", groups[g].multiplicity}, {"found", found[g]}});
  }
  check.detail = d.str();
  return check;
}

}  // namespace

int run_cavity(const Options& o) {
  const harmonic::Options& b = o.base;
  const bool from_file = !b.input.path.empty();
  std::optional<Mesh> file_mesh;
  if (from_file) file_mesh = load_mesh(b.input, b.json);
  const int levels = 1 + (b.refine >= 0 ? b.refine : (from_file ? 0 : 2));
  const std::vector<std::string> names = harmonic::solver_names(b, {"cholmod", "umfpack", "ldlt"});
  std::vector<solvers::Method> methods;
  for (const std::string& s : names) methods.push_back(solvers::method_from_name(s));

  std::vector<Row> rows;
  std::vector<Check> checks;
  nlohmann::json spectra = nlohmann::json::array();
  Progress progress("cavity", levels * static_cast<int>(names.size()), show_progress(b));
  std::string reference_name;
  // The finest level's resonances and |M|, for the plot without a reference.
  std::vector<double> finest_values;
  double finest_measure = 0;
  nlohmann::json pictures;  // what --vtu / --slice wrote
  int dimension = 3;
  int count = 0;
  bool yee_applies = false;
  for (int level = 0; level < levels; ++level) {
    const auto start = std::chrono::steady_clock::now();
    const Mesh mesh = level_mesh(o, file_mesh ? &*file_mesh : nullptr, level);
    const SimplicialComplex K = mesh.complex();
    const Geometry G(K);
    const solvers::MaxwellSystem system = cavity_system(
        o, mesh, G, ", so the diagonal star's mass matrix is not positive definite and the cavity has no guaranteed "
                    "real spectrum");
    const double build = seconds_since(start);
    count = default_modes(o, K.dimension());
    const Index nonzero = system.unknowns.size() - system.null_space_dimension();
    if (count > nonzero - 1) {
      std::ostringstream message;
      message << "--modes " << count << ": " << mesh.source << " has " << nonzero << " nonzero cavity modes ("
              << system.unknowns.size() << " unknown edges less a null space of " << system.null_space_dimension()
              << "), and the eigensolver reports at most " << std::max<Index>(nonzero - 1, 0)
              << ": ask for fewer or refine the mesh";
      throw InputError(message.str());
    }
    const std::vector<ExactMode> reference = reference_modes(o, K, static_cast<std::size_t>(count), reference_name);
    // The structured grids are Yee's scheme: exact to roundoff against its values.
    const int cells = grid_cells(o, from_file, level);
    yee_applies = cells > 0 && system.diagonal_mass() && b.jitter == 0 &&
                  (o.material == "none" || o.material == "uniform");
    std::vector<ExactMode> yee;
    if (yee_applies) {
      yee = yee_modes(K.dimension(), cells, static_cast<std::size_t>(count));
      const double scale = (o.material == "uniform" ? o.permittivity : 1.0) * o.permeability;
      for (ExactMode& m : yee) m.omega2 /= scale;
    }
    const double h = harmonic::longest_edge(K);
    for (std::size_t s = 0; s < names.size(); ++s) {
      progress.step(mesh.source + " (" + std::to_string(system.unknowns.size()) + " unknowns), " + names[s]);
      Row row;
      row.problem = "cavity";
      row.mesh = mesh.source;
      row.solver = names[s];
      row.level = level;
      row.h = h;
      row.vertices = K.num_vertices();
      row.dofs = system.unknowns.size();
      row.build_s = build;
      try {
        solvers::CavityOptions c;
        c.eigen.method = methods[s];
        c.inertia_check = s == 0;  // the same pencil for every solver
        const solvers::CavityModes r = solvers::cavity_modes(system, count, c);
        row.factor_s = r.eigen.factor_seconds + r.projector_seconds;
        row.solve_s = r.total_seconds - row.factor_s;
        row.iterations = static_cast<int>(r.eigen.operator_applications);
        row.residual = r.relative_residuals.maxCoeff();
        row.residual_history = {row.residual};  // Lanczos: no per-iteration residual, the final one
        if (names[s] == "automatic") row.solver = std::string("auto:") + solvers::to_string(r.eigen.factorization.method);
        nlohmann::json values = nlohmann::json::array();
        double worst = 0, worst_yee = 0;
        for (Index i = 0; i < count; ++i) {
          nlohmann::json v{{"omega2", r.omega2[i]}, {"omega", std::sqrt(r.omega2[i])}};
          if (!reference.empty()) {
            const ExactMode& e = reference[static_cast<std::size_t>(i)];
            const double error = std::abs(r.omega2[i] - e.omega2) / e.omega2;
            v["exact"] = e.omega2;
            v["index"] = e.index;
            v["relative_error"] = error;
            worst = std::max(worst, error);
          }
          if (!yee.empty()) {
            const double d = std::abs(r.omega2[i] - yee[static_cast<std::size_t>(i)].omega2) / yee[static_cast<std::size_t>(i)].omega2;
            v["yee"] = yee[static_cast<std::size_t>(i)].omega2;
            worst_yee = std::max(worst_yee, d);
          }
          values.push_back(v);
        }
        if (!reference.empty()) row.error_l2 = row.error_max = row.relative_l2 = row.relative_max = worst;
        nlohmann::json spectrum{{"level", level},
                                {"solver", row.solver},
                                {"mesh", mesh.source},
                                {"unknowns", system.unknowns.size()},
                                {"condensed_edges", system.condensed.size()},
                                {"removed_edges", system.removed.size()},
                                {"wall_edges", system.pec.size()},
                                {"negative_star1", system.negative_mass},
                                {"inner_product", system.diagonal_mass() ? "diagonal" : "galerkin"},
                                {"null_space", system.null_space_dimension()},
                                {"harmonic_fields", system.harmonic_dimension},
                                {"modes", values},
                                {"max_divergence", r.divergence.maxCoeff()},
                                {"deflation_verified", r.eigen.verified},
                                {"lanczos", {{"operator_applications", r.eigen.operator_applications},
                                             {"restarts", r.eigen.iterations},
                                             {"deflation_rounds", r.eigen.deflation_rounds},
                                             {"factor_seconds", r.eigen.factor_seconds},
                                             {"solve_seconds", r.eigen.solve_seconds},
                                             {"total_seconds", r.eigen.total_seconds},
                                             {"projector_seconds", r.projector_seconds}}}};
        std::ostringstream note;
        if (s == 0) {
          const auto& in = r.inertia;
          spectrum["inertia"] = {{"done", in.done},           {"shift", in.shift},
                                 {"negative_pivots", in.negative}, {"null_space", in.null_space},
                                 {"counted_below", in.counted_below()}, {"computed_below", in.computed_below},
                                 {"passed", in.passed()},     {"note", in.note},
                                 {"seconds", in.seconds},     {"nnz_factor", in.nnz_factor}};
          std::ostringstream d;
          if (in.done)
            d << in.negative << " negative pivots of LDL^T(K - sigma M), sigma = " << in.shift << ", less the null space "
              << in.null_space << " = " << in.counted_below() << " modes below sigma; computed " << in.computed_below;
          else
            d << in.note;
          checks.push_back({"level " + std::to_string(level) + ": no spurious or missed mode below the last one "
                            "(Sylvester inertia)", in.passed(), d.str()});
          note << "inertia " << (in.passed() ? "ok" : "FAILED") << "; ";
          std::ostringstream div;
          div << "max |G^T M e| / (|G| |M e|) = " << r.divergence.maxCoeff();
          checks.push_back({"level " + std::to_string(level) + ": modes are discretely divergence-free (<= 1e-8)",
                            r.divergence.maxCoeff() <= 1e-8, div.str()});
          if (!yee.empty()) {
            std::ostringstream y;
            y << "max relative difference " << worst_yee << " (" << cells << " cells per side)";
            checks.push_back({"level " + std::to_string(level) + ": condensed DEC reproduces the Yee values to "
                              "roundoff (<= 1e-10)", worst_yee <= 1e-10, y.str()});
          }
          if (!reference.empty() && level == levels - 1) {
            std::vector<ExactMode> beyond =
                reference_modes(o, K, static_cast<std::size_t>(count) + 12, reference_name);
            beyond.erase(beyond.begin(), beyond.begin() + count);
            const MultiplicityCheck m = multiplicities(r.omega2, reference, beyond, 2 * worst);
            spectrum["multiplicities"] = m.json;
            checks.push_back({"finest mesh: multiplicity of every complete exact eigenvalue (exact omega^2: found/expected; "
                              "values closer than twice the error counted together)", m.passed, m.detail});
          }
          if (level == levels - 1) {
            finest_values.assign(r.omega2.data(), r.omega2.data() + count);
            finest_measure = G.volume(K.dimension()).sum();
            dimension = K.dimension();
            std::ostringstream title;
            title << "|E| of the first mode, omega^2 = " << r.omega2[0] << " (" << mesh.source << ")";
            std::vector<std::string> prefixes;  // every mode, named by its number and ω²
            for (Index i = 0; i < count; ++i) prefixes.push_back(mode_field_prefix(i + 1, count, r.omega2[i]));
            pictures = write_mode_pictures(o, mesh, K, system, r.modes.leftCols(count), prefixes, title.str());
          }
        }
        note << system.condensed.size() << " condensed, " << system.removed.size() << " removed edges";
        row.note = note.str();
        spectra.push_back(spectrum);
      } catch (const solvers::SolverError& e) {
        row.status = "failed";
        row.note = e.what();
      }
      row.total_s = row.build_s + row.factor_s + row.solve_s;
      rows.push_back(row);
    }
  }
  progress.done();
  harmonic::fill_orders(rows);
  bool all_ok = true;
  for (const Row& r : rows) all_ok = all_ok && r.status == "ok";
  checks.insert(checks.begin(), Check{"every eigensolve converged", all_ok, std::to_string(rows.size()) + " runs"});
  const nlohmann::json orders = harmonic::fitted_orders(rows, "observed order of the eigenvalue error of ", &checks);
  bool passed = true;
  for (const Check& c : checks) passed = passed && c.passed;
  if (!reference_name.empty() || b.plot.empty()) {
    harmonic::write_outputs(b, "cavity", rows, "max relative eigenvalue error", "maxwell");
  } else {
    // No exact values: the plot shows the resonances against Weyl's law
    // (two polarisations in 3D; in 2D the modes of one scalar field).
    harmonic::Options without_plot = b;
    without_plot.plot.clear();
    harmonic::write_outputs(without_plot, "cavity", rows, "max relative eigenvalue error", "maxwell");
    write_text_file(b.plot, harmonic::weyl_plot_svg("dec maxwell cavity: omega^2 of " + rows.back().mesh +
                                                        " against their index, and Weyl's law",
                                                    finest_values, finest_measure, dimension, dimension == 3 ? 2 : 1));
  }
  if (b.json) {
    nlohmann::json doc{{"schema", schema},
                       {"command", "maxwell"},
                       {"problem", "cavity"},
                       {"mesh", rows.front().mesh},
                       {"star", to_string(b.star)},
                       {"modes", count},
                       {"material", o.material},
                       {"reference", reference_name.empty() ? nlohmann::json() : nlohmann::json(reference_name)},
                       {"runs", harmonic::rows_json(rows)},
                       {"spectra", spectra},
                       {"order", orders},
                       {"checks", to_json(checks)},
                       {"passed", passed}};
    if (o.material != "none") doc["permittivity"] = o.permittivity;
    if (file_mesh) doc["input"] = describe_input(b.input, *file_mesh);
    if (!pictures.is_null()) doc["output"] = pictures;
    print_json(doc);
  } else {
    std::cout << "dec maxwell cavity: d1^T star2 d1 e = omega^2 star1 e, " << count << " smallest nonzero; star "
              << to_string(b.star);
    if (o.material != "none") std::cout << "; material " << o.material << " eps = " << o.permittivity;
    if (!reference_name.empty()) std::cout << "; " << reference_name;
    std::cout << "\n";
    harmonic::print_rows(rows, "rel_err");
    if (!spectra.empty()) {
      const nlohmann::json& last = spectra.front().is_null() ? spectra.back() : spectra.back();
      std::cout << "  finest mesh (" << last["solver"].get<std::string>() << "): " << last["unknowns"] << " unknowns, "
                << last["condensed_edges"] << " condensed and " << last["removed_edges"] << " removed zero-star1 edges, "
                << "null space " << last["null_space"] << " (" << last["harmonic_fields"] << " harmonic)\n";
      std::cout << "    mode  omega^2            exact              rel_err\n";
      int i = 0;
      for (const auto& v : last["modes"]) {
        std::cout << "    " << std::setw(4) << ++i << "  " << std::setw(17) << std::setprecision(12) << v["omega2"].get<double>();
        if (v.contains("exact"))
          std::cout << "  " << std::setw(17) << v["exact"].get<double>() << "  " << std::setprecision(3)
                    << v["relative_error"].get<double>();
        std::cout << std::setprecision(6) << "\n";
      }
    }
    print_checks(checks);
  }
  return passed ? 0 : 1;
}

}  // namespace dec::cli::maxwell

namespace dec::cli::maxwell {

std::vector<Check> demo_cavity(int n, CubeSplit split, nlohmann::json& json) {
  // On fewer than 8 cells per side the 5π² sextet is not yet resolved to
  // 5% (16% on 4 cells, 4.3% on 8).
  n = std::max(n, 8);
  const auto start = std::chrono::steady_clock::now();
  const Mesh mesh = box(n, split);
  const SimplicialComplex K = mesh.complex();
  const Geometry G(K);
  const solvers::MaxwellSystem system = solvers::maxwell_system(G);
  const int count = 11;
  const solvers::CavityModes r = solvers::cavity_modes(system, count);
  const double seconds = seconds_since(start);
  const std::vector<ExactMode> exact = cavity_exact_modes(3, count);
  const std::vector<ExactMode> yee = yee_modes(3, n, count);
  double worst = 0, worst_yee = 0;
  nlohmann::json modes = nlohmann::json::array();
  for (int i = 0; i < count; ++i) {
    const double e = exact[static_cast<std::size_t>(i)].omega2, y = yee[static_cast<std::size_t>(i)].omega2;
    worst = std::max(worst, std::abs(r.omega2[i] - e) / e);
    worst_yee = std::max(worst_yee, std::abs(r.omega2[i] - y) / y);
    modes.push_back({{"omega2", r.omega2[i]}, {"exact", e}, {"yee", y}});
  }
  json = {{"problem", "cavity"},         {"mesh", mesh.source},        {"unknowns", system.unknowns.size()},
          {"modes", modes},              {"max_relative_error", worst}, {"max_relative_difference_yee", worst_yee},
          {"inertia_passed", r.inertia.passed()}, {"seconds", seconds}};
  std::ostringstream d, y;
  d << count << " modes of " << mesh.source << " (" << system.unknowns.size() << " unknowns, " << seconds
    << " s): largest relative error against pi^2 (m^2+n^2+p^2) " << worst << "; " << r.inertia.counted_below()
    << " modes below sigma = " << r.inertia.shift << " by inertia, " << r.inertia.computed_below << " computed";
  y << "largest relative difference " << worst_yee;
  return {{"cavity: the first 11 resonances of the box are within 5% of the exact ones, no mode missed (inertia)",
           worst <= 0.05 && r.inertia.passed(), d.str()},
          {"cavity: the condensed DEC system reproduces the Yee values to roundoff (<= 1e-10)", worst_yee <= 1e-10,
           y.str()}};
}

}  // namespace dec::cli::maxwell
