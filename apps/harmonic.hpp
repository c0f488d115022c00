#pragma once
// `dec harmonic <poisson|laplace|spectrum|hodge>`: the harmonic demos over
// the solver component (docs/harmonic.md). Each runs a sequence of meshes
// (the mesh and its refinements), solves with one or several solvers,
// and reports error against run time: a table, --json, a CSV row per run
// (--csv) and a work-precision diagram (--plot, SVG).

#include "commands.hpp"
#include "mesh_input.hpp"
#include "resources.hpp"
#include "study.hpp"

#include <dec/generators.hpp>
#include <dec/inner_product.hpp>
#include <dec/io/mesh_io.hpp>
#include <dec/mesh.hpp>

#include <nlohmann/json.hpp>

#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace dec::cli::harmonic {

struct Options {
  MeshInput input;  // the mesh file; empty path = the problem's built-in mesh
  int refine = -1;  // refinement levels after the first mesh; −1 = the problem's default
  int n = 0;        // built-in box: cubes per side of the coarsest mesh (0 = default)
  std::string split = "kuhn";
  std::vector<std::string> solvers;  // method names, or "all"; empty = automatic
  /// suitesparse (the serial solvers) or petsc (--backend petsc: the demo's
  /// PETSc solver unless --solver names PETSc ones; docs/petsc.md).
  std::string backend = "suitesparse";
  // The inner product (inner_product.hpp): automatic picks a positive one per mesh.
  InnerProduct star = InnerProduct::automatic;
  bool json = false, quiet = false;
  bool force = false;  // --force: run even when the memory estimate exceeds what is available (resources.hpp)
  bool progress = false;  // progress lines also under --json (which is otherwise silent on stderr)
  std::string csv, plot;
  std::string residual_plot;  // --residual-plot: log10 relative residual against iteration, a curve per run (SVG)
  std::string output;  // -o: the finest level's fields (write_output)
  bool ascii = false;  // -o OUT.vtu as text (default: raw appended binary)
  std::string render;  // --render: a picture of the finest level's field on a surface (SVG)
  // Mesh transformations, applied to every level (stiff and extreme cases).
  double jitter = 0;     // interior vertices moved by up to this fraction of the shortest edge
  unsigned seed = 1;
  double scale = 1;      // positions multiplied by this
  double translate = 0;  // then this added to every coordinate
  std::vector<double> stretch;  // per-axis factors (needles), applied first
  // poisson
  std::string source = "manufactured", boundary_data = "manufactured";
  // laplace
  std::vector<std::string> dirichlet;  // PART=VALUE
  std::string coefficient = "none";    // none or layered
  double contrast = 1e6;
  // spectrum
  int modes = 0;  // 0: 16, or b0 + 15 on a mesh of more components
  std::string boundary = "natural";  // spectrum: natural (Neumann) or dirichlet (u = 0 on the boundary)
  // hodge
  int degree = 1;
  /// hodge: how the harmonic bases are found (solvers::HarmonicMethod).
  std::string harmonic_method = "automatic";
  /// hodge: the user's form instead of the sampled F: a vector per vertex
  /// row of the mesh file (`field`), or a value per k-simplex in the order
  /// of `dec export`'s simplices<k>.txt (`form`).
  std::string field, form;
};

// --- shared by the problems -------------------------------------------------

/// `count` finite numbers, whitespace separated, from a text file (the
/// value files of --source, --field, --form); the error names the file,
/// the value, and `layout` (what the numbers are for).
Eigen::VectorXd read_numbers(const std::string& path, Index count, const std::string& what, const std::string& layout);
/// The options' mesh sequence: the file (when given) or `builtin`, with
/// --refine levels after the first (default `default_refine`) and the
/// transformations --stretch, --jitter/--seed, --scale, --translate.
/// Before any mesh is built, the finest level's memory for `work` is
/// estimated (resources.hpp) from the file's size or `builtin_size`, the
/// counts of `builtin(0)` (its --n named in a refusal), and the job is
/// refused unless --force.
struct BuiltinSize {
  int n = 0;                // the --n the first level is built with
  resources::Size first;    // its top simplices
};
study::MeshSequence mesh_sequence(const Options& options, std::optional<Mesh> file, int default_refine,
                                  study::MeshSequence::Builtin builtin, BuiltinSize builtin_size,
                                  resources::Work work);
/// "--star NAME" parsed straight into the kind (CLI11 transform); `allowed`
/// lists the names a command takes.
CLI::Option* add_star_option(CLI::App* app, InnerProduct& star, const std::vector<InnerProduct>& allowed,
                             const std::string& help);
/// -o OUT: the fields of the finest level, written on the user's mesh in
/// the file's numbering (docs/harmonic.md, "Output"). `check_output` runs
/// before any solve, once the dimension n is known: the format must hold
/// fields (vtu: every degree; ply: 0-forms on vertices, n-forms on faces;
/// obj: 0-forms; surfaces only for ply and obj) and the folder must exist.
void check_output(const Options& options, int n);
/// Writes `fields` (cochains of `mesh_complex` = mesh.complex(), which the
/// caller has built already): in VTU also each 1-form as
/// per-cell vectors NAME_x, NAME_y, NAME_z (whitney_sharp); fields of a
/// degree the format cannot hold are left out and named. Returns
/// {path, format, files, fields, left_out} for the JSON document and
/// prints one line unless quiet or json.
nlohmann::json write_output(const Options& options, const Mesh& mesh, const SimplicialComplex& mesh_complex,
                            std::vector<io::Field> fields);
/// Whether to show progress on stderr: not with --quiet, and with --json
/// only when --progress asks (docs/cli-json.md: stderr stays empty).
inline bool show_progress(const Options& options) { return !options.quiet && (!options.json || options.progress); }
/// --render FILE.svg: a picture of one vertex field (on the mesh's complex) of
/// a triangle surface, drawn orthographically (surface_svg; a plane from
/// above). `check_render` runs before any solve: a surface (n = 2) only.
void check_render(const Options& options, int n);
void write_render(const Options& options, const SimplicialComplex& mesh_complex, const Eigen::VectorXd& values,
                  const std::string& title, const std::string& label);
/// Method names to run: the --solver list ("all" expanded), or {"automatic"};
/// under --backend petsc the PETSc ones (petsc_backend::backend_solvers
/// with `petsc_solver` the demo's).
std::vector<std::string> solver_names(const Options& options, const std::vector<std::string>& all,
                                      const std::string& petsc_solver = "");
using study::asymptotic_unknowns;
using study::fill_orders;
using study::fitted_order;
using study::fitted_orders;
using study::longest_edge;
using study::Row;
using study::rows_json;
using study::sphere_radius;

/// The plot of a spectrum without reference values (a user's own mesh,
/// where the work-precision diagram would have no point): the computed
/// eigenvalues λ_k against their index k = 1, 2, … on log axes, with
/// Weyl's law λ_k ≈ (2π)² (k / (c ω_n |M|))^{2/n} (ω_n the volume of the
/// unit n-ball, |M| the area or volume, c = 1 for the Laplacian, 2 for
/// Maxwell's curl-curl in 3D: two polarisations), a straight line of slope
/// 2/n. The first `kernel` eigenvalues (zero up to round-off: b0 for the
/// Laplacian) are left out; the indices still count them.
std::string weyl_plot_svg(const std::string& title, const std::vector<double>& eigenvalues, double measure, int n,
                          double polarisations = 1, std::size_t kernel = 0);
/// CSV, plot, residual plot, JSON rows: the outputs every problem writes.
/// `command` names the program's subcommand in the plot title ("harmonic", "maxwell").
void write_outputs(const Options& options, const std::string& problem, const std::vector<Row>& rows,
                   const std::string& error_name, const std::string& command = "harmonic");

int run_poisson(const Options& options, bool laplace);
int run_spectrum(const Options& options);
int run_hodge(const Options& options);

/// The short harmonic section of `dec demo`: Poisson on the demo's box.
/// Returns the check, fills `json`.
Check demo_poisson(int n, CubeSplit split, nlohmann::json& json);

}  // namespace dec::cli::harmonic
