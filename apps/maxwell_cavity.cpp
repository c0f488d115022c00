// `dec maxwell cavity` (docs/maxwell.md): the resonances of a perfectly
// conducting cavity, d1ᵀ ⋆2(1/μ) d1 e = ω² ⋆1(ε) e on the edges off the
// wall (dec::solvers::cavity_modes: zero-⋆1 edges removed or condensed,
// the gradients projected out, the harmonic fields dropped, an inertia
// count of the modes below a shift past the last one), on a sequence of
// meshes against the exact values where they are known.

#include "maxwell.hpp"
#include "petsc_backend.hpp"
#include "report.hpp"
#include "study_runner.hpp"

#include <dec/error.hpp>
#include <dec/geometry.hpp>

#include <cmath>
#include <memory>
#include <iomanip>
#include <iostream>
#include <map>
#include <sstream>

namespace dec::cli::maxwell {
namespace {

// The cavity's inertia count: MUMPS's LDLᵀ through dec::petsc (with
// pivoting; docs/petsc.md has the timings against the simplicial one)
// or CHOLMOD's simplicial one.
solvers::CavityOptions inertia_options(const std::string& method) {
  solvers::CavityOptions c;
  c.inertia_method = method == "mumps" ? "mumps-ldlt" : "cholmod-ldlt";
  if (method == "mumps") c.inertia_count = petsc_backend::mumps_inertia("--inertia mumps");
  return c;
}

using study::Row;
using study::fill_orders;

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

// One computed resonance, against the reference and Yee's values where known.
struct CavityMode {
  double omega2 = 0;
  std::optional<ExactMode> exact;
  double relative_error = 0;
  std::optional<double> yee;
};

// One eigensolve: the JSON "spectra" entry.
struct CavitySpectrum {
  int level = 0;
  std::string solver, mesh, inner_product;
  Index unknowns = 0, condensed = 0, removed = 0, wall = 0, negative_star1 = 0, null_space = 0, harmonic = 0;
  std::vector<CavityMode> modes;
  double max_divergence = 0;
  bool deflation_verified = false;
  long long operator_applications = 0;
  int restarts = 0, deflation_rounds = 0;
  double factor_seconds = 0, solve_seconds = 0, total_seconds = 0, projector_seconds = 0;
  std::optional<solvers::CavityModes::InertiaCheck> inertia;  // the level's first solver only
  nlohmann::json multiplicities;                               // the finest level's, or null

  nlohmann::json to_json() const {
    nlohmann::json values = nlohmann::json::array();
    for (const CavityMode& m : modes) {
      nlohmann::json v{{"omega2", m.omega2}, {"omega", std::sqrt(m.omega2)}};
      if (m.exact) {
        v["exact"] = m.exact->omega2;
        v["index"] = m.exact->index;
        v["relative_error"] = m.relative_error;
      }
      if (m.yee) v["yee"] = *m.yee;
      values.push_back(v);
    }
    nlohmann::json j{{"level", level},
                     {"solver", solver},
                     {"mesh", mesh},
                     {"unknowns", unknowns},
                     {"condensed_edges", condensed},
                     {"removed_edges", removed},
                     {"wall_edges", wall},
                     {"negative_star1", negative_star1},
                     {"inner_product", inner_product},
                     {"null_space", null_space},
                     {"harmonic_fields", harmonic},
                     {"modes", values},
                     {"max_divergence", max_divergence},
                     {"deflation_verified", deflation_verified},
                     {"lanczos", {{"operator_applications", operator_applications},
                                  {"restarts", restarts},
                                  {"deflation_rounds", deflation_rounds},
                                  {"factor_seconds", factor_seconds},
                                  {"solve_seconds", solve_seconds},
                                  {"total_seconds", total_seconds},
                                  {"projector_seconds", projector_seconds}}}};
    if (inertia) {
      const auto& in = *inertia;
      j["inertia"] = {{"done", in.done},           {"shift", in.shift},
                      {"negative_pivots", in.negative}, {"null_space", in.null_space},
                      {"counted_below", in.counted_below()}, {"computed_below", in.computed_below},
                      {"passed", in.passed()},     {"note", in.note},
                      {"seconds", in.seconds},     {"nnz_factor", in.nnz_factor},
                      {"method", in.method}};
    }
    if (!multiplicities.is_null()) j["multiplicities"] = multiplicities;
    return j;
  }
};

// The result of a cavity study; JSON and text are its views.
struct CavityResult {
  study::Study study;
  InnerProduct star = InnerProduct::automatic;
  int modes = 0;
  std::string material, reference;  // reference: its name, or empty
  double permittivity = 1;
  std::vector<CavitySpectrum> spectra;
  study::Orders orders;

  nlohmann::json to_json() const {
    nlohmann::json doc = study.to_json();
    nlohmann::json list = nlohmann::json::array();
    for (const CavitySpectrum& s : spectra) list.push_back(s.to_json());
    doc["star"] = dec::to_string(star);
    doc["modes"] = modes;
    doc["material"] = material;
    doc["reference"] = reference.empty() ? nlohmann::json() : nlohmann::json(reference);
    doc["spectra"] = list;
    doc["order"] = study::to_json(orders);
    if (material != "none") doc["permittivity"] = permittivity;
    return doc;
  }

  void print(std::ostream& out) const {
    out << "dec maxwell cavity: d1^T star2 d1 e = omega^2 star1 e, " << modes << " smallest nonzero; star "
        << dec::to_string(star);
    if (material != "none") out << "; material " << material << " eps = " << permittivity;
    if (!reference.empty()) out << "; " << reference;
    out << "\n";
    study.print_runs(out, "rel_err");
    if (!spectra.empty()) {
      const CavitySpectrum& last = spectra.back();
      out << "  finest mesh (" << last.solver << "): " << last.unknowns << " unknowns, " << last.condensed
          << " condensed and " << last.removed << " removed zero-star1 edges, null space " << last.null_space << " ("
          << last.harmonic << " harmonic)\n";
      out << "    mode  omega^2            exact              rel_err\n";
      int i = 0;
      for (const CavityMode& m : last.modes) {
        out << "    " << std::setw(4) << ++i << "  " << std::setw(17) << std::setprecision(12) << m.omega2;
        if (m.exact)
          out << "  " << std::setw(17) << m.exact->omega2 << "  " << std::setprecision(3) << m.relative_error;
        out << std::setprecision(6) << "\n";
      }
    }
    study.print_checks(out);
  }
};

// What the solvers of one level share.
struct CavityLevel {
  Row row;
  Mesh mesh;
  // On the heap, as the geometry refers to the complex: the level moves.
  std::unique_ptr<const SimplicialComplex> complex;
  std::unique_ptr<Geometry> G;
  solvers::MaxwellSystem system;
  std::vector<ExactMode> reference, yee;
  int cells = 0;
};

}  // namespace

int run_cavity(const Options& o) {
  const harmonic::Options& b = o.base;
  const bool from_file = !b.input.path.empty();
  std::optional<Mesh> file_mesh;
  if (from_file) file_mesh = load_mesh(b.input, b.json);
  const std::vector<std::string> names = harmonic::solver_names(b, {"cholmod", "umfpack", "ldlt"}, "slepc");
  std::map<std::string, solvers::Method> methods;
  for (const std::string& s : names) {
    if (s == "slepc") continue;
    if (s != "automatic" && s != "cholmod" && s != "umfpack" && s != "ldlt")
      throw InputError("--solver " + s + ": unknown factorisation (automatic, cholmod, umfpack, ldlt, slepc, or all)");
    methods[s] = solvers::method_from_name(s);
  }

  CavityResult result;
  result.star = b.star;
  result.material = o.material;
  result.permittivity = o.permittivity;
  study::Study& study = result.study;
  study.command = "maxwell";
  study.problem = "cavity";
  if (file_mesh) study.input = describe_input(b.input, *file_mesh);
  const study::MeshSequence sequence = mesh_sequence(o, std::move(file_mesh), from_file ? 0 : 2, resources::Work::eigensolve);
  const int levels = sequence.levels();
  std::vector<Check> checks;  // after "every eigensolve converged"
  Progress progress("cavity", levels * static_cast<int>(names.size()), show_progress(b));
  // The finest level's resonances and |M|, for the plot without a reference.
  std::vector<double> finest_values;
  double finest_measure = 0;
  int dimension = 3;

  const auto prepare = [&](int level, const Mesh& mesh) {
    const auto start = std::chrono::steady_clock::now();
    CavityLevel L;
    L.mesh = mesh;
    L.complex = std::make_unique<const SimplicialComplex>(mesh.complex());
    L.G = std::make_unique<Geometry>(*L.complex);
    const SimplicialComplex& K = *L.complex;
    L.system = cavity_system(o, mesh, *L.G,
                             ", so the diagonal star's mass matrix is not positive definite and the cavity has no "
                             "guaranteed real spectrum");
    const solvers::MaxwellSystem& system = L.system;
    const double build = seconds_since(start);
    const int count = result.modes = default_modes(o, K.dimension());
    check_mode_count(count, mesh, system);
    L.reference = reference_modes(o, K, static_cast<std::size_t>(count), result.reference);
    // The structured grids are Yee's scheme: exact to roundoff against its values.
    L.cells = grid_cells(o, from_file, level);
    const bool yee_applies = L.cells > 0 && system.diagonal_mass() && b.jitter == 0 &&
                             (o.material == "none" || o.material == "uniform");
    if (yee_applies) {
      L.yee = yee_modes(K.dimension(), L.cells, static_cast<std::size_t>(count));
      const double scale = (o.material == "uniform" ? o.permittivity : 1.0) * o.permeability;
      for (ExactMode& m : L.yee) m.omega2 /= scale;
    }
    L.row = study.add_level(level, mesh, K, system.unknowns.size(), build);
    return L;
  };

  const auto solve = [&](CavityLevel& L, const std::string& name, Row& row) {
    const solvers::MaxwellSystem& system = L.system;
    const SimplicialComplex& K = *L.complex;
    const int level = row.level, count = result.modes;
    // The level's first solve does the checks (the same pencil for every solver).
    const bool first = result.spectra.empty() || result.spectra.back().level != level;
    solvers::CavityOptions c = inertia_options(o.inertia);
    if (name == "slepc") {  // SLEPc's Krylov–Schur, shared by the ranks of an mpirun (docs/petsc.md)
      c.eigensolver = [](const SparseMatrix& S, const SparseMatrix& M, const SparseMatrix& G, Index wanted,
                         const solvers::EigenOptions& e) { return petsc_backend::slepc_eigenpairs(S, M, &G, wanted, e); };
      row.solver = petsc_backend::with_ranks(name);
    } else {
      c.eigen.method = methods.at(name);
    }
    c.inertia_check = first;
    const solvers::CavityModes r = solvers::cavity_modes(system, count, c);
    row.factor_s = r.eigen.factor_seconds + r.projector_seconds;
    row.solve_s = r.total_seconds - row.factor_s;
    row.iterations = static_cast<int>(r.eigen.operator_applications);
    row.residual = r.relative_residuals.maxCoeff();
    row.residual_history = {row.residual};  // Lanczos: no per-iteration residual, the final one
    if (name == "automatic") row.solver = std::string("auto:") + solvers::to_string(r.eigen.factorization.method);
    CavitySpectrum spectrum;
    double worst = 0, worst_yee = 0;
    for (Index i = 0; i < count; ++i) {
      CavityMode m;
      m.omega2 = r.omega2[i];
      if (!L.reference.empty()) {
        m.exact = L.reference[static_cast<std::size_t>(i)];
        m.relative_error = std::abs(r.omega2[i] - m.exact->omega2) / m.exact->omega2;
        worst = std::max(worst, m.relative_error);
      }
      if (!L.yee.empty()) {
        m.yee = L.yee[static_cast<std::size_t>(i)].omega2;
        worst_yee = std::max(worst_yee, std::abs(r.omega2[i] - *m.yee) / *m.yee);
      }
      spectrum.modes.push_back(std::move(m));
    }
    if (!L.reference.empty()) row.error_l2 = row.error_max = row.relative_l2 = row.relative_max = worst;
    spectrum.level = level;
    spectrum.solver = row.solver;
    spectrum.mesh = L.mesh.source;
    spectrum.unknowns = system.unknowns.size();
    spectrum.condensed = system.condensed.size();
    spectrum.removed = system.removed.size();
    spectrum.wall = system.pec.size();
    spectrum.negative_star1 = system.negative_mass;
    spectrum.inner_product = dec::to_string(system.star);
    spectrum.null_space = system.null_space_dimension();
    spectrum.harmonic = system.harmonic_dimension;
    spectrum.max_divergence = r.divergence.maxCoeff();
    spectrum.deflation_verified = r.eigen.verified;
    spectrum.operator_applications = r.eigen.operator_applications;
    spectrum.restarts = r.eigen.iterations;
    spectrum.deflation_rounds = r.eigen.deflation_rounds;
    spectrum.factor_seconds = r.eigen.factor_seconds;
    spectrum.solve_seconds = r.eigen.solve_seconds;
    spectrum.total_seconds = r.eigen.total_seconds;
    spectrum.projector_seconds = r.projector_seconds;
    std::ostringstream note;
    if (first) {
      const auto& in = r.inertia;
      spectrum.inertia = in;
      std::ostringstream d;
      if (in.done)
        d << in.negative << " negative pivots of LDL^T(K - sigma M) (" << in.method << ", " << in.seconds
          << " s), sigma = " << in.shift << ", less the null space "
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
      if (!L.yee.empty()) {
        std::ostringstream y;
        y << "max relative difference " << worst_yee << " (" << L.cells << " cells per side)";
        checks.push_back({"level " + std::to_string(level) + ": condensed DEC reproduces the Yee values to "
                          "roundoff (<= 1e-10)", worst_yee <= 1e-10, y.str()});
      }
      if (!L.reference.empty() && level == levels - 1) {
        std::vector<ExactMode> beyond = reference_modes(o, K, static_cast<std::size_t>(count) + 12, result.reference);
        beyond.erase(beyond.begin(), beyond.begin() + count);
        const MultiplicityCheck m = multiplicities(r.omega2, L.reference, beyond, 2 * worst);
        spectrum.multiplicities = m.json;
        checks.push_back({"finest mesh: multiplicity of every complete exact eigenvalue (exact omega^2: found/expected; "
                          "values closer than twice the error counted together)", m.passed, m.detail});
      }
      if (level == levels - 1) {
        finest_values.assign(r.omega2.data(), r.omega2.data() + count);
        finest_measure = L.G->volume(K.dimension()).sum();
        dimension = K.dimension();
        std::ostringstream title;
        title << "|E| of the first mode, omega^2 = " << r.omega2[0] << " (" << L.mesh.source << ")";
        std::vector<std::string> prefixes;  // every mode, named by its number and ω²
        for (Index i = 0; i < count; ++i) prefixes.push_back(mode_field_prefix(i + 1, count, r.omega2[i]));
        study.output = write_mode_pictures(o, L.mesh, K, system, r.modes.leftCols(count), prefixes, title.str());
      }
    }
    note << system.condensed.size() << " condensed, " << system.removed.size() << " removed edges";
    row.note = note.str();
    result.spectra.push_back(std::move(spectrum));
  };

  study::run_levels(sequence, names, progress, study.rows, prepare, solve, [](CavityLevel&, int) {});
  progress.done();
  std::vector<Row>& rows = study.rows;
  fill_orders(rows);
  study.checks.push_back(study::every_run_ok(rows, "every eigensolve converged"));
  study.checks.insert(study.checks.end(), checks.begin(), checks.end());
  result.orders = study::fitted_orders(rows, "observed order of the eigenvalue error of ", &study.checks);
  if (!result.reference.empty() || b.plot.empty()) {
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
  if (b.json) print_json(result.to_json());
  else result.print(std::cout);
  return study.exit_status();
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
  const solvers::CavityModes r = solvers::cavity_modes(system, count, inertia_options(Options::default_inertia()));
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
