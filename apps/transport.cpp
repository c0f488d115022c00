// `dec transport` (transport.hpp, docs/transport.md).
//
// The semi-discrete problem is dα/dt = −c(t) A α with A = L_X the Lie
// derivative matrix of the field X₀ (contraction.hpp) and c(t) = 1 (a
// sphere's solid-body rotation) or cos(πt/T) (elsewhere: the field runs
// forward and back, so that α(T) = α(0) exactly in the smooth problem,
// LeVeque's test of deformational flows). Classical RK4 is stable for
// λΔt within |z| ≤ 2√2 on the imaginary axis, so the steps are fractions
// of Δt_lim = 2√2 / ρ(A), ρ(A) estimated by power iteration (an estimate,
// not a certificate: a run that grows is stopped and reported).

#include "transport.hpp"

#include "report.hpp"
#include "resources.hpp"

#include <dec/error.hpp>
#include <dec/examples.hpp>
#include <dec/generators.hpp>
#include <dec/geometry.hpp>
#include <dec/io/vtu.hpp>

#include <Eigen/Geometry>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <limits>
#include <random>
#include <sstream>

namespace dec::cli::transport {
namespace {

constexpr double pi = 3.14159265358979323846;

using study::Row;

// The field, the initial data and the final time of one mesh.
struct Problem {
  std::string field;    // how X was made, for the report
  bool steady = false;  // c(t) = 1 (a full turn); else cos(πt/T)
  double final_time = 1;
  Eigen::MatrixXd X;  // per vertex
  Eigen::VectorXd centre;
  double width = 1;
  Eigen::VectorXd orientation;  // ±1 per top simplex: the n-form of the ambient
                                // (or the surface's) orientation
  bool tangent = false;         // X tangent to the boundary (or no boundary): the mass stays in
  bool compact = false;         // the bump has compact support
};

// A Gaussian, or (compact) (1 − r²/w²)⁴ inside r < w: C³ and zero near
// the boundary of a box, where a rotation crosses it.
double bump(const Problem& p, const Eigen::VectorXd& x) {
  const double r2 = (x - p.centre).squaredNorm() / (p.width * p.width);
  if (!p.compact) return std::exp(-r2);
  return r2 < 1 ? std::pow(1 - r2, 4) : 0.0;
}

Problem make_problem(const Options& o, const SimplicialComplex& K, const std::string& mesh_name) {
  const int n = K.dimension(), N = K.ambient_dimension();
  Problem p;
  const Eigen::RowVectorXd lo = K.positions().colwise().minCoeff(), hi = K.positions().colwise().maxCoeff();
  const Eigen::RowVectorXd extent = hi - lo;
  const IndexMatrixView top = K.simplices(n);
  p.orientation.resize(K.num_top_simplices());
  p.X.resize(K.num_vertices(), N);
  const double radius = study::sphere_radius(K);
  if (n == 2 && N == 3) {
    const OrientationReport& orientation = K.orientation();
    if (!orientation.orientable)
      throw InputError(mesh_name +
                       ": the surface is not orientable: the field's tangent "
                       "planes (from vertex normals) "
                       "and a density's sign are not defined");
    for (Index t = 0; t < K.num_top_simplices(); ++t) p.orientation[t] = orientation.sign[t];
    // Vertex normals of the consistent orientation (area-weighted).
    Eigen::MatrixXd normal = Eigen::MatrixXd::Zero(K.num_vertices(), 3);
    for (Index t = 0; t < K.num_top_simplices(); ++t) {
      const Eigen::Vector3d a = K.positions().row(top(t, 0)), b = K.positions().row(top(t, 1)),
                            c = K.positions().row(top(t, 2));
      const Eigen::Vector3d w = orientation.sign[t] * (b - a).cross(c - a);
      for (int j = 0; j < 3; ++j) normal.row(top(t, j)) += w.transpose();
    }
    if (radius > 0) {  // solid-body rotation about a tilted axis through the centre
      const Eigen::Vector3d axis = Eigen::Vector3d(0.6, 0, 0.8);
      for (Index v = 0; v < K.num_vertices(); ++v)
        p.X.row(v) = axis.cross(Eigen::Vector3d(K.positions().row(v))).transpose();
      p.steady = true;
      p.final_time = 2 * pi;
      p.field = "solid-body rotation about (0.6, 0, 0.8), one turn";
      p.centre = radius * Eigen::Vector3d(0, 1, 0);  // on a great circle of the rotation
      p.width = 0.35 * radius;
    } else {
      // A rotation about the bounding box's shortest axis through its
      // centre, projected onto the surface's tangent planes (on a flat
      // disk: the rotation in its plane), forward and back: every point
      // returns, so the exact
      // final state is the initial one whatever the surface — as long as
      // the bump stays clear of a boundary, where what leaves does not
      // come back (a long bounding-box axis carries it, a fifth of that
      // axis out, a sixth of the middle axis wide).
      int shortest = 0, longest = 0;
      for (int c = 1; c < 3; ++c) {
        if (extent[c] < extent[shortest]) shortest = c;
        if (extent[c] > extent[longest]) longest = c;
      }
      const int middle_axis = 3 - shortest - longest;
      const Eigen::Vector3d axis = Eigen::Vector3d::Unit(shortest);
      const Eigen::Vector3d middle = (0.5 * (lo + hi)).transpose();
      for (Index v = 0; v < K.num_vertices(); ++v) {
        const Eigen::Vector3d r = axis.cross(Eigen::Vector3d(K.positions().row(v).transpose()) - middle);
        const double length = normal.row(v).norm();
        // A vertex whose triangles' normals cancel (a fold) has no tangent
        // plane: the rotation as it is (each triangle still sees only its
        // part).
        const Eigen::Vector3d m =
            length > 0 ? Eigen::Vector3d(normal.row(v).transpose() / length) : Eigen::Vector3d::Zero();
        p.X.row(v) = (r - m.dot(r) * m).transpose();
      }
      const char* names[] = {"x", "y", "z"};
      p.field = std::string("rotation about the ") + names[shortest] +
                " axis through the centre, tangential part, forward and back";
      // The turn, at most a quarter, keeps the bump's path within a fifth
      // of the middle axis: θ = min(π/2, L_middle / L_longest), reached at
      // T/2 of cos(πt/T) at unit angular speed, so T = πθ/2.
      const double turn = std::min(pi / 2, extent[middle_axis] / extent[longest]);
      p.final_time = pi * turn / 2;
      const Eigen::Vector3d target = middle + 0.2 * extent[longest] * Eigen::Vector3d::Unit(longest);
      Index nearest = 0;
      for (Index v = 1; v < K.num_vertices(); ++v)
        if ((K.positions().row(v).transpose() - target).squaredNorm() <
            (K.positions().row(nearest).transpose() - target).squaredNorm())
          nearest = v;
      p.centre = K.positions().row(nearest).transpose();
      p.width = extent[middle_axis] / 6;
    }
    p.tangent = !K.on_boundary(1).any();
  } else if (n == N && (n == 2 || n == 3)) {
    for (Index t = 0; t < K.num_top_simplices(); ++t) {
      Eigen::MatrixXd E(n, n);
      for (int j = 1; j <= n; ++j)
        E.col(j - 1) = (K.positions().row(top(t, j)) - K.positions().row(top(t, 0))).transpose();
      p.orientation[t] = E.determinant() > 0 ? 1 : -1;
    }
    const Eigen::VectorXd middle = (0.5 * (lo + hi)).transpose();
    const double size = extent.minCoeff();
    if (o.flow == "rotation") {
      // One turn per unit time about the box's centre (3D: about the
      // diagonal direction), a compact bump a fifth of the box from the
      // axis and a quarter wide: it stays inside (the plane through the
      // centre across the diagonal meets the cube in a hexagon of inradius
      // 0.61), and the exact solution is the rotated bump.
      p.steady = true;
      p.compact = true;
      const Eigen::Vector3d axis = n == 2 ? Eigen::Vector3d::UnitZ() : Eigen::Vector3d(1, 1, 1).normalized();
      for (Index v = 0; v < K.num_vertices(); ++v) {
        Eigen::Vector3d r = Eigen::Vector3d::Zero();
        r.head(n) = K.positions().row(v).transpose() - middle;
        p.X.row(v) = (2 * pi * axis.cross(r)).head(n).transpose();
      }
      p.field = n == 2 ? "rotation about the centre, one turn" : "rotation about the centre's diagonal, one turn";
      Eigen::Vector3d offset = n == 2 ? Eigen::Vector3d(1, 0, 0) : Eigen::Vector3d(1, -1, 0).normalized();
      p.centre = middle + 0.2 * size * offset.head(n);
      p.width = 0.25 * size;
    } else {
      // LeVeque's deformational flows in the bounding box (normalised
      // coordinates s), scaled so that X stays divergence-free and tangent
      // to the box's faces; forward and back.
      for (Index v = 0; v < K.num_vertices(); ++v) {
        const Eigen::VectorXd s = ((K.positions().row(v) - lo).cwiseQuotient(extent)).transpose();
        const double x = s[0], y = s[1];
        if (n == 2) {
          p.X(v, 0) = -std::pow(std::sin(pi * x), 2) * std::sin(2 * pi * y) * extent[0];
          p.X(v, 1) = std::pow(std::sin(pi * y), 2) * std::sin(2 * pi * x) * extent[1];
        } else {
          const double z = s[2];
          p.X(v, 0) = 2 * std::pow(std::sin(pi * x), 2) * std::sin(2 * pi * y) * std::sin(2 * pi * z) * extent[0];
          p.X(v, 1) = -std::sin(2 * pi * x) * std::pow(std::sin(pi * y), 2) * std::sin(2 * pi * z) * extent[1];
          p.X(v, 2) = -std::sin(2 * pi * x) * std::sin(2 * pi * y) * std::pow(std::sin(pi * z), 2) * extent[2];
        }
      }
      p.field = n == 2 ? "LeVeque's swirl in the bounding box, forward and back"
                       : "LeVeque's 3D deformation in the bounding box, "
                         "forward and back";
      const double at[] = {0.5, 0.75, 0.5};
      p.centre.resize(n);
      for (int c = 0; c < n; ++c) p.centre[c] = lo[c] + at[c] * extent[c];
      p.width = 0.15 * extent.maxCoeff();
    }
    // On the mesh: a domain with a hole where the bump was meant to sit
    // (a solid torus) would otherwise start from zero and "pass" vacuously.
    Index nearest = 0;
    for (Index v = 1; v < K.num_vertices(); ++v)
      if ((K.positions().row(v).transpose() - p.centre).squaredNorm() <
          (K.positions().row(nearest).transpose() - p.centre).squaredNorm())
        nearest = v;
    p.centre = K.positions().row(nearest).transpose();
    p.final_time = 1;
    p.tangent = false;  // decided from the discrete boundary flux (run)
  } else {
    std::ostringstream message;
    message << mesh_name
            << ": transport runs on a triangle surface in R^3 or a flat mesh "
               "in R^2 or R^3; this is a "
            << n << "-complex in R^" << N;
    throw InputError(message.str());
  }
  if (o.time > 0) p.final_time = o.time;
  if (!(p.X.cwiseAbs().maxCoeff() > 0))
    throw InputError(mesh_name + ": the field (" + p.field + ") is zero on every vertex: nothing would move");
  return p;
}

// ρ(A) by power iteration: ‖A^k x‖^{1/k} from a random start, which
// approaches the spectral radius from above for k large.
double spectral_radius(const SparseMatrix& A, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  Eigen::VectorXd x = Eigen::VectorXd::NullaryExpr(A.cols(), [&] { return u(rng); });
  x.normalize();
  double log_growth = 0, radius = 0;
  const int iterations = 60;
  for (int k = 1; k <= iterations; ++k) {
    x = A * x;
    const double norm = x.norm();
    if (!std::isfinite(norm)) throw InputError("L_X has entries that are not finite (a degenerate simplex?)");
    if (!(norm > 0)) return 0;
    log_growth += std::log(norm);
    x /= norm;
    radius = std::exp(log_growth / k);
  }
  return radius;
}

struct RunResult {
  Eigen::VectorXd final_state;
  long long steps = 0;
  double dt = 0, seconds = 0, mass_drift = 0, norm_drift = 0;
  std::string failure;
};

// RK4 for dα/dt = −c(t) L α with L = A while c ≥ 0 and L = A_back (the
// operator of −X₀, its own upwind sides and inflow) with |c| after; a
// state that grows 10³-fold (or stops being finite) stops the run.
RunResult integrate(const SparseMatrix& A, const SparseMatrix& A_back, const Eigen::VectorXd& initial, const Problem& p,
                    double dt_target, const Eigen::VectorXd* mass_weights, Progress& progress) {
  RunResult r;
  r.steps = std::max<long long>(1, static_cast<long long>(std::ceil(p.final_time / dt_target - 1e-9)));
  r.dt = p.final_time / static_cast<double>(r.steps);
  const auto c = [&](double t) { return p.steady ? 1.0 : std::cos(pi * t / p.final_time); };
  // −c(t) L(t) a: L_{cX₀} = c L_{X₀} for c ≥ 0 and |c| L_{−X₀} for c < 0.
  const auto rate = [&](double t, const Eigen::VectorXd& x) -> Eigen::VectorXd {
    const double ct = c(t);
    return ct >= 0 ? Eigen::VectorXd(-ct * (A * x)) : Eigen::VectorXd(ct * (A_back * x));
  };
  const auto start = std::chrono::steady_clock::now();
  Eigen::VectorXd a = initial, k1, k2, k3, k4;
  const double norm0 = initial.norm();
  const double mass0 = mass_weights ? mass_weights->dot(initial) : 0;
  for (long long s = 0; s < r.steps; ++s) {
    const double t = static_cast<double>(s) * r.dt, h = r.dt;
    k1 = rate(t, a);
    k2 = rate(t + h / 2, a + (h / 2) * k1);
    k3 = rate(t + h / 2, a + (h / 2) * k2);
    k4 = rate(t + h, a + h * k3);
    a += (h / 6) * (k1 + 2 * k2 + 2 * k3 + k4);
    const double norm = a.norm();
    r.norm_drift = std::max(r.norm_drift, std::abs(norm - norm0) / norm0);
    if (mass_weights) r.mass_drift = std::max(r.mass_drift, std::abs(mass_weights->dot(a) - mass0) / std::abs(mass0));
    if (!std::isfinite(norm) || norm > 1e3 * norm0) {
      std::ostringstream message;
      if (std::isfinite(norm))
        message << "the solution grew by a factor " << norm / norm0 << " in " << s + 1 << " steps of " << r.dt;
      else
        message << "the solution is no longer finite (nan or inf) after " << s + 1 << " steps of " << r.dt;
      message << "; stopped";
      r.failure = message.str();
      r.steps = s + 1;
      break;
    }
    if (s % 64 == 0) progress.fraction(static_cast<double>(s) / static_cast<double>(r.steps));
  }
  r.seconds = seconds_since(start);
  r.final_state = a;
  return r;
}

// What one level's problem was: the JSON "problems" entry and its text line.
struct FormReport {
  std::string form;
  Index unknowns = 0, nonzeros = 0;
  Index limited_rows = 0;  // upwind: scalar rows made positive, density fluxes dropped
  double spectral_radius = 0, dt_limit = 0, assemble_s = 0, estimate_s = 0;
};
struct ProblemReport {
  int level = 0;
  std::string mesh, field, scheme;
  double final_time = 0, boundary_flux = 0, interior_flux = 0;
  Index inflow_faces = 0;
  std::vector<FormReport> forms;

  nlohmann::json to_json() const {
    nlohmann::json j{{"level", level},
                     {"mesh", mesh},
                     {"field", field},
                     {"scheme", scheme},
                     {"final_time", final_time},
                     {"boundary_flux_max", boundary_flux},
                     {"interior_flux_max", interior_flux},
                     {"inflow_faces", inflow_faces}};
    for (const FormReport& f : forms)
      j[f.form] = {{"unknowns", f.unknowns},         {"nonzeros", f.nonzeros},
                   {"limited_rows", f.limited_rows}, {"spectral_radius", f.spectral_radius},
                   {"dt_limit", f.dt_limit},         {"assemble_s", f.assemble_s},
                   {"estimate_s", f.estimate_s}};
    return j;
  }
  std::string str() const {
    std::ostringstream out;
    out << "level " << level << ": " << field << ", T = " << final_time << ", " << scheme;
    for (const FormReport& f : forms) {
      out << "; " << f.form << ": rho(L_X) ~ " << f.spectral_radius << ", dt_limit = " << f.dt_limit;
      if (f.limited_rows > 0)
        out << ", " << f.limited_rows << (f.form == "scalar" ? " rows made positive" : " fluxes dropped");
    }
    return out.str();
  }
};

// The upwind scalar's update at v, −(A f)_v = Σ_u c_u (f_u − f_v), is a
// positive combination of its upstream neighbours (c_u ≥ 0: a maximum
// principle, no growth) when the simplex it reads contains the upstream
// direction. On a curved surface the triangles around a vertex need not
// cover every direction, and at a boundary vertex the flow may enter: there
// the negative c_u are dropped and the diagonal keeps the row sum zero
// (constants stay constants). Returns the rows changed.
Index make_rows_positive(SparseMatrix& A) {
  SparseMatrix R = A.transpose();  // the rows of A as columns
  Index changed = 0;
  for (Index v = 0; v < R.outerSize(); ++v) {
    double sum = 0, positive = 0, scale = 0;
    for (SparseMatrix::InnerIterator it(R, v); it; ++it) {
      scale = std::max(scale, std::abs(it.value()));
      if (it.row() != v && it.value() > 0) positive += it.value();
    }
    if (!(positive > 1e-12 * scale)) continue;
    ++changed;
    for (SparseMatrix::InnerIterator it(R, v); it; ++it)
      if (it.row() != v) {
        if (it.value() > 0) it.valueRef() = 0;
        sum += it.value();
      }
    for (SparseMatrix::InnerIterator it(R, v); it; ++it)
      if (it.row() == v) it.valueRef() = -sum;
  }
  A = R.transpose();
  A.prune(0.0);
  return changed;
}

// The upwind density's flux through a face is read from one simplex, t_up,
// and must leave it: then t_up's update loses what its neighbour gains, a
// positive scheme. On a curved surface the triangles on either side of an
// edge see the field in their own planes, and where they disagree the
// flux can point back into t_up; such a flux is dropped (mass is still
// conserved: every face's flux is one number). Returns the faces dropped.
Index drop_fluxes_into_their_source(SparseMatrix& C, const SimplicialComplex& K) {
  const int n = K.dimension();
  const SparseMatrix& B = K.boundary(n);  // #faces × #T: the sign of f in ∂t
  Index dropped = 0;
  for (Index t = 0; t < C.outerSize(); ++t)  // C: #faces × #T, column t holds the faces that read t
    for (SparseMatrix::InnerIterator it(C, t); it; ++it) {
      // ρ_t = o_t m_t (m_t ≥ 0, o_t the orientation), the flux C ρ_t, out
      // of t when o_t ∂(f, t) C ρ_t > 0: the orientations cancel.
      if (B.coeff(it.row(), t) * it.value() < 0) it.valueRef() = 0, ++dropped;
    }
  C.prune(0.0);
  return dropped;
}

std::string fraction_name(double f) {
  std::ostringstream s;
  s << f;
  return s.str();
}

}  // namespace

int run(const Options& o) {
  const bool from_file = !o.input.path.empty();
  std::optional<Mesh> file_mesh;
  if (from_file) file_mesh = load_mesh(o.input, o.json);
  const std::vector<double> fractions = o.dt_fractions.empty() ? std::vector<double>{0.5} : o.dt_fractions;
  for (double f : fractions)
    if (!(f > 0) || !std::isfinite(f)) {
      std::ostringstream message;
      message << "--dt-fraction " << f
              << ": the time step must be a positive fraction of the stability "
                 "limit";
      throw InputError(message.str());
    }
  if (!o.output.empty()) {
    if (std::filesystem::path(o.output).extension() != ".vtu")
      throw InputError("-o " + o.output + ": transport writes its fields as .vtu");
    const std::filesystem::path parent = std::filesystem::path(o.output).parent_path();
    if (!parent.empty() && !std::filesystem::is_directory(parent))
      throw InputError("-o " + o.output + ": the folder " + parent.string() + " does not exist");
  }
  const std::vector<std::string> forms =
      o.form == "both" ? std::vector<std::string>{"scalar", "density"} : std::vector<std::string>{o.form};
  const int levels = 1 + (o.refine >= 0 ? o.refine : (from_file ? 0 : 2));
  const std::string domain = o.domain;
  const int base = o.n > 0 ? o.n
                           : (domain == "sphere" || domain == "irregular-sphere" ? 3
                              : domain == "square"                               ? 16
                                                                                 : 8);
  {  // the finest level's memory, before any mesh is built (resources.hpp)
    const resources::Size first =
        file_mesh                        ? resources::Size{static_cast<double>(file_mesh->simplices.rows()), file_mesh->dimension()}
        : domain == "square"             ? resources::Size{2.0 * base * base, 2}
        : domain == "cube"               ? resources::Size{6 * std::pow(base, 3.0), 3}
                                         : resources::Size{20 * std::ldexp(1.0, 2 * base), 2};
    const std::string what =
        (file_mesh ? o.input.path : "--n " + std::to_string(base)) + " --refine " + std::to_string(levels - 1);
    resources::check_memory(what, resources::refined(first, levels - 1), resources::Work::transport, o.force);
  }
  const study::MeshSequence sequence(
      std::move(file_mesh),
      [domain, base](int level) {
        if (domain == "sphere") return icosphere(base + level);
        if (domain == "irregular-sphere") return irregular_icosphere(base + level);
        if (domain == "square") return kuhn_grid(2, base << level);
        return box(base << level, CubeSplit::kuhn);
      },
      levels, study::Transforms{o.stretch, o.jitter, o.seed, o.scale, 0});

  study::Study study;
  study.command = "transport";
  study.problem = o.form;
  if (from_file && sequence.file()) study.input = describe_input(o.input, *sequence.file());
  std::vector<ProblemReport> problems;
  Progress progress("transport", levels * static_cast<int>(fractions.size() * forms.size()),
                    !o.quiet && (!o.json || o.progress));
  bool stopped = false;
  for (int level = 0; level < levels && !stopped; ++level) {
    const auto build_start = std::chrono::steady_clock::now();
    const Mesh mesh = sequence.level(level);
    try {  // the library's errors get the mesh's name in front
      const SimplicialComplex K = mesh.complex();
      const Geometry G(K);
      const int n = K.dimension();
      const Problem p = make_problem(o, K, mesh.source);
      const VectorField X{p.X, Side::primal};
      // The scheme: central (the shares) on acute and non-obtuse meshes, where
      // it is accurate; upwind on obtuse ones, where the central form was
      // measured to grow (jittered grids, needle triangles, every real mesh:
      // docs/transport.md).
      ContractionOptions scheme = o.contraction;
      const study::ShapeClass shape = study::shape_class(K);
      scheme.upwind =
          o.scheme == "upwind" || (o.scheme == "automatic" && shape.name != "acute" && shape.name != "non-obtuse");
      // Vertex and cell weights of the error norms: barycentric (positive on
      // every mesh, unlike the circumcentric ⋆0).
      const Eigen::VectorXd& cell = G.volume(n);
      Eigen::VectorXd vertex_area = Eigen::VectorXd::Zero(K.num_vertices());
      const IndexMatrixView top = K.simplices(n);
      for (Index t = 0; t < top.rows(); ++t)
        for (int j = 0; j <= n; ++j) vertex_area[top(t, j)] += cell[t] / (n + 1);
      // The discrete flux of the volume form through each boundary face,
      // outward (zero when X is tangent): where it enters, nothing comes in
      // (the inflow boundary condition of the exact problem, whose data are
      // zero there) — a density's inflow faces carry no flux and a scalar's
      // inflow vertices keep their value. A reversed field (X(t) = cos(πt/T)
      // X₀) swaps inflow and outflow and the upwind sides: its second half
      // has its own operator, of −X₀.
      bool tangent = p.tangent;
      double boundary_flux = 0, interior_flux = 0;
      Eigen::VectorXd outflow_face = Eigen::VectorXd::Zero(K.num_simplices(n - 1));
      Eigen::VectorXd outflow_vertex = Eigen::VectorXd::Zero(K.num_vertices());
      Index inflow_faces = 0;
      if (K.on_boundary(n - 1).any()) {
        ContractionOptions central = scheme;
        central.upwind = false;  // the boundary faces have one simplex: the same flux
        const Eigen::VectorXd flux = contraction(G, X, n, p.orientation.cwiseProduct(cell), central);
        const auto& boundary = K.on_boundary(n - 1);
        for (Index f = 0; f < flux.size(); ++f)
          (boundary[f] ? boundary_flux : interior_flux) =
              std::max(boundary[f] ? boundary_flux : interior_flux, std::abs(flux[f]));
        tangent = boundary_flux <= 1e-12 * interior_flux;
        const SparseMatrix& B = K.boundary(n);
        const IndexMatrixView faces = K.simplices(n - 1);
        for (Index t = 0; t < B.outerSize(); ++t)
          for (SparseMatrix::InnerIterator it(B, t); it; ++it) {
            const Index f = it.row();
            if (!boundary[f]) continue;
            // Outward: t's positive orientation induces ∂t's, and the sign of
            // ∂ says how f's reference orientation sits in it.
            outflow_face[f] = p.orientation[t] * it.value() * flux[f];
            if (outflow_face[f] < -1e-12 * interior_flux) ++inflow_faces;
            for (int j = 0; j < n; ++j) outflow_vertex[faces(f, j)] += outflow_face[f];
          }
      }
      ProblemReport problem{
          level,         mesh.source,  p.field, scheme.upwind ? "upwind" : "central", p.final_time, boundary_flux,
          interior_flux, inflow_faces, {}};
      const double build_field = seconds_since(build_start);
      const Row level_row = study.add_level(level, mesh, K, 0, build_field);
      // L_{sX} for s = ±1: i_X d on 0-forms, d i_X on n-forms (Cartan's
      // formula), with the inflow condition of that direction.
      const auto operator_of = [&](int degree, double s, Index& limited) {
        const VectorField field{s * p.X, Side::primal};
        const double tolerance = 1e-12 * interior_flux;
        SparseMatrix A;
        if (degree == 0) {
          A = contraction_matrix(G, field, 1, scheme) * K.coboundary(0);
          A.prune([&](Index row, Index, double) { return !(s * outflow_vertex[row] < -tolerance); });
          if (scheme.upwind) limited += make_rows_positive(A);
        } else {
          SparseMatrix C = contraction_matrix(G, field, n, scheme);
          C.prune([&](Index row, Index, double) { return !(s * outflow_face[row] < -tolerance); });
          if (scheme.upwind) limited += drop_fluxes_into_their_source(C, K);
          A = K.coboundary(n - 1) * C;
        }
        return A;
      };
      for (const std::string& form : forms) {
        const int degree = form == "scalar" ? 0 : n;
        const auto assemble_start = std::chrono::steady_clock::now();
        Index limited = 0;
        const SparseMatrix A = operator_of(degree, 1, limited);
        const SparseMatrix A_back = p.steady ? SparseMatrix() : operator_of(degree, -1, limited);
        const double assemble = seconds_since(assemble_start) + build_field;
        const auto estimate_start = std::chrono::steady_clock::now();
        const double radius = p.steady ? spectral_radius(A, o.seed)
                                       : std::max(spectral_radius(A, o.seed), spectral_radius(A_back, o.seed));
        if (!(radius > 0))
          throw InputError(mesh.source + ": L_X is zero on this mesh (the field does not move the " + form + ")");
        const double dt_limit = 2 * std::sqrt(2.0) / radius;
        const double estimate = seconds_since(estimate_start);
        // Initial data: the bump at the vertices, or its density on each top
        // simplex (centroid value × signed volume).
        Eigen::VectorXd initial(degree == 0 ? K.num_vertices() : K.num_top_simplices());
        if (degree == 0) {
          for (Index v = 0; v < K.num_vertices(); ++v) initial[v] = bump(p, K.positions().row(v).transpose());
        } else {
          for (Index t = 0; t < top.rows(); ++t) {
            Eigen::VectorXd centroid = Eigen::VectorXd::Zero(K.ambient_dimension());
            for (int j = 0; j <= n; ++j) centroid += K.positions().row(top(t, j)).transpose() / (n + 1);
            initial[t] = p.orientation[t] * cell[t] * bump(p, centroid);
          }
        }
        const Eigen::VectorXd mass_weights = p.orientation;
        problem.forms.push_back({form, static_cast<Index>(A.rows()), static_cast<Index>(A.nonZeros()), limited, radius,
                                 dt_limit, assemble, estimate});
        for (double fraction : fractions) {
          progress.step(mesh.source + ", " + form + ", dt = " + fraction_name(fraction) + " dt_limit");
          const RunResult r = integrate(A, p.steady ? A : A_back, initial, p, fraction * dt_limit,
                                        degree == n ? &mass_weights : nullptr, progress);
          Row row = level_row;
          row.problem = form;
          row.solver = form + "@" + fraction_name(fraction);  // a curve per form and time step in the plot
          row.dofs = A.rows();
          row.build_s = assemble;
          row.factor_s = estimate;
          row.solve_s = r.seconds;
          row.total_s = assemble + estimate + r.seconds;
          row.iterations = static_cast<int>(std::min<long long>(r.steps, std::numeric_limits<int>::max()));
          const std::string name =
              "level " + std::to_string(level) + ", " + form + ", dt = " + fraction_name(fraction) + " dt_limit";
          if (!r.failure.empty()) {
            row.status = "unstable";
            row.note = r.failure + " (dt = " + fraction_name(fraction) + " of the estimated limit " +
                       fraction_name(dt_limit) + ")";
            study.checks.push_back({name + ": the run stays bounded", false, row.note});
            study.rows.push_back(row);
            stopped = true;
            break;
          }
          // The error at the final time, where the exact solution is the
          // initial one: at the vertices (scalar) or of the density per
          // unit volume (n-form), in the weighted L2 norm and the max norm.
          const Eigen::VectorXd& w = degree == 0 ? vertex_area : cell;
          Eigen::VectorXd error = r.final_state - initial, reference = initial;
          if (degree == n) {
            error = error.cwiseQuotient(cell).cwiseProduct(p.orientation);
            reference = reference.cwiseQuotient(cell).cwiseProduct(p.orientation);
          }
          row.error_l2 = std::sqrt(w.dot(error.cwiseAbs2()));
          const double reference_norm = std::sqrt(w.dot(reference.cwiseAbs2()));
          if (!(reference_norm > 0))
            throw InputError("the initial " + form + " is zero on every " + (degree == 0 ? "vertex" : "simplex") +
                             ": nothing to measure the transport by");
          row.relative_l2 = row.error_l2 / reference_norm;
          row.error_max = error.cwiseAbs().maxCoeff();
          row.relative_max = row.error_max / reference.cwiseAbs().maxCoeff();
          std::ostringstream note;
          note << r.steps << " steps of " << r.dt << ", |a| drift " << r.norm_drift;
          if (degree == n) note << ", mass drift " << r.mass_drift;
          row.note = note.str();
          study.rows.push_back(row);
          if (degree == n) {
            std::ostringstream d;
            d << "relative drift " << r.mass_drift << " over " << r.steps << " steps";
            if (tangent)
              study.checks.push_back(
                  {name + ": mass conserved (relative drift <= 1e-11)", r.mass_drift <= 1e-11, d.str()});
            else {
              std::ostringstream why;
              why << "the field crosses the boundary (largest boundary flux " << boundary_flux << ", interior "
                  << interior_flux << "): the mass is not meant to stay";
              study.checks.push_back({name + ": mass conserved", true, why.str(), false});
            }
          }
          if (!o.output.empty() && level == levels - 1 && fraction == fractions.back()) {
            io::WriteOptions write;
            write.binary = !o.ascii;
            write.fields.push_back({form, degree, r.final_state});
            write.fields.push_back({form + "_initial", degree, initial});
            const std::vector<std::string> files =
                io::write_vtu(o.output.substr(0, o.output.size() - 4) + "." + form + ".vtu", mesh, write);
            if (study.output.is_null()) study.output = nlohmann::json::array();
            study.output.push_back({{"form", form}, {"files", files}});
          }
        }
        if (stopped) break;
      }
      problems.push_back(problem);
    } catch (const InputError& e) {
      const std::string what = e.what();
      if (what.rfind(mesh.source, 0) == 0) throw;
      throw InputError(mesh.source + ": " + what);
    }
  }
  progress.done();
  study::fill_orders(study.rows);
  // The order in h of each series, fitted over its finest levels with
  // enough unknowns (reported, not asserted: a central scheme's order
  // depends on the mesh's regularity, docs/transport.md).
  const study::Orders orders = study::fitted_orders(study.rows, "", nullptr);
  study::write_outputs({o.csv, o.plot, ""}, "transport", o.form, study.rows, "relative L2 error at the final time");
  if (o.json) {
    nlohmann::json doc = study.to_json();
    doc["lie"] = {{"rule", "cartan"},
                  {"contraction", o.contraction.rule == ContractionRule::extrusion ? "extrusion" : "algebraic"},
                  {"shares", o.contraction.shares == DualShares::barycentric ? "barycentric" : "circumcentric"},
                  {"scheme", o.scheme}};
    nlohmann::json reports = nlohmann::json::array();
    for (const ProblemReport& r : problems) reports.push_back(r.to_json());
    doc["problems"] = reports;
    doc["orders"] = study::to_json(orders);
    print_json(doc);
  } else {
    std::cout << "dec transport: da/dt + L_X a = 0, RK4; L_X by Cartan's "
                 "formula with the "
              << (o.contraction.rule == ContractionRule::extrusion ? "extrusion" : "algebraic") << " contraction\n";
    for (const ProblemReport& r : problems) std::cout << "  " << r.str() << "\n";
    study.print_runs(std::cout, "rel_L2");
    for (const auto& [series, order] : orders)
      if (order) std::cout << "  order in h of " << series << ": " << *order << "\n";
    study.print_checks(std::cout);
  }
  return study.exit_status();
}

}  // namespace dec::cli::transport
