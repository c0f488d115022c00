// What the Maxwell demos share: the mesh sequence, the materials, the
// reference resonances, and the pictures of a mode (VTU and an SVG slice).

#include "maxwell.hpp"
#include "report.hpp"

#include <algorithm>

#include <dec/error.hpp>
#include <dec/generators.hpp>
#include <dec/io/vtu.hpp>
#include <dec/refine.hpp>
#include <dec/sharp.hpp>

#include <Eigen/Dense>

#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace dec::cli::maxwell {
namespace {

// Bounding box of the positions: min and extent per coordinate.
std::pair<Eigen::RowVectorXd, Eigen::RowVectorXd> bounds(const SimplicialComplex& K) {
  const Eigen::RowVectorXd lo = K.positions().colwise().minCoeff();
  const Eigen::RowVectorXd hi = K.positions().colwise().maxCoeff();
  return {lo, hi - lo};
}

bool unit_box(const SimplicialComplex& K) {
  const auto [lo, extent] = bounds(K);
  for (Eigen::Index c = 0; c < lo.size(); ++c)
    if (std::abs(lo[c]) > 1e-12 || std::abs(extent[c] - 1) > 1e-12) return false;
  return true;
}

}  // namespace

int default_modes(const Options& o, int dimension) { return o.modes > 0 ? o.modes : (dimension == 2 ? 8 : 11); }

void check_mode_count(int count, const Mesh& mesh, const solvers::MaxwellSystem& system) {
  const Index nonzero = system.unknowns.size() - system.null_space_dimension();
  if (count <= nonzero - 1) return;
  std::ostringstream message;
  message << "--modes " << count << ": " << mesh.source << " has " << nonzero << " nonzero cavity modes ("
          << system.unknowns.size() << " unknown edges less a null space of " << system.null_space_dimension()
          << "), and the eigensolver reports at most " << std::max<Index>(nonzero - 1, 0)
          << ": ask for fewer or refine the mesh";
  throw InputError(message.str());
}

int grid_cells(const Options& o, bool from_file, int level) {
  if (from_file) return 0;
  return (o.base.n > 0 ? o.base.n : 4) << level;
}

study::MeshSequence mesh_sequence(const Options& o, std::optional<Mesh> file, int default_refine,
                                  resources::Work work) {
  if (!file && o.domain == "square" && o.base.split != "kuhn")
    throw InputError("--domain square: the built-in square is the right-triangle (Kuhn) grid; --split ex42 is "
                     "for the cube");
  const int n = grid_cells(o, false, 0);
  const resources::Size first =
      o.domain == "square" ? resources::Size{2.0 * n * n, 2} : resources::Size{6 * std::pow(n, 3.0), 3};
  harmonic::Options base = o.base;
  base.force = base.force || o.force;  // pulse's --force runs above the stability bound and the estimate
  return harmonic::mesh_sequence(base, std::move(file), default_refine, [&o](int level) {
    const int cells = grid_cells(o, false, level);
    return o.domain == "square" ? kuhn_grid(2, cells) : box(cells, parse_cube_split(o.base.split));
  }, {n, first}, work);
}

Eigen::VectorXd permittivity(const Options& o, const SimplicialComplex& K) {
  if (o.material == "none") return {};
  if (!(o.permittivity > 0) || !std::isfinite(o.permittivity)) {
    std::ostringstream message;
    message << "--permittivity " << o.permittivity << ": a material value must be positive and finite";
    throw InputError(message.str());
  }
  const Index T = K.num_top_simplices();
  if (o.material == "uniform") return Eigen::VectorXd::Constant(T, o.permittivity);
  const auto [lo, extent] = bounds(K);
  const int N = K.ambient_dimension();
  const IndexMatrixView top = K.simplices(K.dimension());
  Eigen::VectorXd eps = Eigen::VectorXd::Ones(T);
  for (Index t = 0; t < T; ++t) {
    Eigen::RowVectorXd c = Eigen::RowVectorXd::Zero(N);
    for (Index j = 0; j < top.cols(); ++j) c += K.positions().row(top(t, j));
    c /= static_cast<double>(top.cols());
    const Eigen::RowVectorXd u = (c - lo).cwiseQuotient(extent);  // in the unit box
    const bool inside = o.material == "slab" ? u[N - 1] < o.slab_height
                                             : (u.array() - 0.5).matrix().norm() < 0.25;
    if (inside) eps[t] = o.permittivity;
  }
  return eps;
}

solvers::MaxwellSystem cavity_system(const Options& o, const Mesh& mesh, const Geometry& geometry,
                                     const std::string& consequence) {
  const SimplicialComplex& K = geometry.complex();
  if (!(o.permeability > 0) || !std::isfinite(o.permeability)) {
    std::ostringstream message;
    message << "--permeability " << o.permeability << ": a material value must be positive and finite";
    throw InputError(message.str());
  }
  solvers::MaxwellOptions options;
  // automatic resolves in maxwell_system (negative_cavity_stars); an
  // explicit diagonal star with negative entries is refused here, naming
  // one. (--star galerkin needs no diagonal star at all: none is computed.)
  options.star = o.base.star;
  if (o.base.star == InnerProduct::diagonal) {
    const solvers::NegativeCavityStars negative = solvers::negative_cavity_stars(geometry);
    if (negative.count > 0)
      throw InputError(mesh.source + ": " + std::to_string(negative.count) + " entries of the diagonal stars are " +
                       "negative where the cavity uses them (the first: " + negative.example + ")" + consequence +
                       "; use --star galerkin (or automatic, which does so)");
  }
  options.permittivity = permittivity(o, K);
  if (o.permeability != 1) options.permeability = Eigen::VectorXd::Constant(K.num_top_simplices(), o.permeability);
  solvers::MaxwellSystem system;
  try {
    system = solvers::maxwell_system(geometry, options);
  } catch (const InputError& e) {
    throw InputError(mesh.source + ": " + e.what());
  }
  if (system.negative_mass > 0 && system.diagonal_mass())
    throw InputError(mesh.source + ": " + std::to_string(system.negative_mass) + " of the " +
                     std::to_string(system.unknowns.size()) + " unknown edges have a negative ⋆1 (" +
                     system.negative_mass_edge + ")" + consequence + "; use --star galerkin");
  return system;
}

std::vector<ExactMode> reference_modes(const Options& o, const SimplicialComplex& K, std::size_t count,
                                       std::string& name) {
  name.clear();
  const int n = K.dimension();
  if (!unit_box(K) || K.ambient_dimension() != n || !(o.permeability > 0)) return {};
  std::vector<ExactMode> modes;
  if (o.material == "none" || o.material == "uniform") {
    modes = cavity_exact_modes(n, count);
    const double scale = (o.material == "uniform" ? o.permittivity : 1.0) * o.permeability;
    for (ExactMode& m : modes) m.omega2 /= scale;
    name = n == 3 ? "exact: unit cube, pi^2 (m^2+n^2+p^2)" : "exact: unit square, pi^2 (m^2+n^2)";
    if (scale != 1) name += " / (eps mu)";
  } else if (o.material == "slab" && n == 3) {
    modes = slab_cavity_modes(o.permittivity, o.slab_height, count);
    for (ExactMode& m : modes) m.omega2 /= o.permeability;
    name = "semi-analytic: slab-loaded cube (LSE/LSM modes, transfer matrices)";
  }
  return modes;
}

std::string mode_field_prefix(Index mode, Index count, double omega2) {
  std::ostringstream prefix;
  prefix << "mode" << std::setw(static_cast<int>(std::to_string(count).size())) << std::setfill('0') << mode
         << std::setfill(' ') << "_omega2=" << std::setprecision(6) << omega2 << "_";
  return prefix.str();
}

nlohmann::json write_mode_pictures(const Options& o, const Mesh& mesh, const SimplicialComplex& K,
                                   const solvers::MaxwellSystem& system, const Eigen::Ref<const Eigen::MatrixXd>& states,
                                   const std::vector<std::string>& prefixes, const std::string& title) {
  if (o.vtu.empty() && o.slice.empty()) return nullptr;
  if (static_cast<Eigen::Index>(prefixes.size()) != states.cols())
    throw std::logic_error("write_mode_pictures: one prefix per state");
  // E per cell from the known edges: the unknowns and condensed edges of
  // each state, zero on the wall; the removed edges (cube diagonals, which
  // nothing determines) are left out.
  const std::vector<Eigen::MatrixXd> E = least_squares_sharp_columns(
      K, Eigen::MatrixXd(system.prolongation * (o.vtu.empty() ? states.leftCols(1) : states)), system.removed);
  // Each state normalised to max |E| = 1 over the cells.
  std::vector<Eigen::VectorXd> magnitude;
  std::vector<double> peak;
  for (const Eigen::MatrixXd& field : E) {
    magnitude.push_back(field.rowwise().norm());
    peak.push_back(magnitude.back().maxCoeff() > 0 ? magnitude.back().maxCoeff() : 1);
  }
  const int n = K.dimension();
  nlohmann::json written = nlohmann::json::object();
  if (!o.vtu.empty()) {
    io::WriteOptions w;
    w.binary = !o.base.ascii;  // raw appended: several times smaller, and there is a set of fields per mode
    for (std::size_t m = 0; m < E.size(); ++m) {
      const std::string& prefix = prefixes[m];
      w.fields.push_back({prefix + "abs_E", n, magnitude[m] / peak[m]});
      const char* axis[] = {"E_x", "E_y", "E_z"};
      for (Eigen::Index c = 0; c < E[m].cols() && c < 3; ++c)
        w.fields.push_back({prefix + axis[c], n, E[m].col(c) / peak[m]});
      w.fields.push_back({prefix + "E_edges", 1, system.prolongation * states.col(static_cast<Eigen::Index>(m)) / peak[m]});
    }
    const std::vector<std::string> files = io::write_vtu(o.vtu, mesh, w);
    nlohmann::json names = nlohmann::json::array();
    for (const io::Field& f : w.fields) names.push_back({{"name", f.name}, {"degree", f.degree}});
    written["vtu"] = {{"path", o.vtu}, {"files", files}, {"fields", names}};
  }
  if (!o.slice.empty()) {
    // Sample |E| on a grid over the plane x_{last} = middle (3D) or the
    // whole domain (2D): the cell containing each sample point.
    const auto [lo, extent] = bounds(K);
    const int cells = 240;
    HeatMap map;
    map.columns = map.rows = cells;
    map.values.assign(static_cast<std::size_t>(cells * cells), std::numeric_limits<double>::quiet_NaN());
    map.x_min = lo[0], map.x_max = lo[0] + extent[0], map.y_min = lo[1], map.y_max = lo[1] + extent[1];
    const double z0 = n == 3 ? lo[2] + 0.5 * extent[2] + 1e-9 * extent[2] : 0;
    const IndexMatrixView top = K.simplices(n);
    for (Index t = 0; t < K.num_top_simplices(); ++t) {
      Eigen::MatrixXd X(n + 1, n);
      for (int j = 0; j <= n; ++j) X.row(j) = K.positions().row(top(t, j)).head(n);
      if (n == 3 && (X.col(2).minCoeff() > z0 || X.col(2).maxCoeff() < z0)) continue;
      Eigen::MatrixXd B(n, n);
      for (int j = 0; j < n; ++j) B.col(j) = (X.row(j + 1) - X.row(0)).transpose();
      const Eigen::MatrixXd Binv = B.inverse();
      const int i0 = std::max(0, static_cast<int>(std::floor((X.col(0).minCoeff() - lo[0]) / extent[0] * cells)));
      const int i1 = std::min(cells - 1, static_cast<int>(std::ceil((X.col(0).maxCoeff() - lo[0]) / extent[0] * cells)));
      const int j0 = std::max(0, static_cast<int>(std::floor((X.col(1).minCoeff() - lo[1]) / extent[1] * cells)));
      const int j1 = std::min(cells - 1, static_cast<int>(std::ceil((X.col(1).maxCoeff() - lo[1]) / extent[1] * cells)));
      for (int j = j0; j <= j1; ++j)
        for (int i = i0; i <= i1; ++i) {
          Eigen::VectorXd p(n);
          p[0] = lo[0] + (i + 0.5) / cells * extent[0];
          p[1] = lo[1] + (j + 0.5) / cells * extent[1];
          if (n == 3) p[2] = z0;
          const Eigen::VectorXd lambda = Binv * (p - X.row(0).transpose());
          if (lambda.minCoeff() >= -1e-12 && lambda.sum() <= 1 + 1e-12)
            map.values[static_cast<std::size_t>(j * cells + i)] = magnitude[0][t] / peak[0];
        }
    }
    HeatMapOptions options;
    options.title = title;
    options.x_label = "x";
    options.y_label = "y";
    options.colorbar_label = "|E| / max |E|";
    options.lo = 0;
    options.hi = 1;
    write_text_file(o.slice, heatmap_svg(map, options));
    written["slice"] = o.slice;
  }
  return written;
}

}  // namespace dec::cli::maxwell
