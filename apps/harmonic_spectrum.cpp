// `dec harmonic spectrum` (docs/harmonic.md): the smallest eigenvalues of
// the Laplace–Beltrami operator, the generalized problem
//     d0ᵀ ⋆1 d0 u = λ ⋆0 u
// (Δ0 = ⋆0⁻¹ d0ᵀ ⋆1 d0, DEC paper §6), by shift-invert Lanczos with a shift
// just below 0 (dec::solvers::smallest_eigenpairs). On a sphere of radius r
// centred at the origin the exact values are l(l+1)/r², multiplicity 2l+1:
// each computed value is compared with the exact one of the same rank.

#include "harmonic.hpp"
#include "petsc_backend.hpp"
#include "report.hpp"
#include "study_runner.hpp"

#include <dec/error.hpp>
#include <dec/examples.hpp>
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

// One computed eigenvalue, and on a sphere its exact counterpart.
struct Eigenvalue {
  double value = 0;
  int l = -1;  // −1: no exact value known
  double exact = 0, error = 0;  // relative (l > 0) or absolute (l = 0)
};

// One eigensolve's spectrum: the JSON "spectra" entry.
struct Spectrum {
  int level = 0;
  std::string solver, inner_product, inner_product_summary;
  std::vector<Eigenvalue> eigenvalues;
  bool verified = false, dirichlet = false;
  Index betti0 = 0;
  double kernel_gap = 0;

  nlohmann::json to_json() const {
    nlohmann::json values = nlohmann::json::array();
    for (const Eigenvalue& e : eigenvalues) {
      nlohmann::json v{{"value", e.value}};
      if (e.l >= 0) {
        v["l"] = e.l;
        v["exact"] = e.exact;
        v[e.l > 0 ? "relative_error" : "absolute_error"] = e.error;
      }
      values.push_back(v);
    }
    return {{"level", level},
            {"solver", solver},
            {"eigenvalues", values},
            {"verified", verified},
            {"inner_product", inner_product},
            {"inner_product_summary", inner_product_summary},
            {"betti0", betti0},
            {"boundary", dirichlet ? "dirichlet" : "natural"},
            {"kernel_gap", kernel_gap}};
  }
};

// The result of a spectrum study; JSON and text are its views.
struct SpectrumResult {
  study::Study study;
  InnerProduct star = InnerProduct::automatic;
  int modes = 0;
  std::string boundary;
  double radius = 0;  // of the sphere, or 0
  std::vector<Spectrum> spectra;
  study::Orders orders;

  nlohmann::json to_json() const {
    nlohmann::json doc = study.to_json();
    nlohmann::json list = nlohmann::json::array();
    for (const Spectrum& s : spectra) list.push_back(s.to_json());
    doc["star"] = dec::to_string(star);
    doc["modes"] = modes;
    doc["boundary"] = boundary;
    doc["sphere_radius"] = radius > 0 ? nlohmann::json(radius) : nlohmann::json();
    doc["spectra"] = list;
    doc["order"] = study::to_json(orders);
    return doc;
  }

  void print(std::ostream& out) const {
    out << "dec harmonic spectrum: d0^T W1 d0 u = lambda W0 u, " << modes << " smallest; star " << dec::to_string(star);
    if (radius > 0) out << "; sphere of radius " << radius << ": exact l(l+1)/r^2";
    out << "\n";
    if (!spectra.empty()) out << "  inner product: " << spectra.back().inner_product_summary << "\n";
    study.print_runs(out, "rel_err");
    if (!spectra.empty()) {
      const Spectrum& last = spectra.back();
      out << "  eigenvalues, level " << last.level << " (" << last.solver << "):";
      for (const Eigenvalue& e : last.eigenvalues) out << " " << e.value;
      out << "\n";
    }
    study.print_checks(out);
  }
};

// What the solvers of one level share.
struct SpectrumLevel {
  SpectrumLevel(const Mesh& m, const SimplicialComplex& K, InnerProduct kind)
      : mesh(m), input(K), D(K, kind, {0}, {1}) {}
  Row row;
  Mesh mesh;
  SimplicialComplex input;
  Discretization D;
  SparseMatrix stiffness, mass;
  SparseMatrix extend;  // Dirichlet: #V × unknowns (eigenvectors are 0 on the boundary)
  Index b0 = 0;
  int modes = 0;
  Eigen::VectorXd full(const Eigen::VectorXd& u) const { return extend.size() ? Eigen::VectorXd(extend * u) : u; }
};

}  // namespace

int run_spectrum(const Options& o) {
  const bool from_file = !o.input.path.empty();
  std::optional<Mesh> file_mesh;
  if (from_file) file_mesh = load_mesh(o.input, o.json);
  const std::vector<std::string> names = solver_names(o, {"cholmod", "umfpack", "ldlt"}, "slepc");
  std::map<std::string, solvers::Method> methods;
  for (const std::string& s : names)
    if (s != "slepc") methods[s] = solvers::method_from_name(s);
  const bool dirichlet = o.boundary == "dirichlet";

  SpectrumResult result;
  result.star = o.star;
  result.modes = o.modes;
  result.boundary = o.boundary;
  study::Study& study = result.study;
  study.command = "harmonic";
  study.problem = "spectrum";
  if (file_mesh) study.input = describe_input(o.input, *file_mesh);
  const study::MeshSequence sequence =
      mesh_sequence(o, std::move(file_mesh), from_file ? 0 : 3, [&](int level) { return icosphere((o.n > 0 ? o.n : 2) + level); },
                    {o.n > 0 ? o.n : 2, {20 * std::ldexp(1.0, 2 * (o.n > 0 ? o.n : 2)), 2}}, resources::Work::solve);
  const int levels = sequence.levels();
  Progress progress("spectrum", levels * static_cast<int>(names.size()), show_progress(o));
  // The finest level's first eigenvalues and |M|, for the plot without a reference.
  std::vector<double> finest_values;
  double finest_measure = 0;
  std::size_t finest_kernel = 0;  // b0: the zero eigenvalues, not drawn
  int dimension = 2;

  const auto prepare = [&](int level, const Mesh& mesh) {
    const auto start = std::chrono::steady_clock::now();
    SimplicialComplex K = mesh.complex();
    if (K.dimension() < 1) throw InputError(mesh.source + ": a spectrum needs edges");
    if (level == 0) check_output(o, K.dimension()), check_render(o, K.dimension());
    // The kernel is the constants of each component: b0 eigenvalues 0,
    // exactly b0 (no tolerance), then the spectrum proper. Dirichlet
    // (u = 0 on the boundary vertices): the constants of the components
    // without boundary only.
    const Index b0 = dirichlet ? static_cast<Index>(K.closed_components().size()) : K.vertex_components().count;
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
    result.modes = modes;
    result.radius = sphere_radius(K);
    // d0ᵀ W1 d0 u = λ W0 u: W0 a mass (positive definite), W1 a stiffness
    // weight (nonnegative will do); on triangles d0ᵀ M1 d0 is the P1
    // stiffness, the cotan Laplacian, whatever the signs of ⋆1.
    SpectrumLevel L(mesh, K, o.star);
    L.b0 = b0;
    L.modes = modes;
    const Discretization& D = L.D;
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
    L.stiffness = SparseMatrix(d0.transpose()) * D.mass_matrix(1) * d0;
    L.mass = D.mass_matrix(0);
    // Dirichlet: the rows and columns of the interior vertices of the
    // complex computed on (its boundary split vertices are boundary too);
    // eigenvectors are extended by 0 on the boundary.
    if (dirichlet) {
      std::vector<Eigen::Triplet<double>> t;
      Index unknowns = 0;
      for (Index v = 0; v < C.num_vertices(); ++v)
        if (!C.on_boundary(0)[v]) t.emplace_back(v, unknowns++, 1.0);
      L.extend.resize(C.num_vertices(), unknowns);
      L.extend.setFromTriplets(t.begin(), t.end());
      const SparseMatrix restrict_ = SparseMatrix(L.extend.transpose());
      L.stiffness = restrict_ * L.stiffness * L.extend;
      L.mass = restrict_ * L.mass * L.extend;
    }
    L.row = study.add_level(level, mesh, C, L.stiffness.rows(), seconds_since(start));
    return L;
  };

  const auto solve = [&](SpectrumLevel& L, const std::string& name, Row& row) {
    const Discretization& D = L.D;
    const Index b0 = L.b0;
    const int level = row.level;
    // The level's first solve that succeeds gives its checks and outputs.
    const bool first_solver = result.spectra.empty() || result.spectra.back().level != level;
    const bool finest = level == levels - 1;
    const double radius = result.radius;
    solvers::EigenOptions e;
    // slepc: SLEPc's Krylov–Schur through dec::petsc, shared by the ranks
    // of an mpirun (docs/petsc.md); else Spectra's Lanczos on a factorisation.
    const bool slepc = name == "slepc";
    if (!slepc) e.method = methods.at(name);
    const solvers::EigenResult r = slepc ? petsc_backend::slepc_eigenpairs(L.stiffness, L.mass, nullptr, L.modes, e)
                                         : solvers::smallest_eigenpairs(L.stiffness, L.mass, L.modes, e);
    if (slepc) row.solver = petsc_backend::with_ranks(name);
    row.factor_s = r.factor_seconds;
    row.solve_s = r.total_seconds - r.factor_seconds;
    row.iterations = static_cast<int>(r.operator_applications);
    row.residual = r.relative_residuals.maxCoeff();
    row.residual_history = {row.residual};  // Lanczos: no per-iteration residual, the final one
    if (name == "automatic") row.solver = std::string("auto:") + solvers::to_string(r.factorization.method);
    Spectrum spectrum;
    double worst = 0;
    for (Index i = 0; i < r.eigenvalues.size(); ++i) {
      Eigenvalue v;
      v.value = r.eigenvalues[i];
      if (radius > 0) {
        v.l = degree_of_rank(i);
        v.exact = v.l * (v.l + 1.0) / (radius * radius);
        v.error = v.l > 0 ? std::abs(v.value - v.exact) / v.exact : std::abs(v.value);
        if (v.l > 0) worst = std::max(worst, v.error);
      }
      spectrum.eigenvalues.push_back(v);
    }
    if (first_solver && finest) {
      finest_values.assign(r.eigenvalues.data(), r.eigenvalues.data() + r.eigenvalues.size());
      finest_kernel = static_cast<std::size_t>(b0);
      dimension = D.complex().dimension();
      finest_measure = D.geometry().volume(dimension).sum();
      if (!o.render.empty()) {
        std::ostringstream title;
        title << "spectrum: mode " << b0 << ", lambda = " << r.eigenvalues[b0] << " (" << L.mesh.source << ")";
        write_render(o, L.input, D.to_input(0, L.full(r.eigenvectors.col(b0))), title.str(), "mode " + std::to_string(b0));
      }
      if (!o.output.empty()) {
        // The eigenvectors on the user's mesh, W0-normalised, mode_i with
        // λ_i as in "eigenvalues" (split vertices dropped).
        std::vector<io::Field> fields;
        for (Index i = 0; i < r.eigenvectors.cols(); ++i)
          fields.push_back({"mode_" + std::to_string(i), 0, D.to_input(0, L.full(r.eigenvectors.col(i)))});
        study.output = write_output(o, L.mesh, L.input, fields);
      }
    }
    if (radius > 0 && L.modes > 1) row.error_l2 = row.error_max = row.relative_l2 = row.relative_max = worst;
    // The kernel: the first b0 values against the first one above them.
    const double kernel = b0 > 0 ? r.eigenvalues.head(b0).cwiseAbs().maxCoeff() : 0.0, above = r.eigenvalues[b0];
    const double gap = above > 0 ? kernel / above : std::numeric_limits<double>::infinity();
    std::ostringstream note;
    note << (r.verified ? "deflation check passed" : "deflation check NOT passed") << ", " << r.deflation_rounds
         << " rounds";
    row.note = note.str();
    spectrum.level = level;
    spectrum.solver = row.solver;
    spectrum.verified = r.verified;
    spectrum.inner_product = D.name();
    spectrum.inner_product_summary = D.summary();
    spectrum.betti0 = b0;
    spectrum.dirichlet = dirichlet;
    spectrum.kernel_gap = gap;
    result.spectra.push_back(std::move(spectrum));
    if (!first_solver) return;
    std::ostringstream kd;
    kd << "b0 = " << b0 << (dirichlet ? " (components without boundary; u = 0 on the boundary)" : " (components)")
       << ": max |lambda| over the kernel " << kernel << ", first above " << above << ", ratio " << gap;
    study.checks.push_back({"level " + std::to_string(level) + ": exactly b0 zero eigenvalues, then a gap (ratio <= 1e-8)",
                            gap <= 1e-8, kd.str()});
    // Multiplicities: each computed value to the nearest exact degree.
    if (radius > 0) {
      std::map<int, int> found;
      for (Index i = 0; i < r.eigenvalues.size(); ++i) {
        const double l = 0.5 * (std::sqrt(1 + 4 * std::max(0.0, r.eigenvalues[i]) * radius * radius) - 1);
        ++found[static_cast<int>(std::lround(l))];
      }
      int complete = -1;  // the largest l whose 2l+1 copies are all among the modes
      while ((complete + 2) * (complete + 2) <= L.modes) ++complete;
      bool match = true;
      std::ostringstream d;
      for (int l = 0; l <= complete; ++l) {
        match = match && found[l] == 2 * l + 1;
        d << (l ? ", " : "") << "l=" << l << ": " << found[l] << "/" << 2 * l + 1;
      }
      if (complete >= 0)
        study.checks.push_back({"level " + std::to_string(level) + ": multiplicity 2l+1 for every complete l", match, d.str()});
    }
  };

  study::run_levels(sequence, names, progress, study.rows, prepare, solve, [](SpectrumLevel&, int) {});
  progress.done();
  std::vector<Row>& rows = study.rows;
  fill_orders(rows);
  study.checks.push_back(study::every_run_ok(rows, "every eigensolve converged"));
  result.orders = fitted_orders(rows, "observed order of the eigenvalue error of ", &study.checks);
  if (result.radius > 0 || o.plot.empty()) {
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
  if (o.json) print_json(result.to_json());
  else result.print(std::cout);
  return study.exit_status();
}

}  // namespace dec::cli::harmonic
