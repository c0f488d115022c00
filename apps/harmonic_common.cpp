// What the harmonic demos share: the mesh sequence and its transformations,
// the observed order, and the outputs (table, JSON, CSV, work-precision SVG).

#include "harmonic.hpp"
#include "report.hpp"

#include <dec/error.hpp>
#include <dec/examples.hpp>
#include <dec/io/vtu.hpp>
#include <dec/refine.hpp>
#include <dec/whitney.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <random>
#include <sstream>

namespace dec::cli::harmonic {

double longest_edge(const SimplicialComplex& K) {
  if (K.dimension() < 1) return 0;
  const IndexMatrixView e = K.simplices(1);
  double h = 0;
  for (Index i = 0; i < e.rows(); ++i) h = std::max(h, (K.positions().row(e(i, 0)) - K.positions().row(e(i, 1))).norm());
  return h;
}

nlohmann::json fitted_orders(const std::vector<Row>& rows, const std::string& check_name, std::vector<Check>* checks) {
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
  nlohmann::json orders = nlohmann::json::object();
  for (const auto& [solver, l] : per_solver) {
    const auto order = fitted_order(l.h, l.error);
    orders[solver] = order ? nlohmann::json(*order) : nlohmann::json();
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

Eigen::VectorXd read_numbers(const std::string& path, Index count, const std::string& what,
                             const std::string& layout) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot open the " + what + " file");
  std::vector<double> values;
  std::string token;
  while (in >> token) {
    std::size_t used = 0;
    double v = 0;
    try {
      v = std::stod(token, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != token.size() || !std::isfinite(v))
      throw InputError(path + ": value " + std::to_string(values.size() + 1) + " of the " + what + " is '" + token +
                       "', not a finite number");
    values.push_back(v);
    if (static_cast<Index>(values.size()) > count) break;  // too many: said below, without reading on
  }
  if (static_cast<Index>(values.size()) != count)
    throw InputError(path + ": " + (static_cast<Index>(values.size()) > count ? "more than " : "") +
                     std::to_string(std::min<Index>(static_cast<Index>(values.size()), count)) + " " + what +
                     " values " + layout + ", where " + std::to_string(count) + " are needed");
  return Eigen::Map<Eigen::VectorXd>(values.data(), count);
}

double sphere_radius(const SimplicialComplex& K) {
  if (K.dimension() != 2 || K.ambient_dimension() != 3) return 0;
  const Eigen::VectorXd r = K.positions().rowwise().norm();
  const double mean = r.mean();
  return mean > 0 && (r.array() - mean).abs().maxCoeff() <= 1e-9 * mean ? mean : 0;
}

Mesh level_mesh(const Options& o, const Mesh* file_mesh, int level, const std::string& problem) {
  Mesh mesh;
  if (file_mesh) {
    if (level == 0) {
      mesh = *file_mesh;
    } else {  // a sphere stays a sphere: new vertices are projected onto it
      RefineOptions r;
      r.radius = sphere_radius(file_mesh->complex());
      r.project_to_sphere = r.radius > 0;
      mesh = refine(*file_mesh, level, r);
    }
  } else if (problem == "spectrum") {
    mesh = icosphere((o.n > 0 ? o.n : 2) + level);
  } else if (problem == "hodge") {
    const int m = (o.n > 0 ? o.n : 24) << level;
    mesh = torus_surface_staggered(m, m / 2);
  } else {
    mesh = box((o.n > 0 ? o.n : 4) << level, parse_cube_split(o.split));
  }
  std::ostringstream name;
  name << mesh.source;
  if (!o.stretch.empty()) {
    if (static_cast<Index>(o.stretch.size()) != mesh.vertices.cols())
      throw InputError("--stretch needs one factor per coordinate (" + std::to_string(mesh.vertices.cols()) + ")");
    for (Index c = 0; c < mesh.vertices.cols(); ++c) {
      if (!(o.stretch[c] > 0) || !std::isfinite(o.stretch[c])) throw InputError("--stretch factors must be positive");
      mesh.vertices.col(c) *= o.stretch[c];
    }
    name << " stretched";
    for (double s : o.stretch) name << " " << s;
  }
  if (o.jitter > 0) {
    jitter_vertices(mesh, o.jitter, o.seed + static_cast<unsigned>(level));
    name << " jittered " << o.jitter;
  }
  if (o.scale != 1) {
    if (!(o.scale > 0) || !std::isfinite(o.scale)) throw InputError("--scale must be positive and finite");
    mesh.vertices *= o.scale;
    name << " scaled " << o.scale;
  }
  if (o.translate != 0) {
    mesh.vertices.array() += o.translate;
    name << " translated " << o.translate;
  }
  mesh.source = name.str();
  return mesh;
}

CLI::Option* add_star_option(CLI::App* app, InnerProduct& star, const std::vector<InnerProduct>& allowed,
                             const std::string& help) {
  std::map<std::string, InnerProduct> names;
  for (InnerProduct kind : allowed) names[to_string(kind)] = kind;
  return app->add_option("--star", star, help)->transform(CLI::CheckedTransformer(names));
}

std::vector<std::string> solver_names(const Options& o, const std::vector<std::string>& all) {
  std::vector<std::string> names;
  for (const std::string& s : o.solvers) {
    if (s == "all") names.insert(names.end(), all.begin(), all.end());
    else names.push_back(s);
  }
  if (names.empty()) names.push_back("automatic");
  return names;
}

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

namespace {

std::string number_or_empty(double v) { return v < 0 ? "" : csv_number(v); }
std::string order_or_empty(double v) { return std::isnan(v) ? "" : csv_number(v); }

}  // namespace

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

void print_rows(const std::vector<Row>& rows, const std::string& error_name) {
  std::cout << "  level  solver        dofs        h          build_s   factor_s  solve_s   " << std::left
            << std::setw(11) << error_name << std::setw(11) << "rel_max" << "order  status\n";
  for (const Row& r : rows) {
    std::ostringstream line;
    line << std::left << "  " << std::setw(7) << r.level << std::setw(14) << r.solver << std::setw(12) << r.dofs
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
    std::cout << line.str() << "\n";
  }
}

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

void write_outputs(const Options& o, const std::string& problem, const std::vector<Row>& rows,
                   const std::string& error_name, const std::string& command) {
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
    write_text_file(o.csv, table.str());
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
    write_text_file(o.plot, loglog_svg(series, {"dec " + command + " " + problem + ": " + error_name + " against run time (" +
                                                    mesh + " and refinements)",
                                                "total run time (s): build + factor + solve",
                                                error_name + " (relative)"}));
  }
  if (!o.residual_plot.empty()) write_text_file(o.residual_plot, residual_plot_svg(command, problem, rows));
}

std::string weyl_plot_svg(const std::string& title, const std::vector<double>& eigenvalues, double measure, int n,
                          double polarisations, std::size_t kernel) {
  const double pi = 3.14159265358979323846;
  const double ball = n == 1 ? 2 : n == 2 ? pi : 4 * pi / 3;  // ω_n
  PlotSeries computed{"computed", {}, {}}, weyl{"Weyl's law", {}, {}};
  for (std::size_t i = kernel; i < eigenvalues.size(); ++i) {
    const double k = static_cast<double>(i + 1);
    computed.x.push_back(k);
    computed.y.push_back(eigenvalues[i]);  // a value ≤ 0 cannot go on log axes: left out, the image says how many
    weyl.x.push_back(k);
    weyl.y.push_back(4 * pi * pi * std::pow(k / (polarisations * ball * measure), 2.0 / n));
  }
  return loglog_svg({computed, weyl}, {title, "index k", "eigenvalue"});
}

void check_render(const Options& options, int n) {
  if (options.render.empty()) return;
  if (n != 2)
    throw InputError("--render " + options.render + ": pictures are of triangle surfaces; this mesh is " +
                     std::to_string(n) + "-dimensional (use -o OUT.vtu and ParaView)");
  const std::filesystem::path parent = std::filesystem::path(options.render).parent_path();
  if (!parent.empty() && !std::filesystem::is_directory(parent))
    throw InputError("--render " + options.render + ": the folder " + parent.string() + " does not exist");
}

void write_render(const Options& options, const SimplicialComplex& K, const Eigen::VectorXd& values,
                  const std::string& title, const std::string& label) {
  SurfaceField field;
  const PositionMatrix& x = K.positions();
  field.positions.resize(static_cast<std::size_t>(K.num_vertices()));
  for (Index v = 0; v < K.num_vertices(); ++v)
    for (int c = 0; c < 3; ++c) field.positions[static_cast<std::size_t>(v)][c] = c < x.cols() ? x(v, c) : 0.0;
  const IndexMatrixView t = K.simplices(2);
  field.triangles.resize(static_cast<std::size_t>(t.rows()));
  for (Index i = 0; i < t.rows(); ++i) field.triangles[static_cast<std::size_t>(i)] = {t(i, 0), t(i, 1), t(i, 2)};
  field.values.assign(values.data(), values.data() + values.size());
  SurfaceRenderOptions r;
  r.title = title;
  r.colorbar_label = label;
  if (x.cols() < 3) r.azimuth = -90, r.elevation = 90;  // a plane, from above: x right, y up
  write_text_file(options.render, surface_svg(field, r));
}

void check_output(const Options& options, int n) {
  if (options.output.empty()) return;
  const std::string format = io::format_of(options.output);  // FileError for an unknown extension
  const std::string what = "-o " + options.output + ": ";
  if (format != "vtu" && format != "ply" && format != "obj")
    throw InputError(what + "the " + format + " format cannot hold fields; use .vtu (every degree), .ply (vertex "
                            "and face values) or .obj (vertex values)");
  if (format != "vtu" && n != 2)
    throw InputError(what + format + " holds triangle surfaces; this mesh is " + std::to_string(n) +
                     "-dimensional: use .vtu");
  const std::filesystem::path parent = std::filesystem::path(options.output).parent_path();
  if (!parent.empty() && !std::filesystem::is_directory(parent))
    throw InputError(what + "the folder " + parent.string() + " does not exist");
}

nlohmann::json write_output(const Options& options, const Mesh& mesh, const SimplicialComplex& K,
                            std::vector<io::Field> fields) {
  const std::string format = io::format_of(options.output);
  const int n = K.dimension();
  std::vector<io::Field> kept;
  std::vector<std::string> left_out;
  for (io::Field& f : fields) {
    const bool holds = format == "vtu" || f.degree == 0 || (format == "ply" && f.degree == n);
    if (!holds) {
      left_out.push_back(f.name);
      continue;
    }
    if (format == "vtu" && f.degree == 1 && n > 1 && K.has_positions()) {
      const Eigen::MatrixXd X = whitney_sharp(K, f.values);
      const char* axis[] = {"_x", "_y", "_z"};
      for (Index c = 0; c < X.cols() && c < 3; ++c) kept.push_back({f.name + axis[c], n, X.col(c)});
    }
    kept.push_back(std::move(f));
  }
  io::WriteOptions w;
  w.fields = kept;
  w.binary = format == "vtu" && !options.ascii;  // raw appended: several times smaller (ParaView's own default)
  std::vector<std::string> files;
  if (format == "vtu") {
    files = io::write_vtu(options.output, mesh, w);
  } else {
    io::write_mesh(options.output, mesh, w);
    files.push_back(options.output);
  }
  nlohmann::json names = nlohmann::json::array();
  for (const io::Field& f : kept) names.push_back({{"name", f.name}, {"degree", f.degree}});
  if (!options.quiet && !options.json) {
    std::cerr << "dec: wrote " << kept.size() << " fields to " << files.front();
    if (files.size() > 1) std::cerr << " (and " << files.size() - 1 << " more files)";
    if (!left_out.empty())
      std::cerr << "; left out " << left_out.size() << " fields of degrees the " << format << " format cannot hold "
                << "(use .vtu for every degree)";
    std::cerr << "\n";
  }
  return {{"path", options.output}, {"format", format}, {"files", files}, {"fields", names}, {"left_out", left_out}};
}

}  // namespace dec::cli::harmonic
