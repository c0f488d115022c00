// `dec harmonic poisson` and `dec harmonic laplace` (docs/harmonic.md).
//
// Poisson: −∇²u = f as the DEC system d0ᵀ ⋆1 d0 u = ⋆0 f (Δ0 = δ1 d0 =
// −∇², positive; DEC paper §6), u = g on every boundary vertex, by
// elimination. The default manufactured solution, on the mesh's bounding
// box mapped to [0,1]^N axis by axis (ξ), is
//     u = e^{ξ1} sin(πξ2) (ξ3 − ξ3²)     (N = 3),   e^{ξ1} sin(πξ2)   (N = 2),
// not an eigenfunction of the discrete operator (sin πx sin πy sin πz is
// one on the boxes, and makes CG stop after one step), with the consistent
// load f = −Σ_i ∂²u/∂ξ_i² / L_i². Because the solution lives on the
// normalised box, a mesh scaled or translated has the same relative errors.
//
// Laplace: the same operator with f = 0 and u = value on boundary parts
// chosen by the mesh's labels or by a coordinate rule; natural (zero-flux)
// conditions elsewhere. A layered coefficient κ enters as the weighted
// star ⋆1^κ (Geometry::weighted_hodge_star).
//
// --star galerkin replaces ⋆1 by the Whitney mass matrix M1 (then
// d0ᵀ M1 d0 is the P1 stiffness) and ⋆0 f by M0 f; --star automatic (the
// default) keeps the diagonal stars where they are positive, and on a
// surface whose stars are not uses its intrinsic Delaunay triangulation
// (inner_product.hpp). On a curved surface, where the manufactured solution
// does not apply, the default problem is −∇²u = 1 with u = 0 on the boundary.

#include "boundary_parts.hpp"
#include "harmonic.hpp"
#include "report.hpp"
#include "study_runner.hpp"

#include <dec/error.hpp>
#include <dec/geometry.hpp>
#include <dec/solvers/dirichlet.hpp>
#include <dec/inner_product.hpp>
#include <dec/whitney.hpp>
#ifdef DEC_CLI_PETSC
#include <dec/petsc.hpp>
#endif

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>

namespace dec::cli::harmonic {
namespace {

constexpr double pi = 3.14159265358979323846;

struct Manufactured {
  const Box& box;
  int dimension;
  double u(const PositionMatrix& P, Index v) const {
    const double x = box.xi(P, v, 0), y = box.xi(P, v, 1);
    const double base = std::exp(x) * std::sin(pi * y);
    return dimension == 3 ? base * (box.xi(P, v, 2) - std::pow(box.xi(P, v, 2), 2)) : base;
  }
  double f(const PositionMatrix& P, Index v) const {
    const double x = box.xi(P, v, 0), y = box.xi(P, v, 1);
    const double base = std::exp(x) * std::sin(pi * y);
    const double L1 = box.extent[box.axes[0]], L2 = box.extent[box.axes[1]];
    if (dimension == 2) return -base / (L1 * L1) + pi * pi * base / (L2 * L2);
    const double z = box.xi(P, v, 2), L3 = box.extent[box.axes[2]];
    const double U = base * (z - z * z);
    return -U / (L1 * L1) + pi * pi * U / (L2 * L2) + 2 * base / (L3 * L3);
  }
};

// One value per vertex row of the mesh file, whitespace separated.
Eigen::VectorXd read_values(const std::string& path, const Mesh& mesh, const std::string& what) {
  return read_numbers(path, mesh.vertices.rows(), what,
                      "for the " + std::to_string(mesh.vertices.rows()) + " vertices of " + mesh.source +
                          " (one value per vertex, in the file's vertex order)");
}

// Barycentric lumped volumes (1/(n+1)) Σ_{t ∋ v} |t|: positive on every
// mesh, so the vertex L² norm is the same for both stars.
Eigen::VectorXd lumped_volumes(const Geometry& G) {
  const SimplicialComplex& K = G.complex();
  const int n = K.dimension();
  const Eigen::VectorXd& vol = G.volume(n);
  Eigen::VectorXd w = Eigen::VectorXd::Zero(K.num_vertices());
  const IndexMatrixView top = K.simplices(n);
  for (Index t = 0; t < top.rows(); ++t)
    for (int i = 0; i <= n; ++i) w[top(t, i)] += vol[t] / (n + 1);
  return w;
}

// The PETSc solvers of dec::petsc (docs/petsc.md): CG with hypre's
// BoomerAMG or with Jacobi, on every rank of an mpirun.
bool is_petsc(const std::string& name) { return name == "petsc-amg" || name == "petsc-jacobi"; }

solvers::SolverOptions solver_options(const std::string& name) {
  solvers::SolverOptions s;
  if (is_petsc(name)) {
#ifdef DEC_CLI_PETSC
    return s;
#else
    throw InputError("--solver " + name + ": this dec was built without the PETSc component (petsc-dev)");
#endif
  }
  if (name == "cg-ic") {
    s.method = solvers::Method::cg;
    s.preconditioner = solvers::Preconditioner::incomplete_cholesky;
    return s;
  }
  try {
    s.method = solvers::method_from_name(name);
  } catch (const InputError&) {
    throw InputError("--solver " + name +
                     ": unknown solver (automatic, cholmod, umfpack, cg, cg-ic, ldlt, spqr, or all for each of them)");
  }
  return s;
}

// Every top simplex lies on one side of the layers' interface (the plane
// ζ = ½ of the normalised last axis), vertices on the plane allowed: then
// the piecewise-linear solution is in the discrete space.
bool layers_aligned(const SimplicialComplex& K, const Box& box) {
  const IndexMatrixView top = K.simplices(K.dimension());
  const int axis = box.axes.back();
  const double tolerance = 1e-12;
  for (Index t = 0; t < top.rows(); ++t) {
    bool below = false, above = false;
    for (Index i = 0; i < top.cols(); ++i) {
      const double z = (K.positions()(top(t, i), axis) - box.lower[axis]) / box.extent[axis] - 0.5;
      below = below || z < -tolerance;
      above = above || z > tolerance;
    }
    if (below && above) return false;
  }
  return true;
}

// Poisson with the manufactured solution on one built-in box, automatic
// solver: relative vertex L² error and the seconds of build + factor + solve.
struct BoxSolve {
  double relative_l2 = 0, seconds = 0, residual = 0;
  std::string method;
  Index unknowns = 0;
};

BoxSolve solve_box(int n, CubeSplit split) {
  const auto start = std::chrono::steady_clock::now();
  const Mesh mesh = box(n, split);
  const SimplicialComplex K = mesh.complex();
  const Geometry G(K);
  const Box bbox(K.positions());
  const Manufactured m{bbox, 3};
  Eigen::VectorXd u(K.num_vertices()), f(K.num_vertices());
  for (Index v = 0; v < K.num_vertices(); ++v) u[v] = m.u(K.positions(), v), f[v] = m.f(K.positions(), v);
  std::vector<Index> constrained;
  for (Index v = 0; v < K.num_vertices(); ++v)
    if (K.on_boundary(0)[v]) constrained.push_back(v);
  Eigen::VectorXd g(static_cast<Index>(constrained.size()));
  for (std::size_t i = 0; i < constrained.size(); ++i) g[i] = u[constrained[i]];
  solvers::DirichletProblem problem(G.weak_laplacian(0), constrained);
  const Eigen::VectorXd x = problem.solve(G.hodge_star(0).cwiseProduct(f), g);
  BoxSolve r;
  r.seconds = seconds_since(start);
  const Eigen::VectorXd w = lumped_volumes(G);
  r.relative_l2 = std::sqrt((x - u).cwiseAbs2().dot(w) / u.cwiseAbs2().dot(w));
  r.residual = problem.report().relative_residual;
  r.method = solvers::to_string(problem.report().method);
  r.unknowns = problem.report().rows;
  return r;
}

}  // namespace

Check demo_poisson(int n, CubeSplit split, nlohmann::json& json) {
  // Below 4 cubes per side (one unknown at n = 2) the error is not yet
  // O(h²): the order would say nothing.
  n = std::max(n, 4);
  const BoxSolve coarse = solve_box(n, split), fine = solve_box(2 * n, split);
  const double order = std::log2(coarse.relative_l2 / fine.relative_l2);
  std::ostringstream d;
  d << "u = e^x sin(pi y)(z - z^2): relative L2 error " << coarse.relative_l2 << " on n = " << n << " ("
    << coarse.unknowns << " unknowns, " << coarse.method << ", " << coarse.seconds << " s), " << fine.relative_l2
    << " on n = " << 2 * n << " (" << fine.unknowns << " unknowns, " << fine.method << ", " << fine.seconds
    << " s): order " << order;
  const auto run = [](const BoxSolve& r, int size) {
    return nlohmann::json{{"n", size},           {"unknowns", r.unknowns},   {"solver", r.method},
                          {"relative_l2", r.relative_l2}, {"seconds", r.seconds}, {"residual", r.residual}};
  };
  json = {{"problem", "poisson"}, {"runs", {run(coarse, n), run(fine, 2 * n)}}, {"order_l2", order}};
  return {"Poisson -lap u = f converges at order 2 (>= 1.8) on the box and its refinement",
          order >= 1.8 && coarse.residual <= 1e-8 && fine.residual <= 1e-8, d.str()};
}

namespace {

// What every solver of one level shares: the system, its data, and the
// exact solution when one is known.
struct PoissonLevel {
  PoissonLevel(const Mesh& m, const SimplicialComplex& K, InnerProduct kind)
      : mesh(m), input(K), D(K, kind, {0}, {1}) {}
  Row row;  // what each run of the level starts from
  Mesh mesh;
  SimplicialComplex input;  // mesh.complex(): fields go back to it
  Discretization D;         // the complex solved on: the input's, or its intrinsic Delaunay triangulation
  SparseMatrix A;
  std::vector<Index> constrained;
  Eigen::VectorXd g, b, weights;
  std::optional<Eigen::VectorXd> exact;
  bool closed = false, curved_default = false;
  std::optional<Eigen::VectorXd> first_solution;  // of the first solver that succeeded: for -o
};

struct InnerProductUse {
  int level = 0;
  std::string name, summary;
};

// The result of a poisson or laplace study; JSON and text are its views.
struct PoissonResult {
  study::Study study;
  bool laplace = false;
  std::string solution;  // the problem solved, in words
  InnerProduct star = InnerProduct::automatic;
  std::string coefficient = "none";
  double contrast = 0;
  std::vector<InnerProductUse> inner_products;
  study::Orders orders;

  nlohmann::json to_json() const {
    nlohmann::json doc = study.to_json();
    nlohmann::json uses = nlohmann::json::array();
    for (const InnerProductUse& u : inner_products)
      uses.push_back({{"level", u.level}, {"inner_product", u.name}, {"summary", u.summary}});
    doc["star"] = dec::to_string(star);
    doc["coefficient"] = coefficient;
    doc["inner_products"] = uses;
    doc["solution"] = solution;
    doc["order_l2"] = study::to_json(orders);
    if (coefficient == "layered") doc["contrast"] = contrast;
    return doc;
  }

  void print(std::ostream& out) const {
    out << "dec harmonic " << study.problem << ": " << (laplace ? "div(k grad u) = 0" : "-lap u = f") << ", "
        << solution << "; star " << dec::to_string(star);
    if (coefficient == "layered") out << ", layered coefficient, contrast " << contrast;
    out << "\n";
    if (!inner_products.empty()) out << "  inner product: " << inner_products.back().summary << "\n";
    study.print_runs(out, "rel_L2");
    if (!laplace)
      for (const auto& [solver, order] : orders)
        if (order) out << "  fitted L2 order, " << solver << ": " << *order << "\n";
    study.print_checks(out);
  }
};

}  // namespace

int run_poisson(const Options& o, bool laplace) {
  const std::string problem = laplace ? "laplace" : "poisson";
  const bool from_file = !o.input.path.empty();
  std::optional<Mesh> file_mesh;
  if (from_file) file_mesh = load_mesh(o.input, o.json);
  const int refine_default = from_file || laplace ? 0 : 3;
  const bool files = o.source != "manufactured" || o.boundary_data != "manufactured";
  if (files && (o.refine >= 0 ? o.refine : refine_default) > 0)
    throw InputError("--source/--boundary-data files hold values of the mesh as read: not with --refine");
  const std::vector<std::string> names = solver_names(o, {"cholmod", "umfpack", "cg", "cg-ic", "ldlt", "spqr"}, "petsc-amg");
  for (const std::string& s : names) solver_options(s);  // unknown names fail before any work
  const bool default_laplace = laplace && o.dirichlet.empty() && !from_file;
  if (laplace && o.dirichlet.empty() && from_file) {
    const SimplicialComplex K = file_mesh->complex();
    throw InputError("laplace on " + o.input.path +
                     " needs --dirichlet PART=VALUE (" + part_kinds() + "); its boundary labels: " +
                     label_summary(*file_mesh, K.dimension()));
  }
  if (o.coefficient != "none" && o.coefficient != "layered") throw InputError("--coefficient must be none or layered");
  if (!(o.contrast > 0) || !std::isfinite(o.contrast)) throw InputError("--contrast must be positive and finite");

  PoissonResult result;
  result.laplace = laplace;
  result.star = o.star;
  result.coefficient = o.coefficient;
  result.contrast = o.contrast;
  study::Study& study = result.study;
  study.command = "harmonic";
  study.problem = problem;
  if (file_mesh) study.input = describe_input(o.input, *file_mesh);
  const study::MeshSequence sequence =
      mesh_sequence(o, std::move(file_mesh), refine_default, [&](int level) { return box((o.n > 0 ? o.n : 4) << level, parse_cube_split(o.split)); },
                    {o.n > 0 ? o.n : 4, {6 * std::pow(o.n > 0 ? o.n : 4, 3.0), 3}}, resources::Work::solve);
  bool aligned = true;     // every mesh aligned with the layers (when layered)
  bool curved_run = false;
  double max_principle_low = 0;  // min u / max u over the curved default's solves (−∇²u = 1, u = 0 on ∂)
  Progress progress(problem, sequence.levels() * static_cast<int>(names.size()), show_progress(o));

  const auto prepare = [&](int level, const Mesh& mesh) {
    const auto start = std::chrono::steady_clock::now();
    SimplicialComplex input = mesh.complex();
    const int n = input.dimension();
    if (n < 1) throw InputError(mesh.source + ": a " + problem + " problem needs edges");
    if (level == 0) check_output(o, n), check_render(o, n);
    // The inner product (inner_product.hpp): ⋆0 is a mass, ⋆1 only a
    // stiffness weight. K is the complex solved on: the input's, or its
    // intrinsic Delaunay triangulation (the input's vertices first, then
    // boundary split vertices), with the same positions.
    PoissonLevel L(mesh, input, o.star);
    const Discretization& D = L.D;
    const SimplicialComplex& K = D.complex();
    const Geometry& G = D.geometry();
    const Box box(K.positions());
    // A curved surface has no manufactured solution here: by default it
    // solves −∇²u = 1 with u = 0 on the boundary instead (no exact solution;
    // the discrete maximum principle u ≥ 0 is checked).
    // A closed surface (no boundary): the mean-zero problem −∇²u = f − f̄,
    // ∫u = 0, instead of Dirichlet data it has nowhere to put.
    const bool closed = L.closed = !laplace && K.boundary_simplices(n - 1).size() == 0;
    const bool curved_default = L.curved_default =
        !laplace && !closed && !files && box.axes.size() != static_cast<std::size_t>(n);
    const std::string source = curved_default ? "one" : o.source, boundary_data = curved_default ? "zero" : o.boundary_data;
    const bool value_files = source != "manufactured" || boundary_data != "manufactured";

    // Material: κ = 1 below the middle of the box in its last axis,
    // `contrast` above (layers aligned with the built-in boxes' planes).
    Eigen::VectorXd kappa;  // empty: none
    if (o.coefficient == "layered") {
      kappa = Eigen::VectorXd::Ones(K.num_top_simplices());
      const IndexMatrixView top = K.simplices(n);
      const int axis = box.axes.back();
      for (Index t = 0; t < top.rows(); ++t) {
        double c = 0;
        for (int i = 0; i <= n; ++i) c += K.positions()(top(t, i), axis) / (n + 1);
        if ((c - box.lower[axis]) / box.extent[axis] > 0.5) kappa[t] = o.contrast;
      }
    }
    // A = d0ᵀ W1^κ d0 (the P1 stiffness for the Whitney mass, assembled
    // directly when there is no material: the same matrix, fewer products).
    const SparseMatrix d0 = K.coboundary(0);
    L.A = D.galerkin(1) && !kappa.size() ? p1_stiffness(G) : SparseMatrix(d0.transpose() * D.mass_matrix(1, kappa) * d0);
    if (!D.galerkin(0)) {
      const NonPositiveEntries bad = nonpositive_star_entries(G, 0);
      if (bad.count > 0) {
        std::ostringstream message;
        message << mesh.source << ": the diagonal star ⋆0 (--star " << to_string(o.star) << ") has " << bad.count
                << " zero or negative entries, e.g. " << G.hodge_star(0)[bad.example] << " at "
                << K.describe(0, bad.example) << ", so ⋆0 f is no load of a mass: use --star automatic (or intrinsic, galerkin)";
        throw InputError(message.str());
      }
    }
    const SparseMatrix W0 = D.mass_matrix(0);
    // A value per vertex of the file, on K (split vertices interpolate).
    const auto per_vertex = [&](const std::string& spec, const std::string& what) {
      if (spec == "zero") return Eigen::VectorXd(Eigen::VectorXd::Zero(K.num_vertices()));
      if (spec == "one") return Eigen::VectorXd(Eigen::VectorXd::Ones(K.num_vertices()));
      const Eigen::VectorXd rows = [&] {
        try {
          return read_values(spec, mesh, what);
        } catch (const FileError& e) {  // no such file: name the option and what else it takes
          if (std::filesystem::exists(spec)) throw;
          throw FileError((what == "source" ? "--source " : "--boundary-data ") + spec +
                          ": neither manufactured, zero, one nor a file of values (" + e.what() + ")");
        }
      }();
      Eigen::VectorXd out(input.num_vertices());
      for (Index v = 0; v < input.num_vertices(); ++v) out[v] = rows[input.input_vertex()[v]];
      return D.transfer(0, out);
    };

    // Boundary vertices, data, load, and the exact solution when known.
    std::vector<Index>& constrained = L.constrained;
    Eigen::VectorXd& g = L.g;
    L.b = Eigen::VectorXd::Zero(K.num_vertices());
    std::optional<Eigen::VectorXd>& exact = L.exact;
    if (closed) {
      const Components parts = K.vertex_components();
      if (parts.count != 1)
        throw InputError(mesh.source + ": a closed mesh of " + std::to_string(parts.count) +
                         " connected components: poisson on a closed surface solves the mean-zero problem of one "
                         "connected surface (its kernel is the constants); pick one (--component N, numbered as dec "
                         "harmonic laplace's component:N) or give it a boundary");
      if (o.boundary_data != "manufactured")
        throw InputError(mesh.source + ": --boundary-data: the mesh is closed (no boundary vertex to put u = g on); "
                                       "it solves the mean-zero problem instead");
      // By default f = the last coordinate ζ; on a sphere centred at the
      // origin ζ is a degree-1 spherical harmonic, −Δ_S ζ = 2ζ/r², so
      // u = r² ζ / 2 (mean zero) is the exact solution.
      const int axis = static_cast<int>(K.positions().cols()) - 1;
      const Eigen::VectorXd f =
          o.source == "manufactured" ? Eigen::VectorXd(K.positions().col(axis)) : per_vertex(o.source, "source");
      L.b = W0 * f;
      const double r = sphere_radius(K);
      const bool sphere = o.source == "manufactured" && r > 0;
      if (sphere) exact = 0.5 * r * r * K.positions().col(axis);
      result.solution = "closed surface: -lap u = f - mean(f) with mean(u) = 0, f = " +
                        std::string(o.source == "manufactured" ? "the last coordinate" : "--source " + o.source) +
                        (sphere ? "; on this sphere u = r^2 z / 2 exactly" : ": no exact solution");
    } else if (!laplace) {
      if (box.axes.size() != static_cast<std::size_t>(n) && !value_files)
        throw InputError(mesh.source + ": the manufactured solution needs a flat mesh (a " + std::to_string(n) +
                         "-dimensional mesh spanning " + std::to_string(box.axes.size()) +
                         " axes is curved): give --source FILE and --boundary-data FILE");
      if (n != 2 && n != 3 && !value_files) throw InputError(mesh.source + ": the manufactured solution is for 2D and 3D meshes");
      const auto& on_boundary = K.on_boundary(0);
      for (Index v = 0; v < K.num_vertices(); ++v)
        if (on_boundary[v]) constrained.push_back(v);
      if (constrained.empty())
        throw InputError(mesh.source + ": the mesh has no boundary, and poisson puts Dirichlet data u = g on every "
                                       "boundary vertex (a closed surface has none)");
      // Every component needs a boundary vertex, or its problem is singular
      // (and −∇²u = f has no solution there unless f has mean 0).
      const std::vector<Index> unheld = K.closed_components();
      if (!unheld.empty()) {
        const Components parts = K.vertex_components();
        Index example = 0;
        while (parts.label[example] != unheld.front()) ++example;
        throw InputError(mesh.source + ": " + std::to_string(unheld.size()) + " of its " + std::to_string(parts.count) +
                         " connected components have no boundary (e.g. component " + std::to_string(parts.label[example]) +
                         ", the one of vertex " +
                         std::to_string(input.input_vertex()[example] + mesh.index_base) +
                         " of the file), where u = g on the boundary fixes nothing: poisson needs every component "
                         "to have a boundary (--component N solves on one component)");
      }
      const Manufactured m{box, n};
      Eigen::VectorXd f(K.num_vertices()), u(K.num_vertices());
      if (source == "manufactured" || boundary_data == "manufactured")
        for (Index v = 0; v < K.num_vertices(); ++v) f[v] = m.f(K.positions(), v), u[v] = m.u(K.positions(), v);
      if (source != "manufactured") f = per_vertex(source, "source");
      if (boundary_data != "manufactured") u = per_vertex(boundary_data, "boundary data");
      L.b = W0 * f;
      g.resize(static_cast<Index>(constrained.size()));
      for (std::size_t i = 0; i < constrained.size(); ++i) g[i] = u[constrained[i]];
      if (!value_files) exact = u;
      result.solution = curved_default ? std::string("f = 1, u = 0 on the boundary (the manufactured solution needs a "
                                                     "flat mesh): no exact solution; u >= 0 by the maximum principle")
                        : value_files ? "source " + source + ", boundary data " + boundary_data
                                      : (n == 3 ? "u = e^x sin(pi y) (z - z^2)" : "u = e^x sin(pi y)") +
                                            std::string(" on the bounding box mapped to the unit box");
    } else {
      std::vector<std::string> specs = o.dirichlet;
      if (default_laplace) specs = {"zmin=0", "zmax=1"};
      if (default_laplace && n != 3) specs = {"xmin=0", "xmax=1"};
      // Parts are found on the input; a split vertex between two vertices of
      // a part belongs to it, its value interpolated along the edge.
      Eigen::VectorXd value = Eigen::VectorXd::Zero(input.num_vertices()), set = value;
      for (const std::string& s : specs) {
        const Part part = parse_part(s, mesh, input, box);
        for (Index v : part.vertices) value[v] = part.value, set[v] = 1;  // the last part listed wins
      }
      const Eigen::VectorXd value_K = D.transfer(0, value), set_K = D.transfer(0, set);
      for (Index v = 0; v < K.num_vertices(); ++v)
        if (set_K[v] >= 1 - 1e-12) constrained.push_back(v);
      // A component without a Dirichlet vertex has only the zero-flux
      // condition: u is determined there up to a constant (a singular
      // system, which a solver would report as a failed pivot).
      {
        const Components parts = K.vertex_components();
        std::vector<char> held(static_cast<std::size_t>(parts.count), 0);
        for (Index v : constrained) held[static_cast<std::size_t>(parts.label[v])] = 1;
        const Index free = std::count(held.begin(), held.end(), 0);
        if (free > 0) {
          Index example = 0;  // the free component's first vertex: one of the input's (split vertices come last)
          while (held[static_cast<std::size_t>(parts.label[example])]) ++example;
          throw InputError(mesh.source + ": " + std::to_string(free) + " of its " + std::to_string(parts.count) +
                           " connected components hold no --dirichlet part (e.g. component " +
                           std::to_string(parts.label[example]) + ", the one of vertex " +
                           std::to_string(input.input_vertex()[example] + mesh.index_base) +
                           " of the file), where zero flux determines u only up to a constant: give each component "
                           "a part (component:N, loop:N, ...) or solve on one (--component N)");
        }
      }
      g.resize(static_cast<Index>(constrained.size()));
      for (std::size_t i = 0; i < constrained.size(); ++i) g[i] = value_K[constrained[i]];
      if (default_laplace && kappa.size() && !layers_aligned(K, box)) {
        aligned = false;
        study.warnings.push_back(mesh.source + ": the layers' interface cuts through elements, so the piecewise-linear "
                                               "solution is not in the discrete space: its error is a discretisation error");
      }
      if (default_laplace) {
        // Piecewise linear in the normalised last axis ζ, flux κu' continuous:
        // u = q ζ (ζ ≤ ½), q(½ + (ζ − ½)/c) above, q = 2/(1 + 1/c).
        const double c = kappa.size() ? o.contrast : 1.0, q = 2 / (1 + 1 / c);
        const int axis = static_cast<int>(box.axes.size()) - 1;
        exact = Eigen::VectorXd(K.num_vertices());
        for (Index v = 0; v < K.num_vertices(); ++v) {
          const double z = box.xi(K.positions(), v, n == 3 ? axis : 0);
          (*exact)[v] = z <= 0.5 ? q * z : q * (0.5 + (z - 0.5) / c);
        }
      }
      result.solution = default_laplace ? std::string(kappa.size() ? "piecewise linear across the layers" : "u linear")
                                        : "harmonic with the given Dirichlet parts, zero flux elsewhere";
    }
    curved_run = curved_run || curved_default;
    L.weights = lumped_volumes(G);
    // Closed: the solve removes u's weighted mean; so does the comparison
    // (the exact u's discrete mean is 0 only up to the mesh's asymmetry).
    if (closed && exact) exact->array() -= exact->dot(L.weights) / L.weights.sum();
    // What the circumcentric ⋆1 looks like here (the diagonal star's
    // behaviour depends on it; the Galerkin star does not).
    result.inner_products.push_back({level, D.name(), D.summary()});
    if (static_cast<Index>(constrained.size()) == K.num_vertices())
      throw InputError(mesh.source + ": every vertex carries Dirichlet data u = g, so nothing is left to solve; refine "
                                     "the mesh (a larger --n or --refine)");
    Row& row = L.row = study.add_level(level, mesh, K, K.num_vertices() - static_cast<long long>(constrained.size()), 0);
    if (!D.galerkin(1)) {
      const StarReport s1 = G.star_report(1);
      if (s1.negative > 0 || s1.zero > 0)
        row.note = "star1: " + std::to_string(s1.negative) + " negative, " + std::to_string(s1.zero) + " zero of " +
                   std::to_string(K.num_simplices(1));
      if (s1.negative > 0)
        study.warnings.push_back(mesh.source + ": star1 has " + std::to_string(s1.negative) + " negative entries of " +
                                 std::to_string(K.num_simplices(1)) +
                                 " (not Delaunay): d0^T star1 d0 may be indefinite, and its error is not controlled on "
                                 "such meshes; --star automatic or galerkin is the safe alternative (docs/harmonic.md)");
    }
    row.build_s = seconds_since(start);
    return L;
  };

  const auto solve = [&](PoissonLevel& L, const std::string& name, Row& row) {
    const std::string star_note = row.note;
    Eigen::VectorXd x;
    if (is_petsc(name)) {
#ifdef DEC_CLI_PETSC
      // The system as assembled here, its rows distributed over the ranks
      // by a partition of the top simplices; the same elimination of the
      // constrained values as DirichletProblem's.
      if (L.closed)
        throw InputError("--solver " + name + ": a closed mesh (no Dirichlet boundary) is not supported by the PETSc "
                         "solvers yet; use cholmod or cg");
      petsc::initialize_once();
      const auto factor_start = std::chrono::steady_clock::now();
      const petsc::Layout layout(L.D.complex());
      const petsc::Matrix A = layout.distribute(0, L.A);
      row.factor_s = seconds_since(factor_start);
      petsc::SolveOptions options;
      options.preconditioner = name == "petsc-amg" ? "boomeramg" : "jacobi";
      const petsc::SolveReport r = petsc::solve_dirichlet(layout, 0, A, L.b, L.constrained, L.g, options);
      if (!r.converged)
        throw solvers::SolverError("--solver " + name + ": PETSc's CG stopped (" + r.reason + ") after " +
                          std::to_string(r.iterations) + " iterations");
      row.solve_s = r.seconds;
      row.solver = name + (layout.size() > 1 ? " x" + std::to_string(layout.size()) : std::string());
      row.iterations = static_cast<int>(r.iterations);
      row.residual = r.relative_residual;
      row.residual_history = r.residual_history;
      x = r.x;
#endif
    } else {
      solvers::DirichletOptions d;
      d.solver = solver_options(name);
      if (L.closed) {  // the L² mean (lumped weights) of u is 0
        d.constant_kernel = solvers::ConstantKernel::mean_zero;
        d.mean_weights = L.weights;
      }
      const auto factor_start = std::chrono::steady_clock::now();
      solvers::DirichletProblem dirichlet(L.A, L.constrained, d);
      row.factor_s = seconds_since(factor_start);
      const auto solve_start = std::chrono::steady_clock::now();
      x = dirichlet.solve(L.b, L.g);
      row.solve_s = seconds_since(solve_start);
      row.solver = name == "automatic" ? std::string("auto:") + solvers::to_string(dirichlet.report().method) : name;
      row.iterations = dirichlet.report().iterations;
      row.residual = dirichlet.report().relative_residual;
      row.residual_history = dirichlet.report().residual_history;
    }
    if (!L.first_solution) L.first_solution = x;
    if (L.exact) {
      const Eigen::VectorXd& exact = *L.exact;
      const Eigen::VectorXd e = x - exact;
      row.error_l2 = std::sqrt(e.cwiseAbs2().dot(L.weights));
      row.error_max = e.cwiseAbs().maxCoeff();
      const double norm_l2 = std::sqrt(exact.cwiseAbs2().dot(L.weights)), norm_max = exact.cwiseAbs().maxCoeff();
      // A nonzero solution whose weighted norm underflowed to 0 has no
      // relative error: NaN, which the runner reports as not finite
      // (never "rel_L2 0, ok").
      row.relative_l2 = norm_l2 > 0 ? row.error_l2 / norm_l2
                        : norm_max > 0 ? std::numeric_limits<double>::quiet_NaN()
                                       : row.error_l2;
      row.relative_max = norm_max > 0 ? row.error_max / norm_max : row.error_max;
    } else if (!laplace) {
      std::ostringstream note;
      note << "u in [" << x.minCoeff() << ", " << x.maxCoeff() << "]";
      row.note = note.str() + (star_note.empty() ? "" : "; " + star_note);
      if (L.curved_default) max_principle_low = std::min(max_principle_low, x.minCoeff() / std::max(x.maxCoeff(), 1e-300));
    } else {
      // No exact solution: the discrete maximum principle (f = 0; holds
      // when the stiffness is an M-matrix, e.g. non-negative stars).
      const double lo = L.g.size() ? L.g.minCoeff() : 0, hi = L.g.size() ? L.g.maxCoeff() : 0;
      const double over = std::max(x.maxCoeff() - hi, lo - x.minCoeff());
      std::ostringstream note;
      note << "u in [" << x.minCoeff() << ", " << x.maxCoeff() << "], data in [" << lo << ", " << hi << "]";
      if (over > 1e-12 * std::max(1.0, hi - lo)) note << ": outside the data by " << over;
      row.note = note.str() + (star_note.empty() ? "" : "; " + star_note);
    }
  };

  const auto finish = [&](PoissonLevel& L, int level) {
    if (level != sequence.levels() - 1 || !L.first_solution) return;
    const Discretization& D = L.D;
    if (!o.output.empty()) {
      // On the user's mesh: the input's vertices (split vertices dropped).
      std::vector<io::Field> fields{{"u", 0, D.to_input(0, *L.first_solution)}};
      if (L.exact) {
        fields.push_back({"u_exact", 0, D.to_input(0, *L.exact)});
        fields.push_back({"error", 0, D.to_input(0, *L.first_solution - *L.exact)});
      }
      study.output = write_output(o, L.mesh, L.input, fields);
    }
    if (!o.render.empty())
      write_render(o, L.input, D.to_input(0, *L.first_solution), problem + ": u on " + L.mesh.source, "u");
  };

  study::run_levels(sequence, names, progress, study.rows, prepare, solve, finish);
  progress.done();
  if (!o.json)  // the JSON document lists them
    for (const std::string& w : study.warnings) std::cerr << "dec: warning: " << w << "\n";
  std::vector<Row>& rows = study.rows;
  fill_orders(rows);

  // Checks: every solve succeeded with a small residual; the observed
  // order over the sequence; round-off reproduction where it must hold.
  std::vector<Check>& checks = study.checks;
  bool all_ok = true;
  double worst_residual = 0;
  for (const Row& r : rows) {
    all_ok = all_ok && r.status == "ok";
    worst_residual = std::max(worst_residual, r.residual);
  }
  std::ostringstream residual;
  residual << "largest relative residual " << worst_residual;
  checks.push_back({"every solve succeeded with relative residual <= 1e-8", all_ok && worst_residual <= 1e-8, residual.str()});
  // Linear (and, on aligned meshes, layered piecewise-linear) solutions are
  // in the discrete space of both stars; jitter keeps the boundary, so
  // the linear case stays exact, but moves vertices off the interface.
  const bool round_off_case = default_laplace && aligned;
  if (curved_run) {
    std::ostringstream d;
    d << "min u / max u = " << max_principle_low;
    checks.push_back({"the solution of -lap u = 1, u = 0 on the boundary is >= 0 (maximum principle, to 1e-12)",
                      max_principle_low >= -1e-12, d.str()});
  }
  result.orders = fitted_orders(rows, "observed L2 order of ", laplace ? nullptr : &checks);
  if (round_off_case) {
    double worst = 0;
    for (const Row& r : rows)
      if (r.status == "ok") worst = std::max(worst, r.relative_max);
    std::ostringstream d;
    d << "largest relative max error " << worst;
    checks.push_back({std::string("the ") + (o.coefficient == "layered" ? "piecewise-linear layered" : "linear") +
                          " solution is reproduced to round-off (<= 1e-8)",
                      worst <= 1e-8, d.str()});
  }

  write_outputs(o, problem, rows, "L2 error");
  if (o.json) print_json(result.to_json());
  else result.print(std::cout);
  return study.exit_status();
}

}  // namespace dec::cli::harmonic
