#pragma once
// `dec maxwell <cavity|pulse>`: the electromagnetics demos over the solver
// component (docs/maxwell.md). `cavity` computes the resonances of a
// perfectly conducting cavity on a sequence of meshes against the exact
// (or semi-analytic) values; `pulse` runs the leapfrog at a fraction of its
// certified stability bound and checks energy conservation and the
// frequencies of a probe signal. Both report error against run time as the
// harmonic demos do (table, --json, --csv, --plot).

#include "harmonic.hpp"
#include "maxwell_reference.hpp"

#include <dec/solvers/maxwell.hpp>

#include <optional>
#include <string>
#include <vector>

namespace dec::cli::maxwell {

struct Options {
  /// Mesh input, --refine, --n, --split, --solver, --star, --csv, --plot,
  /// --json, --quiet, --jitter, --seed: as for `dec harmonic`.
  harmonic::Options base;
  std::string domain = "cube";  ///< built-in mesh: cube (unit cube) or square (unit square, E in the plane)
  int modes = 0;                ///< 0: 11 in 3D, 8 in 2D (complete multiplets)
  std::string material = "none";  ///< none, uniform, slab, sphere
  double permittivity = 1e4;      ///< ε inside the material region
  double permeability = 1;        ///< μ everywhere
  double slab_height = 0.5;       ///< slab: ε for (normalised) last coordinate below this
  std::string vtu, slice;         ///< the finest mesh's modes as VTU (cavity: every mode), an SVG slice of the first's |E|
  /// cavity: the inertia count, "mumps" (dec::petsc; the default where
  /// built) or "cholmod" (CHOLMOD's simplicial LDLᵀ).
  std::string inertia = default_inertia();
  static std::string default_inertia() {
#ifdef DEC_CLI_PETSC
    return "mumps";
#else
    return "cholmod";
#endif
  }
  // pulse
  std::vector<double> dt_fractions;  ///< of the certified Δt_max; empty: 0.9
  long long steps = 100000;        ///< at the largest fraction; the others run as long in time
  bool force = false;                ///< run above the bound
  std::string excitation = "pulse";  ///< pulse (initial B = curl of a Gaussian potential) or current (a source on one edge)
  std::string probe_csv;             ///< write the probe signal
  int threads = 1;                   ///< MaxwellLeapfrog::set_threads
};

/// The levels: the file (refined), or the built-in cube (box(n·2^level))
/// or square (kuhn_grid(2, n·2^level)), with the transformations of
/// harmonic::mesh_sequence.
/// The memory of `work` on the finest level is estimated first (resources.hpp):
/// refused unless --force (pulse: its --force also covers this).
study::MeshSequence mesh_sequence(const Options& options, std::optional<Mesh> file, int default_refine,
                                  resources::Work work);
/// Cells per side of the built-in mesh at `level` (0 for a file).
int grid_cells(const Options& options, bool from_file, int level);
/// ε per top simplex of the material option (centroids in the bounding
/// box mapped to the unit cube); empty for "none".
Eigen::VectorXd permittivity(const Options& options, const SimplicialComplex& complex);
/// The cavity of one mesh with the options' star and materials (both
/// validated). Library input errors get the mesh's name in front; the
/// diagonal star with negative ⋆1 entries is refused naming the first one,
/// `consequence` saying what would go wrong.
solvers::MaxwellSystem cavity_system(const Options& options, const Mesh& mesh, const Geometry& geometry,
                                     const std::string& consequence);
/// Reference resonances ω², or empty when none is known for this mesh
/// and material: the unit cube/square (a mesh whose bounding box is the
/// unit box), divided by ε for a uniform material, the slab-loaded cube.
std::vector<ExactMode> reference_modes(const Options& options, const SimplicialComplex& complex, std::size_t count,
                                       std::string& name);
/// The field names' prefix of mode `mode` (1-based) of `count`, with its
/// ω² to 6 digits: "mode03_omega2=29.6088_" (zero-padded to count's digits,
/// so the names sort in mode order).
std::string mode_field_prefix(Index mode, Index count, double omega2);
/// Writes the VTU and/or the SVG slice of |E| (3D: the plane through the
/// middle of the last axis). The VTU has, for each column j of `states`
/// (unknowns × m: the modes, or one field), normalised to max |E| = 1 over
/// the cells: PREFIX abs_E, PREFIX E_x, E_y (, E_z) per cell (least_squares_sharp_columns)
/// and PREFIX E_edges, the edge cochain (in OUT.1-forms.vtu, OUT.vtm
/// listing both), PREFIX = prefixes[j] ("" for one unnamed field). The
/// slice shows the first column. Returns {vtu: {path, files, fields:
/// [{name, degree}]}, slice: path} for what was written, null if nothing.
nlohmann::json write_mode_pictures(const Options& options, const Mesh& mesh, const SimplicialComplex& complex,
                                   const solvers::MaxwellSystem& system, const Eigen::Ref<const Eigen::MatrixXd>& states,
                                   const std::vector<std::string>& prefixes, const std::string& title);
int default_modes(const Options& options, int dimension);
/// Refuses `count` modes (--modes, or its default) beyond what the
/// eigensolver reports on `system`: "--modes 11: box(n=2, kuhn) has 5
/// nonzero cavity modes (...)".
void check_mode_count(int count, const Mesh& mesh, const solvers::MaxwellSystem& system);

int run_cavity(const Options& options);
int run_pulse(const Options& options);

/// The cavity section of `dec demo`: the first modes of box(n) against
/// the exact and the Yee values. Returns the checks, fills `json`.
std::vector<Check> demo_cavity(int n, CubeSplit split, nlohmann::json& json);

}  // namespace dec::cli::maxwell
