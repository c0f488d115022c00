// The study framework (study.hpp): mesh sequences, shape classes, orders,
// and the shared views of a demo's result.

#include "study.hpp"
#include "report.hpp"

#include <dec/error.hpp>
#include <dec/io/atomic_file.hpp>
#include <dec/refine.hpp>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <random>

#include <Eigen/Geometry>
#include <sstream>
#include <string_view>

namespace dec::cli {

nlohmann::json to_json(const std::vector<Check>& checks) {
  nlohmann::json list = nlohmann::json::array();
  for (const Check& c : checks) {
    nlohmann::json entry{{"name", c.name}, {"passed", c.passed}, {"detail", c.detail}};
    if (!c.applicable) entry["applicable"] = false;
    list.push_back(entry);
  }
  return list;
}

void print_checks(std::ostream& out, const std::vector<Check>& checks) {
  for (const Check& c : checks)
    out << (!c.applicable ? "  n/a   " : c.passed ? "  ok    " : "  FAIL  ") << c.name << "  (" << c.detail << ")\n";
}

void print_checks(const std::vector<Check>& checks) { print_checks(std::cout, checks); }

int exit_status(const std::string& source, const std::vector<Check>& checks) {
  const auto failed = std::count_if(checks.begin(), checks.end(), [](const Check& c) { return !c.passed; });
  if (failed == 0) return 0;
  const Check& first = *std::find_if(checks.begin(), checks.end(), [](const Check& c) { return !c.passed; });
  std::string line = source + ": " + std::to_string(failed) + " of " + std::to_string(checks.size()) +
                     (checks.size() == 1 ? " check" : " checks") + " failed" + (failed == 1 ? ": " : ", the first: ") +
                     first.name + (first.detail.empty() ? "" : " (" + first.detail + ")");
  std::replace(line.begin(), line.end(), '\n', ' ');
  std::cerr << "dec: error: " << line << "\n";
  return 1;
}

}  // namespace dec::cli

namespace dec::cli::study {

// --- rows --------------------------------------------------------------------

void fill_orders(std::vector<Row>& rows) {
  std::map<std::string, const Row*> previous;
  for (Row& r : rows) {
    auto it = previous.find(r.solver);
    if (it != previous.end() && r.status == "ok" && it->second->status == "ok" && it->second->h > r.h) {
      const Row& p = *it->second;
      const double ratio = std::log(p.h / r.h);
      if (p.error_l2 > 0 && r.error_l2 > 0) r.order_l2 = std::log(p.error_l2 / r.error_l2) / ratio;
      if (p.error_max > 0 && r.error_max > 0) r.order_max = std::log(p.error_max / r.error_max) / ratio;
    }
    if (r.status == "ok") previous[r.solver] = &r;
  }
}

nlohmann::json rows_json(const std::vector<Row>& rows) {
  nlohmann::json list = nlohmann::json::array();
  const auto known = [](double v) { return v < 0 ? nlohmann::json() : nlohmann::json(v); };
  const auto order = [](double v) { return std::isnan(v) ? nlohmann::json() : nlohmann::json(v); };
  for (const Row& r : rows)
    list.push_back({{"level", r.level},
                    {"mesh", r.mesh},
                    {"solver", r.solver},
                    {"status", r.status},
                    {"h", r.h},
                    {"vertices", r.vertices},
                    {"dofs", r.dofs},
                    {"seconds", {{"build", r.build_s}, {"factor", r.factor_s}, {"solve", r.solve_s}, {"total", r.total_s}}},
                    {"error", {{"l2", known(r.error_l2)}, {"max", known(r.error_max)},
                               {"relative_l2", known(r.relative_l2)}, {"relative_max", known(r.relative_max)}}},
                    {"order", {{"l2", order(r.order_l2)}, {"max", order(r.order_max)}}},
                    {"iterations", r.iterations},
                    {"residual", r.residual},
                    {"residual_history", r.residual_history},
                    {"note", r.note}});
  return list;
}

void print_rows(std::ostream& out, const std::vector<Row>& rows, const std::string& error_name) {
  // The solver column fits the longest name ("petsc-jacobi x2").
  std::size_t width = 14;
  for (const Row& r : rows) width = std::max(width, r.solver.size() + 2);
  out << "  level  " << std::left << std::setw(static_cast<int>(width)) << "solver"
      << "dofs        h          build_s   factor_s  solve_s   " << std::setw(11) << error_name << std::setw(11)
      << "rel_max" << "order  status\n";
  for (const Row& r : rows) {
    std::ostringstream line;
    line << std::left << "  " << std::setw(7) << r.level << std::setw(static_cast<int>(width)) << r.solver
         << std::setw(12) << r.dofs
         << std::setprecision(3) << std::setw(11) << r.h << std::setw(10) << r.build_s << std::setw(10) << r.factor_s
         << std::setw(10) << r.solve_s;
    const auto cell = [&](double v) {
      std::ostringstream c;
      if (v < 0) c << "-";
      else c << std::setprecision(3) << v;
      line << std::setw(11) << c.str();
    };
    cell(r.relative_l2);
    cell(r.relative_max);
    std::ostringstream order;
    if (std::isnan(r.order_l2)) order << "-";
    else order << std::fixed << std::setprecision(2) << r.order_l2;
    line << std::setw(7) << order.str() << r.status;
    if (!r.note.empty()) line << "  " << r.note;
    out << line.str() << "\n";
  }
}

// --- the mesh sequence -----------------------------------------------------

namespace {

// Interior vertices moved uniformly within a cube of half-width
// jitter · (shortest edge at the vertex) / √N: a jitter below 1/2 keeps
// every simplex positively oriented on the boxes (a vertex cannot cross
// the plane of an opposite face). Boundary vertices stay, so the domain
// does not change.
void jitter_vertices(Mesh& mesh, double jitter, unsigned seed) {
  const SimplicialComplex K = mesh.complex();
  const int N = static_cast<int>(mesh.vertices.cols());
  Eigen::VectorXd shortest = Eigen::VectorXd::Constant(K.num_vertices(), std::numeric_limits<double>::infinity());
  const IndexMatrixView e = K.simplices(1);
  for (Index i = 0; i < e.rows(); ++i) {
    const double l = (K.positions().row(e(i, 0)) - K.positions().row(e(i, 1))).norm();
    for (int j = 0; j < 2; ++j) shortest[e(i, j)] = std::min(shortest[e(i, j)], l);
  }
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  const auto& boundary = K.on_boundary(0);
  for (Index v = 0; v < K.num_vertices(); ++v) {
    if (boundary[v]) continue;
    const double a = jitter * shortest[v] / std::sqrt(static_cast<double>(N));
    for (int c = 0; c < N; ++c) mesh.vertices(K.input_vertex()[v], c) += a * u(rng);
  }
}

}  // namespace

double sphere_radius(const SimplicialComplex& K) {
  if (K.dimension() != 2 || K.ambient_dimension() != 3) return 0;
  const Eigen::VectorXd r = K.positions().rowwise().norm();
  const double mean = r.mean();
  return mean > 0 && (r.array() - mean).abs().maxCoeff() <= 1e-9 * mean ? mean : 0;
}

MeshSequence::MeshSequence(std::optional<Mesh> file, Builtin builtin, int levels, Transforms transforms)
    : file_(std::move(file)), builtin_(std::move(builtin)), levels_(std::max(levels, 1)),
      transforms_(std::move(transforms)) {}

Mesh MeshSequence::level(int level) const {
  Mesh mesh;
  if (file_) {
    if (level == 0) {
      mesh = *file_;
    } else {  // a sphere stays a sphere: new vertices are projected onto it
      RefineOptions r;
      r.radius = sphere_radius(file_->complex());
      r.project_to_sphere = r.radius > 0;
      mesh = refine(*file_, level, r);
    }
  } else {
    mesh = builtin_(level);
  }
  const Transforms& t = transforms_;
  std::ostringstream name;
  name << mesh.source;
  if (!t.stretch.empty()) {
    if (static_cast<Index>(t.stretch.size()) != mesh.vertices.cols())
      throw InputError("--stretch needs one factor per coordinate (" + std::to_string(mesh.vertices.cols()) + ")");
    for (Index c = 0; c < mesh.vertices.cols(); ++c) {
      if (!(t.stretch[c] > 0) || !std::isfinite(t.stretch[c])) throw InputError("--stretch factors must be positive");
      mesh.vertices.col(c) *= t.stretch[c];
    }
    name << " stretched";
    for (double s : t.stretch) name << " " << s;
  }
  if (t.jitter > 0) {
    jitter_vertices(mesh, t.jitter, t.seed + static_cast<unsigned>(level));
    name << " jittered " << t.jitter;
  }
  if (t.scale != 1) {
    if (!(t.scale > 0) || !std::isfinite(t.scale)) throw InputError("--scale must be positive and finite");
    mesh.vertices *= t.scale;
    name << " scaled " << t.scale;
  }
  if (t.translate != 0) {
    mesh.vertices.array() += t.translate;
    name << " translated " << t.translate;
  }
  mesh.source = name.str();
  return mesh;
}

// --- shape classes -----------------------------------------------------------

namespace {

constexpr double pi = 3.14159265358979323846;

// The angle at corner a of triangle abc.
double corner_angle(const Eigen::RowVectorXd& a, const Eigen::RowVectorXd& b, const Eigen::RowVectorXd& c) {
  const Eigen::RowVectorXd u = b - a, v = c - a;
  return std::atan2(std::sqrt(std::max(0.0, u.squaredNorm() * v.squaredNorm() - u.dot(v) * u.dot(v))), u.dot(v));
}

}  // namespace

std::string ShapeClass::str() const {
  if (name.empty()) return "no shape class (dimension other than 2, or 3 in R^3)";
  std::ostringstream out;
  out << name << " (largest angle " << std::setprecision(4) << largest_angle << " deg, " << obtuse << " of "
      << simplices << " obtuse)";
  return out.str();
}

ShapeClass shape_class(const SimplicialComplex& K) {
  ShapeClass shape;
  const int n = K.dimension();
  const IndexMatrixView top = K.simplices(n);
  shape.simplices = top.rows();
  const bool triangles = n == 2, tetrahedra = n == 3 && K.ambient_dimension() == 3;
  if (!triangles && !tetrahedra) return shape;
  const double tolerance = 1e-9;
  double largest = 0;
  for (Index t = 0; t < top.rows(); ++t) {
    double worst = 0;
    if (triangles) {
      for (int i = 0; i < 3; ++i)
        worst = std::max(worst, corner_angle(K.positions().row(top(t, i)), K.positions().row(top(t, (i + 1) % 3)),
                                             K.positions().row(top(t, (i + 2) % 3))));
    } else {
      // The dihedral angle at edge ij is π minus the angle between the
      // outward normals of the two faces opposite k and l.
      Eigen::Vector3d p[4];
      for (int i = 0; i < 4; ++i) p[i] = K.positions().row(top(t, i)).transpose();
      Eigen::Vector3d normal[4];
      for (int k = 0; k < 4; ++k) {
        const int a = (k + 1) % 4, b = (k + 2) % 4, c = (k + 3) % 4;
        Eigen::Vector3d m = (p[b] - p[a]).cross(p[c] - p[a]);
        if (m.dot(p[k] - p[a]) > 0) m = -m;  // away from the opposite vertex
        normal[k] = m;
      }
      for (int k = 0; k < 4; ++k)
        for (int l = k + 1; l < 4; ++l) {
          const double cosine = normal[k].dot(normal[l]) / (normal[k].norm() * normal[l].norm());
          worst = std::max(worst, pi - std::acos(std::clamp(cosine, -1.0, 1.0)));
        }
    }
    if (worst > pi / 2 + tolerance) ++shape.obtuse;
    largest = std::max(largest, worst);
  }
  shape.largest_angle = largest * 180 / pi;
  shape.name = shape.obtuse > 0 ? "obtuse" : largest < pi / 2 - tolerance ? "acute" : "non-obtuse";
  return shape;
}

// --- the result --------------------------------------------------------------

double longest_edge(const SimplicialComplex& K) {
  if (K.dimension() < 1) return 0;
  const IndexMatrixView e = K.simplices(1);
  double h = 0;
  for (Index i = 0; i < e.rows(); ++i) h = std::max(h, (K.positions().row(e(i, 0)) - K.positions().row(e(i, 1))).norm());
  return h;
}

Level describe_level(int level, const Mesh& mesh, const SimplicialComplex& complex) {
  return {level, mesh.source, complex.num_vertices(), longest_edge(complex), shape_class(complex)};
}

Row Study::add_level(int level, const Mesh& mesh, const SimplicialComplex& complex, long long dofs, double build_s) {
  levels.push_back(describe_level(level, mesh, complex));
  Row row;
  row.problem = problem;
  row.mesh = mesh.source;
  row.level = level;
  row.h = levels.back().h;
  row.vertices = complex.num_vertices();
  row.dofs = dofs;
  row.build_s = build_s;
  return row;
}

bool Study::passed() const {
  return std::all_of(checks.begin(), checks.end(), [](const Check& c) { return c.passed; });
}

int Study::exit_status() const {
  return dec::cli::exit_status(rows.empty() ? (levels.empty() ? command : levels.front().mesh) : rows.front().mesh,
                               checks);
}

std::vector<std::string> Study::notes() const {
  std::vector<std::string> notes;
  for (std::size_t i = 1; i < levels.size(); ++i) {
    const ShapeClass &a = levels[i - 1].shape, &b = levels[i].shape;
    if (a.name == b.name) continue;
    notes.push_back("refinement changed the mesh's shape class: level " + std::to_string(levels[i - 1].level) + " " +
                    a.str() + ", level " + std::to_string(levels[i].level) + " " + b.str() +
                    ": orders across these levels compare two families of meshes, not one mesh at two sizes");
  }
  return notes;
}

nlohmann::json Study::to_json() const {
  nlohmann::json shapes = nlohmann::json::array();
  for (const Level& l : levels)
    shapes.push_back({{"level", l.level},
                      {"mesh", l.mesh},
                      {"class", l.shape.name.empty() ? nlohmann::json() : nlohmann::json(l.shape.name)},
                      {"largest_angle_degrees", l.shape.largest_angle},
                      {"obtuse", l.shape.obtuse},
                      {"simplices", l.shape.simplices}});
  nlohmann::json doc{{"schema", schema},
                     {"command", command},
                     {"problem", problem},
                     {"mesh", rows.empty() ? (levels.empty() ? std::string() : levels.front().mesh) : rows.front().mesh},
                     {"runs", rows_json(rows)},
                     {"checks", dec::cli::to_json(checks)},
                     {"passed", passed()},
                     {"warnings", warnings},
                     {"shape_classes", shapes},
                     {"notes", notes()}};
  if (!input.is_null()) doc["input"] = input;
  if (!output.is_null()) doc["output"] = output;
  return doc;
}

void Study::print_runs(std::ostream& out, const std::string& error_name) const {
  print_rows(out, rows, error_name);
  for (const std::string& note : notes()) out << "  note: " << note << "\n";
}

void Study::print_checks(std::ostream& out) const { dec::cli::print_checks(out, checks); }

// --- orders ------------------------------------------------------------------

std::optional<double> fitted_order(const std::vector<double>& h, const std::vector<double>& error) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  int m = 0;
  // The finest three meshes: the coarsest ones (a box with one unknown)
  // are not yet in the asymptotic regime.
  for (std::size_t i = h.size() > 3 ? h.size() - 3 : 0; i < h.size(); ++i) {
    if (!(h[i] > 0) || !(error[i] > 0)) continue;
    const double x = std::log(h[i]), y = std::log(error[i]);
    sx += x, sy += y, sxx += x * x, sxy += x * y, ++m;
  }
  if (m < 2 || sxx * m - sx * sx <= 0) return std::nullopt;
  return (m * sxy - sx * sy) / (m * sxx - sx * sx);
}

Check every_run_ok(const std::vector<Row>& rows, const std::string& name) {
  bool all_ok = true;
  std::string detail = std::to_string(rows.size()) + " runs";
  for (const Row& r : rows) {
    if (all_ok && r.status != "ok")  // the first failure says why (it is the error line's detail)
      detail += "; the first that did not: level " + std::to_string(r.level) + ", " + r.solver + ", " + r.status +
                (r.note.empty() ? "" : ": " + r.note);
    all_ok = all_ok && r.status == "ok";
  }
  return {name, all_ok, detail};
}

Orders fitted_orders(const std::vector<Row>& rows, const std::string& check_name, std::vector<Check>* checks) {
  // Per solver: every level with an error, and those in the asymptotic
  // range (at least asymptotic_unknowns unknowns).
  struct Levels {
    std::vector<double> h, error;
    std::vector<long long> dofs;
    int all = 0;
  };
  std::map<std::string, Levels> per_solver;
  for (const Row& r : rows)
    if (r.status == "ok" && r.relative_l2 >= 0) {
      Levels& l = per_solver[r.solver];
      ++l.all;
      if (r.dofs < asymptotic_unknowns) continue;
      l.h.push_back(r.h);
      l.error.push_back(r.relative_l2);
      l.dofs.push_back(r.dofs);
    }
  Orders orders;
  for (const auto& [solver, l] : per_solver) {
    const auto order = fitted_order(l.h, l.error);
    orders[solver] = order;
    if (!checks || l.all < 3) continue;
    const std::string name = check_name + solver + " is about 2 (>= 1.8)";
    if (!order) {
      std::ostringstream d;
      d << "not applicable: " << l.h.size() << " of " << l.all << " levels have >= " << asymptotic_unknowns
        << " unknowns (the asymptotic range), too few to fit an order; refine further (--refine)";
      checks->push_back({name, true, d.str(), false});
      continue;
    }
    const std::size_t first = l.h.size() > 3 ? l.h.size() - 3 : 0;
    std::ostringstream d;
    d << "fitted over the finest " << l.h.size() - first << " of " << l.all << " levels (those with >= "
      << asymptotic_unknowns << " unknowns: " << l.dofs[first] << " to " << l.dofs.back() << "; h ratios";
    for (std::size_t i = first + 1; i < l.h.size(); ++i) d << ' ' << l.h[i - 1] / l.h[i];
    d << "): " << *order;
    checks->push_back({name, *order >= 1.8, d.str()});
  }
  return orders;
}

nlohmann::json to_json(const Orders& orders) {
  nlohmann::json out = nlohmann::json::object();
  for (const auto& [solver, order] : orders) out[solver] = order ? nlohmann::json(*order) : nlohmann::json();
  return out;
}

namespace {

std::string number_or_empty(double v) { return v < 0 ? "" : csv_number(v); }
std::string order_or_empty(double v) { return std::isnan(v) ? "" : csv_number(v); }

}  // namespace

namespace {

// --residual-plot: log10 of each run's relative residual against the
// iteration, one curve per run with a history (level × solver); a direct
// solve is one point at iteration 0. Long curves get 24 markers, enough to
// tell the shapes apart; the image grows with the legend.
std::string residual_plot_svg(const std::string& command, const std::string& problem, const std::vector<Row>& rows) {
  std::vector<PlotSeries> series;
  bool iterative = false, single = false;
  for (const Row& r : rows) {
    if (r.residual_history.empty()) continue;
    PlotSeries curve{"level " + std::to_string(r.level) + ", " + r.solver, {}, r.residual_history};
    for (std::size_t i = 0; i < r.residual_history.size(); ++i) curve.x.push_back(static_cast<double>(i));
    iterative = iterative || r.residual_history.size() > 1;
    single = single || r.residual_history.size() == 1;
    series.push_back(std::move(curve));
  }
  PlotOptions options;
  options.title = "dec " + command + " " + problem + ": relative residual against iteration (" +
                  (rows.empty() ? std::string() : rows.front().mesh) + " and refinements)";
  options.x_label = "iteration";
  options.y_label = "relative residual |b - Ax| / |b|";
  options.log_x = false;
  options.max_markers = 24;
  options.height = std::max(options.height, 120 + 18 * static_cast<int>(series.size()));
  if (!iterative)
    options.note = "no run kept a history (a direct solve, an eigensolve): one point per run, its final residual";
  else if (single)
    options.note = "a run with one residual (a direct solve) is one point at iteration 0";
  return loglog_svg(series, options);
}

}  // namespace

void write_outputs(const OutputFiles& o, const std::string& command, const std::string& problem,
                   const std::vector<Row>& rows, const std::string& error_name) {
  // One set: a failure to write any of them leaves every one as it was.
  std::vector<std::string> paths, texts;
  if (!o.csv.empty()) {
    CsvTable table({"problem", "mesh", "level", "h", "vertices", "dofs", "solver", "status", "build_s", "factor_s",
                    "solve_s", "total_s", "error_l2", "error_max", "relative_l2", "relative_max", "order_l2",
                    "order_max", "iterations", "residual", "note"});
    for (const Row& r : rows)
      table.add_row({problem, r.mesh, csv_number(r.level), csv_number(r.h), csv_number(r.vertices), csv_number(r.dofs),
                     r.solver, r.status, csv_number(r.build_s), csv_number(r.factor_s), csv_number(r.solve_s),
                     csv_number(r.total_s), number_or_empty(r.error_l2), number_or_empty(r.error_max),
                     number_or_empty(r.relative_l2), number_or_empty(r.relative_max), order_or_empty(r.order_l2),
                     order_or_empty(r.order_max), csv_number(r.iterations), csv_number(r.residual), r.note});
    paths.push_back(o.csv);
    texts.push_back(table.str());
  }
  if (!o.plot.empty()) {
    std::vector<PlotSeries> series;
    std::map<std::string, std::size_t> index;
    for (const Row& r : rows) {
      if (r.status != "ok") continue;
      auto [it, inserted] = index.emplace(r.solver, series.size());
      if (inserted) series.push_back({r.solver, {}, {}});
      series[it->second].x.push_back(r.total_s);
      series[it->second].y.push_back(r.relative_l2);
    }
    const std::string mesh = rows.empty() ? "" : rows.front().mesh;
    paths.push_back(o.plot);
    texts.push_back(loglog_svg(series, {"dec " + command + " " + problem + ": " + error_name + " against run time (" +
                                            mesh + " and refinements)",
                                        "total run time (s): build + factor + solve", error_name + " (relative)"}));
  }
  if (!o.residual_plot.empty()) {
    paths.push_back(o.residual_plot);
    texts.push_back(residual_plot_svg(command, problem, rows));
  }
  io::write_files_atomically(paths, std::vector<std::string_view>(texts.begin(), texts.end()));
}

}  // namespace dec::cli::study
