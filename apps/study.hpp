#pragma once
// The study framework the demos are built on (`dec harmonic …`,
// `dec maxwell …`; docs/harmonic.md, "Studies"): a mesh sequence — a source
// (the user's file or a built-in mesh), its refinements and the
// transformations of the stiff and extreme cases — a runner of levels ×
// solvers that records a failed solve as a row and goes on, and a typed
// result whose JSON document and text table are two views of one value.
// A demo is then its assembly and its checks.

#include "commands.hpp"
#include "report.hpp"

#include <dec/mesh.hpp>

#include <nlohmann/json.hpp>

#include <functional>
#include <iosfwd>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace dec::cli::study {

/// One run of a demo (a level and a solver): a row of the table, the CSV
/// and the JSON "runs".
struct Row {
  std::string problem, mesh, solver, status = "ok";
  int level = 0;
  double h = 0;
  long long vertices = 0, dofs = 0;
  double build_s = 0, factor_s = 0, solve_s = 0, total_s = 0;
  double error_l2 = -1, error_max = -1;  // < 0: not known (no exact solution)
  double relative_l2 = -1, relative_max = -1;
  // Against the previous level of the same solver; NaN: none.
  double order_l2 = std::numeric_limits<double>::quiet_NaN(), order_max = std::numeric_limits<double>::quiet_NaN();
  int iterations = 0;
  double residual = 0;
  /// The relative residual after each iteration (solvers::SolveReport::
  /// residual_history): CG's from 1, iterations + 1 entries; a direct
  /// solve's one entry; hodge: the exact part's then the coexact part's
  /// (entries = iterations + the solves made); spectrum and cavity: one
  /// entry, `residual`. Empty: nothing solved (a failed run; the pulse).
  std::vector<double> residual_history;
  std::string note;
};

/// Orders against the previous level of the same solver.
void fill_orders(std::vector<Row>& rows);
nlohmann::json rows_json(const std::vector<Row>& rows);
void print_rows(std::ostream& out, const std::vector<Row>& rows, const std::string& error_name);

// --- the mesh sequence -----------------------------------------------------

/// Transformations applied to every level, in this order: stretch (per
/// axis), jitter (interior vertices moved by up to `jitter` × the shortest
/// edge at the vertex; the boundary stays), scale, translate.
struct Transforms {
  std::vector<double> stretch;  ///< one factor per coordinate, or empty
  double jitter = 0;
  unsigned seed = 1;            ///< the jitter of level l uses seed + l
  double scale = 1;
  double translate = 0;         ///< added to every coordinate
};

/// The shape class of a mesh, from its positions alone (no circumcentre):
/// by the largest angle of its top simplices — triangle angles for n = 2,
/// dihedral angles for n = 3 (in R³) — "acute" (all < 90°), "non-obtuse"
/// (right angles, e.g. the Kuhn grids) or "obtuse". On a non-obtuse mesh
/// the P1 stiffness d0ᵀ⋆1d0 is an M-matrix (a discrete maximum principle);
/// on an obtuse one the circumcentric ⋆1 may go negative. Other
/// dimensions have no class (empty name).
struct ShapeClass {
  std::string name;
  double largest_angle = 0;  ///< degrees
  Index obtuse = 0;          ///< top simplices with an angle > 90°
  Index simplices = 0;
  /// "obtuse (largest angle 112.4°, 31 of 1,024 triangles obtuse)".
  std::string str() const;
};
/// Angles within 1e-9 rad of 90° count as right.
ShapeClass shape_class(const SimplicialComplex& complex);

/// Radius of a sphere centred at the origin through every vertex of a
/// triangle surface in R³ (to 1e-9 relative), or 0.
double sphere_radius(const SimplicialComplex& complex);

/// A source mesh, its refinements and the transformations: level l is
/// the file refined l times (a sphere centred at the origin stays one: new
/// vertices are projected onto it), or `builtin(l)`, then `transforms`.
class MeshSequence {
 public:
  using Builtin = std::function<Mesh(int level)>;
  /// @param[in] file    the user's mesh as read, or none
  /// @param[in] builtin the generated mesh of a level (used without a file)
  /// @param[in] levels  number of meshes, ≥ 1
  MeshSequence(std::optional<Mesh> file, Builtin builtin, int levels, Transforms transforms);
  int levels() const { return levels_; }
  bool from_file() const { return file_.has_value(); }
  /// The user's mesh as read, or null.
  const Mesh* file() const { return file_ ? &*file_ : nullptr; }
  /// The mesh of `level`, its `source` naming the transformations.
  /// @throws InputError for transformations that do not fit the mesh
  ///         (a stretch of the wrong length, a non-positive factor).
  Mesh level(int level) const;

 private:
  std::optional<Mesh> file_;
  Builtin builtin_;
  int levels_;
  Transforms transforms_;
};

// --- the result --------------------------------------------------------------

/// What a study records of each level's mesh.
struct Level {
  int level = 0;
  std::string mesh;
  Index vertices = 0;
  double h = 0;  ///< longest edge
  ShapeClass shape;
};
Level describe_level(int level, const Mesh& mesh, const SimplicialComplex& complex);

/// The part every demo's result shares; the demo adds its own typed fields
/// around it. JSON and text are views of these values (docs/cli-json.md):
/// no view reads the other.
struct Study {
  std::string command, problem;  ///< "harmonic", "poisson"
  std::vector<Level> levels;
  std::vector<Row> rows;
  std::vector<Check> checks;
  std::vector<std::string> warnings;
  nlohmann::json input;   ///< describe_input of the file, or null
  nlohmann::json output;  ///< what -o wrote, or null

  /// Records level `level` (its mesh's shape class and h, from `complex`,
  /// the complex solved on) and returns the row each run of it starts
  /// from: problem, mesh, level, h, vertices, `dofs`, `build_s`.
  Row add_level(int level, const Mesh& mesh, const SimplicialComplex& complex, long long dofs, double build_s);

  bool passed() const;
  /// exit_status(the first mesh, checks): 0, or 1 with one error line.
  int exit_status() const;
  /// "refinement changed the mesh's shape class …", one per change between
  /// consecutive levels: an order across such levels compares meshes of two
  /// families, not one mesh at two sizes.
  std::vector<std::string> notes() const;
  /// The shared keys: schema, command, problem, mesh, runs, checks, passed,
  /// warnings, shape_classes, notes, and input/output when present.
  nlohmann::json to_json() const;
  /// The table of runs (`error_name` heads the error column), then the notes.
  void print_runs(std::ostream& out, const std::string& error_name) const;
  /// The checks, as print_checks.
  void print_checks(std::ostream& out) const;
};

/// Least-squares slope of log(error) against log(h) over the last three
/// points (the finest meshes); nullopt with fewer than two usable points.
std::optional<double> fitted_order(const std::vector<double>& h, const std::vector<double>& error);
/// Levels with fewer unknowns are left out of fitted orders: not yet in
/// the asymptotic range (a 12-unknown mesh gave a per-level order of 7.08).
constexpr long long asymptotic_unknowns = 1000;
/// Per solver, the order fitted over its finest three ok rows with at least
/// asymptotic_unknowns unknowns (fitted_order of h and relative_l2), or
/// none.
using Orders = std::map<std::string, std::optional<double>>;
/// The orders of `rows`. With `checks`, each solver with at least three
/// meshes adds the check "<check_name><solver> is about 2 (>= 1.8)", naming
/// the levels and h ratios fitted over — or, when fewer than two levels are
/// in that range, the same check as not applicable.
Orders fitted_orders(const std::vector<Row>& rows, const std::string& check_name, std::vector<Check>* checks);
nlohmann::json to_json(const Orders& orders);

/// The check `name` that every row's status is "ok", its detail counting
/// the runs and naming the first that was not (level, solver, status, note).
Check every_run_ok(const std::vector<Row>& rows, const std::string& name);

/// Longest edge of a complex (the h of the error tables).
double longest_edge(const SimplicialComplex& complex);

/// The files every demo may write from its rows (empty: not written).
struct OutputFiles {
  std::string csv, plot, residual_plot;
};
/// --csv (one row per run), --plot (the work-precision diagram: the
/// relative L2 error against the total run time, a curve per solver) and
/// --residual-plot; `command` and `problem` name the demo in the titles.
void write_outputs(const OutputFiles& files, const std::string& command, const std::string& problem,
                   const std::vector<Row>& rows, const std::string& error_name);

}  // namespace dec::cli::study
