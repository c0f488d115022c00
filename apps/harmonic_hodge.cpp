// `dec harmonic hodge` (docs/harmonic.md): the Hodge decomposition of a
// k-form (default a 1-form) into exact + coexact + harmonic parts, each
// computed on its own (dec::solvers::hodge_decomposition), and the
// harmonic forms of every degree with natural boundary conditions
// (absolute cohomology: counts = Betti numbers b_k) and Dirichlet ones
// (relative cohomology H^k(M, ∂M), = b_{n−k} by Lefschetz duality on an
// orientable manifold), each found as the kernel of a Hodge Laplacian whose
// dimension is the exact Betti number (solvers::betti_numbers).
//
// The decomposed form is the de Rham-like sample of a smooth field
// F = (−y + xz, x + y², z + xy): ω(edge) = F(midpoint)·(x1 − x0) for k = 1,
// ω(triangle) = F(centroid)·(area vector) for k = 2 in R³.

#include "harmonic.hpp"
#include "study_runner.hpp"
#include "report.hpp"

#include <dec/error.hpp>
#include <dec/examples.hpp>
#include <dec/geometry.hpp>
#include <dec/inner_product.hpp>
#include <dec/solvers/hodge.hpp>
#include <dec/whitney.hpp>

#include <Eigen/Geometry>

#include <cmath>
#include <optional>
#include <iostream>
#include <sstream>

namespace dec::cli::harmonic {
namespace {

Eigen::Vector3d field(const Eigen::Vector3d& p) {
  const double x = p[0], y = p[1], z = p[2];
  return {-y + x * z, x + y * y, z + x * y};
}

Eigen::Vector3d point(const SimplicialComplex& K, Index v) {
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  for (int c = 0; c < std::min(3, K.ambient_dimension()); ++c) p[c] = K.positions()(v, c);
  return p;
}

Eigen::VectorXd sample_form(const SimplicialComplex& K, int k) {
  const IndexMatrixView s = K.simplices(k);
  Eigen::VectorXd omega(s.rows());
  for (Index i = 0; i < s.rows(); ++i) {
    if (k == 1) {
      const Eigen::Vector3d a = point(K, s(i, 0)), b = point(K, s(i, 1));
      omega[i] = field(0.5 * (a + b)).dot(b - a);
    } else {
      const Eigen::Vector3d a = point(K, s(i, 0)), b = point(K, s(i, 1)), c = point(K, s(i, 2));
      omega[i] = field((a + b + c) / 3).dot(0.5 * (b - a).cross(c - a));
    }
  }
  return omega;
}

// The user's k-form on the input complex: --form (a value per k-simplex,
// in the order of `dec export`'s simplices<k>.txt) or --field (a vector
// per vertex row of the mesh file, N numbers a row: ω(edge) = the mean of
// its ends' vectors · the edge vector, ω(triangle) = the mean of its
// corners' · its area vector, in R³), else the sampled F.
Eigen::VectorXd user_form(const Options& o, const Mesh& mesh, const SimplicialComplex& K, int k) {
  if (!o.form.empty())
    return read_numbers(o.form, K.num_simplices(k), std::to_string(k) + "-form",
                        "for the " + std::to_string(K.num_simplices(k)) + " " + std::to_string(k) + "-simplices of " +
                            mesh.source + " (one a line, in the order of dec export's simplices" +
                            std::to_string(k) + ".txt)");
  if (o.field.empty()) return sample_form(K, k);
  const Index N = K.ambient_dimension(), rows = mesh.vertices.rows();
  if (k == 2 && N != 3) throw InputError("--field: a 2-form from a vector field needs positions in R^3");
  const Eigen::VectorXd flat = read_numbers(o.field, rows * N, "vector field",
                                            "for the " + std::to_string(rows) + " vertices of " + mesh.source + " (" +
                                                std::to_string(N) + " numbers a vertex, in the file's vertex order)");
  const auto F = [&](Index v) { return Eigen::VectorXd(flat.segment(K.input_vertex()[v] * N, N)); };
  const IndexMatrixView s = K.simplices(k);
  Eigen::VectorXd omega(s.rows());
  for (Index i = 0; i < s.rows(); ++i) {
    const Eigen::VectorXd a = K.positions().row(s(i, 0)).transpose(), b = K.positions().row(s(i, 1)).transpose();
    if (k == 1) {
      omega[i] = (0.5 * (F(s(i, 0)) + F(s(i, 1)))).dot(b - a);
    } else {
      const Eigen::Vector3d c = K.positions().row(s(i, 2)).transpose();
      const Eigen::Vector3d area = 0.5 * Eigen::Vector3d(b - a).cross(c - Eigen::Vector3d(a));
      omega[i] = ((F(s(i, 0)) + F(s(i, 1)) + F(s(i, 2))) / 3).dot(area);
    }
  }
  return omega;
}

}  // namespace

namespace {

// One harmonic basis of the table: what harmonic_forms reported, or why it failed.
struct BasisReport {
  int expected = 0;
  std::string error;  // non-empty: it failed, and nothing else is set
  Index count = 0;
  int betti = 0;
  std::string star, method, diagnostic;
  std::optional<double> gap;  // spectral only
  bool reliable = false;
  double closed_residual = 0, coclosed_residual = 0, hodge_laplacian = 0, seconds = 0;

  nlohmann::json to_json() const {
    if (!error.empty()) return {{"error", error}, {"expected", expected}};
    nlohmann::json j{{"count", count},
                     {"expected", expected},
                     {"betti", betti},
                     {"star", star},
                     {"method", method},
                     {"gap", gap ? nlohmann::json(*gap) : nlohmann::json(nullptr)},
                     {"reliable", reliable},
                     {"closed_residual", closed_residual},
                     {"coclosed_residual", coclosed_residual},
                     {"hodge_laplacian", hodge_laplacian},
                     {"seconds", seconds}};
    if (!reliable) j["diagnostic"] = diagnostic;
    return j;
  }
  std::string count_text() const { return error.empty() ? std::to_string(count) : "?"; }
};

struct DegreeReport {
  int degree = 0, betti = 0, relative_betti = 0;
  BasisReport natural, dirichlet;
};

// The decomposition of one solver: the JSON "decomposition" of a level.
struct DecompositionReport {
  std::string solver, star;
  double reconstruction_error = 0;
  double exact_coexact = 0, exact_harmonic = 0, coexact_harmonic = 0;  // orthogonality
  double share_exact = 0, share_coexact = 0, share_harmonic = 0;
  std::vector<double> harmonic_coefficients;

  nlohmann::json to_json() const {
    return {{"solver", solver},
            {"star", star},
            {"reconstruction_error", reconstruction_error},
            {"orthogonality",
             {{"exact_coexact", exact_coexact}, {"exact_harmonic", exact_harmonic}, {"coexact_harmonic", coexact_harmonic}}},
            {"energy_share", {{"exact", share_exact}, {"coexact", share_coexact}, {"harmonic", share_harmonic}}},
            {"harmonic_coefficients", harmonic_coefficients}};
  }
};

struct HodgeLevelReport {
  int level = 0;
  std::string mesh, inner_product, inner_product_summary;
  std::vector<DegreeReport> degrees;
  std::optional<DecompositionReport> decomposition;  // the last solver's that succeeded

  nlohmann::json to_json() const {
    nlohmann::json counts = nlohmann::json::array();
    for (const DegreeReport& d : degrees)
      counts.push_back({{"degree", d.degree},
                        {"betti", d.betti},
                        {"relative_betti", d.relative_betti},
                        {"natural", d.natural.to_json()},
                        {"dirichlet", d.dirichlet.to_json()}});
    return {{"level", level},
            {"mesh", mesh},
            {"inner_product", inner_product},
            {"inner_product_summary", inner_product_summary},
            {"harmonic_forms", counts},
            {"decomposition", decomposition ? decomposition->to_json() : nlohmann::json()}};
  }
};

// The result of a hodge study; JSON and text are its views.
struct HodgeResult {
  study::Study study;
  InnerProduct star = InnerProduct::automatic;
  int degree = 1;
  std::string form;  // what was decomposed, in words
  std::vector<HodgeLevelReport> levels;

  nlohmann::json to_json() const {
    nlohmann::json doc = study.to_json();
    nlohmann::json list = nlohmann::json::array();
    for (const HodgeLevelReport& l : levels) list.push_back(l.to_json());
    doc["star"] = dec::to_string(star);
    doc["degree"] = degree;
    doc["levels"] = list;
    return doc;
  }

  void print(std::ostream& out) const {
    out << "dec harmonic hodge: " << degree << "-form of " << form << " = exact + coexact + harmonic; star "
        << dec::to_string(star) << "\n";
    if (!levels.empty()) out << "  inner product: " << levels.back().inner_product_summary << "\n";
    study.print_runs(out, "recon_err");
    for (const HodgeLevelReport& l : levels) {
      out << "  level " << l.level << ", harmonic forms by degree (natural | dirichlet):";
      for (const DegreeReport& d : l.degrees)
        out << "  " << d.degree << ": " << d.natural.count_text() << " | " << d.dirichlet.count_text();
      out << "\n";
    }
    study.print_checks(out);
  }
};

// What the decompositions of one level share.
struct HodgeLevel {
  HodgeLevel(const Mesh& m, const SimplicialComplex& K, InnerProduct kind, int degree)
      : mesh(m), input(K), D(K, kind, {degree}) {}
  Row row;
  Mesh mesh;
  SimplicialComplex input;
  Discretization D;
  std::optional<solvers::HarmonicForms> decomposed_basis;  // natural, degree o.degree: the decomposition reuses it
  Eigen::MatrixXd dirichlet_basis;                         // dirichlet, degree o.degree: for -o
  Eigen::VectorXd omega;
  InnerProduct used = InnerProduct::diagonal;
  SparseMatrix W;
  std::vector<io::Field> fields;  // the first decomposition's, on the user's mesh: for -o
};

}  // namespace

int run_hodge(const Options& o) {
  const bool from_file = !o.input.path.empty();
  std::optional<Mesh> file_mesh;
  if (from_file) file_mesh = load_mesh(o.input, o.json);
  const int levels = 1 + (o.refine >= 0 ? o.refine : (from_file ? 0 : 2));  // as mesh_sequence counts them
  const std::vector<std::string> names = solver_names(o, {"cg", "spqr"});
  for (const std::string& s : names)
    if (s != "automatic" && s != "cg" && s != "spqr")
      throw InputError("hodge: --solver " + s + ": the decomposition's normal equations are singular (consistent): "
                       "use cg, spqr or automatic");
  if (o.degree != 1 && o.degree != 2) throw InputError("hodge: --degree must be 1 or 2 (the sampled field F)");
  if (!o.field.empty() && !o.form.empty()) throw InputError("hodge: --field and --form are two ways to give the form: one only");
  if ((!o.field.empty() || !o.form.empty()) && (!from_file || levels > 1))
    throw InputError(std::string("hodge: ") + (o.field.empty() ? "--form" : "--field") +
                     " holds values of the mesh file as read: it needs MESH, and no --refine");
  // The kind each degree's W_k is built from on the discretization's
  // geometry: automatic resolves per degree and boundary condition (the
  // diagonal star where positive on the unknowns, else the Whitney mass).
  // (intrinsic: the discretization is the intrinsic triangulation, whose
  // diagonal stars are used.)
  const InnerProduct star = o.star == InnerProduct::intrinsic ? InnerProduct::diagonal : o.star;
  // The built-in torus is n × n/2 quads: torus_surface_staggered needs n/2
  // even and at least 4 (refinement doubles both, which keeps that).
  if (!from_file && o.n > 0 && (o.n < 8 || (o.n / 2) % 2 != 0))
    throw InputError("hodge: --n " + std::to_string(o.n) +
                     ": the built-in torus is n × n/2 quads, which needs n ≥ 8 and n/2 even (8, 9, 12, 13, 16, ...)");

  // An explicit projection applies to degrees 0, 1 and n only: the
  // others then take the spectrum, as automatic does.
  const solvers::HarmonicMethod requested = solvers::harmonic_method_from_name(o.harmonic_method);

  HodgeResult result;
  result.star = o.star;
  result.degree = o.degree;
  result.form = !o.form.empty()    ? "--form " + o.form
                : !o.field.empty() ? "--field " + o.field
                                   : std::string("F = (-y + xz, x + y^2, z + xy)");
  study::Study& study = result.study;
  study.command = "harmonic";
  study.problem = "hodge";
  if (file_mesh) study.input = describe_input(o.input, *file_mesh);
  const study::MeshSequence sequence = mesh_sequence(o, std::move(file_mesh), from_file ? 0 : 2, [&](int level) {
    const int m = (o.n > 0 ? o.n : 24) << level;
    return torus_surface_staggered(m, m / 2);
  }, {o.n > 0 ? o.n : 24, {2.0 * (o.n > 0 ? o.n : 24) * ((o.n > 0 ? o.n : 24) / 2), 2}}, resources::Work::solve);
  std::vector<Check>& checks = study.checks;
  Progress progress("hodge", levels * (static_cast<int>(names.size()) + 1), show_progress(o));

  const auto prepare = [&](int level, const Mesh& mesh) {
    const auto start = std::chrono::steady_clock::now();
    SimplicialComplex input = mesh.complex();
    const int n = input.dimension();
    if (o.degree > n) throw InputError("hodge: --degree " + std::to_string(o.degree) + " on a " + std::to_string(n) + "-dimensional mesh");
    if (level == 0) check_output(o, n);
    if (input.ambient_dimension() > 3 || (o.degree == 2 && input.ambient_dimension() != 3))
      throw InputError("hodge: the sampled field needs positions in R^3 (or R^2 for 1-forms)");
    // On a surface whose stars are not positive, automatic computes on its
    // intrinsic Delaunay triangulation (the same surface, so the same Betti
    // numbers); ω moves there by the Whitney transfer.
    HodgeLevel L(mesh, input, o.star, o.degree);
    const Discretization& D = L.D;
    const SimplicialComplex& K = D.complex();
    const Geometry& G = D.geometry();
    const double build = seconds_since(start);

    // Harmonic forms of every degree, both boundary conditions. Their
    // number is the exact Betti number by construction (no tolerance), so
    // what is checked is what could fail: that the spectrum separates the
    // kernel (reliable), that the forms are closed and co-closed, and —
    // where it holds, on an orientable manifold with boundary — Lefschetz
    // duality between the two exact counts.
    progress.step(mesh.source + ": harmonic forms of every degree");
    const std::vector<int> betti = solvers::betti_numbers(K, solvers::BoundaryCondition::natural);
    const std::vector<int> relative = solvers::betti_numbers(K, solvers::BoundaryCondition::dirichlet);
    const bool has_boundary = K.boundary_simplices(n - 1).size() > 0;
    const OrientationReport& orientation = K.orientation();
    const bool manifold = orientation.pseudomanifold && orientation.non_manifold_vertices == 0;
    HodgeLevelReport report;
    report.level = level;
    report.mesh = mesh.source;
    report.inner_product = D.name();
    report.inner_product_summary = D.summary();
    std::ostringstream natural, dirichlet, unreliable;
    bool all_reliable = true, solved = true;
    int spectral = 0, projected = 0;  // bases by method
    double worst_residual = 0;
    for (int k = 0; k <= n; ++k) {
      const solvers::HarmonicMethod method =
          requested == solvers::HarmonicMethod::projection && !(k == 0 || k == 1 || k == n)
              ? solvers::HarmonicMethod::spectral
              : requested;
      DegreeReport entry;
      entry.degree = k;
      entry.betti = betti[k];
      entry.relative_betti = relative[k];
      for (const auto bc : {solvers::BoundaryCondition::natural, solvers::BoundaryCondition::dirichlet}) {
        solvers::HarmonicOptions h;
        h.boundary = bc;
        h.star = star;
        h.method = method;
        const bool is_natural = bc == solvers::BoundaryCondition::natural;
        BasisReport& basis = is_natural ? entry.natural : entry.dirichlet;
        basis.expected = is_natural ? betti[k] : relative[k];
        try {
          solvers::HarmonicForms f = solvers::harmonic_forms(G, k, h);
          worst_residual = std::max({worst_residual, f.closed_residual, f.coclosed_residual});
          basis.count = f.count();
          basis.betti = f.betti;
          basis.star = dec::to_string(f.star);
          basis.method = solvers::to_string(f.method);
          if (f.method == solvers::HarmonicMethod::spectral) basis.gap = f.gap;
          basis.reliable = f.reliable;
          basis.closed_residual = f.closed_residual;
          basis.coclosed_residual = f.coclosed_residual;
          basis.hodge_laplacian = f.hodge_laplacian;
          basis.seconds = f.seconds;
          ++(f.method == solvers::HarmonicMethod::spectral ? spectral : projected);
          if (!f.reliable) {
            basis.diagnostic = f.diagnostic;
            unreliable << (all_reliable ? "" : "; ") << k << "-forms (" << to_string(bc) << "): " << f.diagnostic;
            all_reliable = false;
          }
          (is_natural ? natural : dirichlet) << (k ? "," : "") << f.count();
          if (!is_natural && k == o.degree && !o.output.empty()) L.dirichlet_basis = f.forms;
          if (is_natural && k == o.degree) L.decomposed_basis = std::move(f);
        } catch (const std::exception& e) {
          basis.error = e.what();
          (is_natural ? natural : dirichlet) << (k ? "," : "") << "?";
          solved = false;
          checks.push_back({"level " + std::to_string(level) + ": harmonic " + std::to_string(k) + "-forms (" +
                                to_string(bc) + ")",
                            false, e.what()});
        }
      }
      report.degrees.push_back(entry);
    }
    result.levels.push_back(std::move(report));
    const std::string prefix = "level " + std::to_string(level) + ": ";
    std::ostringstream residuals;
    residuals << "counts (natural " << natural.str() << " | dirichlet " << dirichlet.str()
              << ") from the exact Betti numbers; largest closed/co-closed residual " << worst_residual;
    checks.push_back({prefix + "harmonic forms of every degree are closed and co-closed (<= 1e-8)",
                      solved && worst_residual <= 1e-8, residuals.str()});
    std::ostringstream methods;
    methods << spectral << " bases spectral (gap to the rest of the spectrum <= 1e-8), " << projected
            << " projected cocycle representatives (residual <= 1e-8)";
    checks.push_back({prefix + "every harmonic basis is reliable", solved && all_reliable,
                      all_reliable ? methods.str() : unreliable.str()});
    // Lefschetz: dim H^k(M, ∂M) = b_{n−k} on a compact orientable manifold;
    // not a property of non-manifolds or non-orientable ones (a Möbius band
    // has 0, 0, 0 against 1, 1, 0), where it is reported and not checked.
    std::ostringstream duality;
    bool dual = true;
    for (int k = 0; k <= n; ++k) {
      dual = dual && relative[k] == (has_boundary ? betti[n - k] : betti[k]);
      duality << (k ? "," : "") << relative[k];
    }
    duality << " against " << (has_boundary ? "b_{n-k} = " : "b_k = ");
    for (int k = 0; k <= n; ++k) duality << (k ? "," : "") << (has_boundary ? betti[n - k] : betti[k]);
    if (manifold && orientation.orientable)
      checks.push_back({prefix + "relative Betti numbers satisfy Lefschetz duality (orientable manifold)", dual,
                        duality.str()});
    else
      checks.push_back({prefix + "relative Betti numbers satisfy Lefschetz duality: not applicable (" +
                            std::string(!manifold ? "not a manifold" : "not orientable") + ")",
                        true, duality.str(), false});

    // The decomposition, once per solver, on the discretization's complex.
    L.omega = D.transfer(o.degree, user_form(o, mesh, input, o.degree));
    L.used = solvers::resolve_star(G, o.degree, star, solvers::BoundaryCondition::natural);
    L.W = mass_matrix(G, o.degree, L.used);
    L.row = study.add_level(level, mesh, K, K.num_simplices(o.degree), build);
    return L;
  };

  const auto solve = [&](HodgeLevel& L, const std::string& name, Row& row) {
    const Discretization& D = L.D;
    const int n = D.complex().dimension();
    try {
      solvers::HodgeOptions options;
      options.star = star;
      options.method = requested == solvers::HarmonicMethod::projection && !(o.degree == 1 || o.degree == n)
                           ? solvers::HarmonicMethod::spectral
                           : requested;
      if (name != "automatic") options.solver.method = solvers::method_from_name(name);
      // The basis of the table above, not computed twice (its Lanczos run is
      // most of a large surface's decomposition).
      const solvers::HodgeDecomposition d =
          L.decomposed_basis ? solvers::hodge_decomposition(D.geometry(), o.degree, L.omega, *L.decomposed_basis, options)
                             : solvers::hodge_decomposition(D.geometry(), o.degree, L.omega, options);
      row.factor_s = d.harmonic_basis.seconds;
      row.solve_s = L.decomposed_basis ? d.seconds : d.seconds - d.harmonic_basis.seconds;
      const double orthogonality = std::max({d.orthogonality_exact_coexact, d.orthogonality_exact_harmonic,
                                             d.orthogonality_coexact_harmonic});
      row.error_l2 = row.relative_l2 = d.reconstruction_error;
      row.error_max = row.relative_max = orthogonality;
      row.iterations = d.exact_solve.iterations + d.coexact_solve.iterations;
      // A right-hand side at round-off level is not solved (its part is 0):
      // its report says 0 iterations and residual 1, which is no failure.
      const auto residual = [](const solvers::SolveReport& r) {
        return r.iterations == 0 && r.relative_residual == 1 ? 0.0 : r.relative_residual;
      };
      row.residual = std::max(residual(d.exact_solve), residual(d.coexact_solve));
      row.residual_history = d.exact_solve.residual_history;  // then the coexact part's
      const std::vector<double>& coexact_history = d.coexact_solve.residual_history;
      row.residual_history.insert(row.residual_history.end(), coexact_history.begin(), coexact_history.end());
      // ‖part‖²_W / ‖ω‖²_W: the parts are W-orthogonal, so the shares sum to 1.
      const double total = L.omega.dot(L.W * L.omega);
      const auto share = [&](const Eigen::VectorXd& part) { return total > 0 ? part.dot(L.W * part) / total : 0.0; };
      std::ostringstream note;
      note << "energy shares exact " << share(d.exact) << ", coexact " << share(d.coexact) << ", harmonic "
           << share(d.harmonic) << " (" << d.harmonic_basis.count() << " harmonic forms, W = "
           << (L.used == InnerProduct::galerkin ? "Whitney mass" : "diagonal star") << ")";
      row.note = note.str();
      result.levels.back().decomposition = DecompositionReport{
          name,
          dec::to_string(L.used),
          d.reconstruction_error,
          d.orthogonality_exact_coexact,
          d.orthogonality_exact_harmonic,
          d.orthogonality_coexact_harmonic,
          share(d.exact),
          share(d.coexact),
          share(d.harmonic),
          std::vector<double>(d.harmonic_coefficients.data(),
                              d.harmonic_coefficients.data() + d.harmonic_coefficients.size())};
      if (L.fields.empty() && row.level == levels - 1 && !o.output.empty()) {
        // Everything back on the input complex (intrinsic: by the reverse
        // Whitney transfer; the identity otherwise).
        const int k = o.degree;
        const auto back = [&](int degree, const Eigen::VectorXd& x) { return D.to_input(degree, x); };
        L.fields = {{"omega", k, back(k, L.omega)},     {"exact", k, back(k, d.exact)},
                    {"coexact", k, back(k, d.coexact)}, {"harmonic", k, back(k, d.harmonic)},
                    {"potential", k - 1, back(k - 1, d.potential)}};
        // The copotential b (coexact = W⁻¹ d_kᵀ b) is no cochain the
        // transfer keeps that relation for: written on the input's own
        // complex only.
        if (k < n && !D.intrinsic()) L.fields.push_back({"copotential", k + 1, d.copotential});
        for (Index j = 0; j < d.harmonic_basis.count(); ++j)
          L.fields.push_back({"harmonic_natural_" + std::to_string(j), k, back(k, d.harmonic_basis.forms.col(j))});
        for (Index j = 0; j < L.dirichlet_basis.cols(); ++j)
          L.fields.push_back({"harmonic_dirichlet_" + std::to_string(j), k, back(k, L.dirichlet_basis.col(j))});
      }
    } catch (const InputError& e) {
      row.status = "refused";
      row.note = e.what();
    }
  };

  const auto finish = [&](HodgeLevel& L, int) {
    if (!L.fields.empty()) study.output = write_output(o, L.mesh, L.input, L.fields);
  };

  study::run_levels(sequence, names, progress, study.rows, prepare, solve, finish);
  progress.done();

  bool all_ok = true, any_decomposition = false;
  double worst_reconstruction = 0, worst_orthogonality = 0;
  for (const Row& r : study.rows) {
    if (r.status == "skipped") continue;
    any_decomposition = true;
    all_ok = all_ok && r.status == "ok";
    if (r.status != "ok") continue;
    worst_reconstruction = std::max(worst_reconstruction, r.relative_l2);
    worst_orthogonality = std::max(worst_orthogonality, r.relative_max);
  }
  std::ostringstream d;
  d << "largest reconstruction error " << worst_reconstruction << ", largest |<x,y>|/|w|^2 " << worst_orthogonality;
  if (any_decomposition)
    checks.push_back({"decomposition reconstructs the form and its parts are orthogonal (<= 1e-8)",
                      all_ok && worst_reconstruction <= 1e-8 && worst_orthogonality <= 1e-8, d.str()});
  write_outputs(o, "hodge", study.rows, "reconstruction error");
  if (o.json) print_json(result.to_json());
  else result.print(std::cout);
  return study.exit_status();
}

}  // namespace dec::cli::harmonic
