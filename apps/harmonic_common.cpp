// What the harmonic demos share beyond the study framework (study.hpp):
// their options' mesh sequence, value files, and the outputs (fields, CSV,
// work-precision SVG, pictures).

#include "harmonic.hpp"
#include "petsc_backend.hpp"
#include "report.hpp"

#include <dec/error.hpp>
#include <dec/examples.hpp>
#include <dec/io/atomic_file.hpp>
#include <dec/io/read_file.hpp>
#include <dec/io/vtu.hpp>
#include <dec/refine.hpp>
#include <dec/whitney.hpp>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <map>
#include <random>
#include <sstream>

namespace dec::cli::harmonic {

Eigen::VectorXd read_numbers(const std::string& path, Index count, const std::string& what,
                             const std::string& layout) {
  // Within bounds (a pipe or /dev/zero is refused, not read forever): <dec/io/read_file.hpp>.
  std::istringstream in(io::read_text_file(path));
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

study::MeshSequence mesh_sequence(const Options& o, std::optional<Mesh> file, int default_refine,
                                  study::MeshSequence::Builtin builtin, BuiltinSize builtin_size,
                                  resources::Work work) {
  const int levels = 1 + (o.refine >= 0 ? o.refine : default_refine);
  const resources::Size first =
      file ? resources::Size{static_cast<double>(file->simplices.rows()), file->dimension()} : builtin_size.first;
  const std::string what = (file ? o.input.path : "--n " + std::to_string(builtin_size.n)) + " --refine " +
                           std::to_string(levels - 1);
  resources::check_memory(what, resources::refined(first, levels - 1), work, o.force);
  return study::MeshSequence(std::move(file), std::move(builtin), levels,
                             {o.stretch, o.jitter, o.seed, o.scale, o.translate});
}

CLI::Option* add_star_option(CLI::App* app, InnerProduct& star, const std::vector<InnerProduct>& allowed,
                             const std::string& help) {
  std::map<std::string, InnerProduct> names;
  for (InnerProduct kind : allowed) names[to_string(kind)] = kind;
  return app->add_option("--star", star, help)->transform(CLI::CheckedTransformer(names));
}

std::vector<std::string> solver_names(const Options& o, const std::vector<std::string>& all,
                                      const std::string& petsc_solver) {
  if (o.backend == "petsc") return petsc_backend::backend_solvers(o.solvers, petsc_solver);
  std::vector<std::string> names;
  for (const std::string& s : o.solvers) {
    if (s == "all") names.insert(names.end(), all.begin(), all.end());
    else names.push_back(s);
  }
  if (names.empty()) names.push_back("automatic");
  return names;
}

void write_outputs(const Options& o, const std::string& problem, const std::vector<Row>& rows,
                   const std::string& error_name, const std::string& command) {
  study::write_outputs({o.csv, o.plot, o.residual_plot}, command, problem, rows, error_name);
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
  // Its folder was checked with every output path, before the mesh was read (output_paths.hpp).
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
