#pragma once
/// @file cgal/tetrahedralize.hpp
/// Tetrahedral meshes of the volume a closed triangle surface encloses,
/// with CGAL's Mesh_3 (Delaunay refinement; Rineau & Yvinec, "Meshing 3D
/// domains bounded by piecewise smooth surfaces", IMR 2007), on a
/// polyhedral domain with sharp features protected
/// (CGAL::Polyhedral_mesh_domain_with_features_3).
///
/// Part of the optional component dec::cgal (CGAL's Mesh_3 is
/// GPL-3.0-or-later). The API takes and returns dec::Mesh only.
///
/// The region meshed is the one of odd ray-crossing parity
/// (cgal/surface_check.hpp): nested closed shells give the region between
/// them, whatever their orientation. Sharp edges (dihedral angle between
/// the normals of two faces above `feature_angle`) and the corners where
/// they meet are protected: they appear as mesh edges and vertices (a
/// cube keeps its corners exactly and its edges as chains of mesh edges).
/// Mesh_3 approximates the *polyhedral* surface, not a smooth surface it
/// may sample: volumes converge to the polyhedron's.
///
/// Determinism: Mesh_3 draws random numbers (initial points, the
/// perturber). `tetrahedralize` seeds every generator CGAL uses from
/// `MeshingOptions::seed` (CGAL::get_default_random(), the domain's
/// generator) and runs sequentially, and the default size field is
/// deterministic (size_field.hpp), so the same surface, options and CGAL
/// version give the same mesh, bit for bit, as long as no optimiser stops
/// on its time limit. The defaults do set time limits (odt, lloyd 20 s;
/// perturb, exude 10 s), as a bound on the running time: an optimiser that
/// stops on one makes the result depend on the machine's speed, and that
/// is said in the statistics' warnings. A time limit of 0 is none.

#include <dec/cgal/size_field.hpp>
#include <dec/cgal/surface_check.hpp>
#include <dec/mesh.hpp>

#include <Eigen/Core>

#include <cstdint>
#include <string>
#include <vector>

namespace dec::cgal {

/// One of Mesh_3's optimisers (CGAL 5.5 User Manual, Mesh_3 §
/// "Optimization phase"): run in the order odt, lloyd, perturb, exude.
struct OptimiserOptions {
  bool enabled = false;
  /// Seconds; 0: no limit. A limit that is reached makes the result
  /// timing-dependent (and is warned about). MeshingOptions sets defaults.
  double time_limit = 0;
  /// odt, lloyd: iterations at most; 0: CGAL's limit (1000) or
  /// convergence. Ignored by perturb and exude.
  int max_iterations = 0;
  /// perturb, exude: the dihedral angle (degrees) they try to reach for
  /// every tetrahedron; 0: CGAL's default (improve the smallest angle as
  /// far as they can). Ignored by odt and lloyd.
  double sliver_bound = 0;
};

/// Mesh_3's criteria (CGAL::Mesh_criteria_3 named parameters) and the
/// optimisers. Lengths are absolute. A length of 0 is "derived from `size`"
/// as stated; the statistics return the values used.
struct MeshingOptions {
  /// The target edge length h, uniform. 0: a sizing field from the
  /// surface's local feature size (size_field.hpp, with `size_field`'s
  /// constants): h(x) = clamp(0.5·lfs + 0.5·distance, h_min, h_max),
  /// h_max a tenth of the bounding-box diagonal (the old uniform default),
  /// h_min from a budget of 20,000 vertices. Each length below that is 0
  /// then follows the field (h is h(x) at the point Mesh_3 asks about).
  double size = 0;
  /// The sizing field's constants when `size` is 0.
  SizeFieldOptions size_field;
  /// Upper bound on the circumradius of tetrahedra (cell_size); 0: h.
  double cell_size = 0;
  /// Upper bound on the radius of boundary facets' surface Delaunay balls
  /// (facet_size); 0: h.
  double facet_size = 0;
  /// Upper bound on the distance between a boundary facet's circumcentre
  /// and the centre of its surface Delaunay ball (facet_distance); 0: h/10
  /// (the field's h(x)/10 with `size` 0: the surface is followed as
  /// closely, relative to the local size, as before).
  double facet_distance = 0;
  /// Lower bound (degrees) on boundary facets' angles (facet_angle);
  /// termination is guaranteed up to 30; 0: no bound.
  double facet_angle = 25;
  /// Upper bound on tetrahedra's circumradius / shortest edge
  /// (cell_radius_edge_ratio); termination is guaranteed from 2 on;
  /// 0: no bound.
  double cell_radius_edge_ratio = 3;
  /// Upper bound on the length of mesh edges on sharp features (edge_size,
  /// the protecting balls' sizing); 0: h.
  double edge_size = 0;
  /// Edges whose two faces' normals differ by more than this (degrees)
  /// are sharp features; ≤ 0: no features are detected.
  double feature_angle = 60;
  /// When Mesh_3 fails while protecting the sharp features (it does on
  /// some scans), mesh again without protection and say so in the
  /// warnings; false: the failure is an error.
  bool retry_without_features = true;
  /// The boundary of the mesh must have the surface's Betti numbers
  /// (checked exactly): when it does not (the size fused parts of the
  /// surface), halve the size (or the whole size field) and mesh again, at most max_topology_retries
  /// times, each announced in the warnings; then, or with match_topology
  /// false, a mismatch is an error.
  bool match_topology = true;
  int max_topology_retries = 3;
  /// Ask Mesh_3 for a manifold boundary surface (CGAL::parameters::manifold()):
  /// the boundary triangles then form a 2-manifold, as a simplicial
  /// complex for DEC needs.
  bool manifold = true;
  /// Stop with an error when the mesh would need more vertices; 0: no limit.
  Index max_vertices = 0;
  /// The optimisers (perturb and exude on, CGAL's default) with default
  /// time limits in seconds: bounds on the running time that the meshes
  /// of docs/tetrahedralize.md stay well within (perturb took 5.3 s on a
  /// 217-vertex torus and 24 s on a CAD part without a limit).
  OptimiserOptions odt{false, 20};
  OptimiserOptions lloyd{false, 20};
  OptimiserOptions perturb{true, 10};
  OptimiserOptions exude{true, 10};
  /// Seed of every random generator Mesh_3 uses.
  std::uint32_t seed = 0;
};

/// What an optimiser did.
struct OptimiserReport {
  std::string name;     ///< "odt", "lloyd", "perturb", "exude"
  std::string result;   ///< CGAL's return code, e.g. "BOUND_REACHED", "CONVERGENCE_REACHED"
  double seconds = 0;
};

/// The size the mesh was made for.
struct SizeFieldReport {
  /// "uniform" (MeshingOptions::size given) or "lfs" (the sizing field).
  std::string kind = "uniform";
  /// The field h(x) at the surface samples (SizeField::samples); with
  /// "uniform" all three are the size.
  double min = 0, median = 0, max = 0;
  /// "lfs": the clamp [h_min, h_max] and the local feature size estimate
  /// at the samples (its finite values); Mesh_3's vertices that the field should give,
  /// estimated (SizeField::estimated_vertices); the samples; the seconds
  /// the field took to build. 0 with "uniform".
  double min_size = 0, max_size = 0;
  double lfs_min = 0, lfs_median = 0, lfs_max = 0;
  double estimated_vertices = 0;
  Index samples = 0;
  double seconds = 0;
};

/// Figures of a tetrahedralisation.
struct MeshingStatistics {
  Index vertices = 0;            ///< vertices of the tetrahedra
  Index tetrahedra = 0;
  Index boundary_triangles = 0;  ///< the "Triangles" label block
  Index feature_edges = 0;       ///< mesh edges on protected sharp features
  Index corners = 0;             ///< mesh vertices at protected corners
  Index surface_patches = 0;     ///< patches of the surface between sharp features
  double volume = 0;             ///< sum of the tetrahedra's volumes
  double min_dihedral_angle = 0; ///< degrees, over all tetrahedra
  double max_dihedral_angle = 0; ///< degrees
  double refine_seconds = 0;     ///< domain set-up and Delaunay refinement
  double total_seconds = 0;      ///< everything, checks, retries and conversion included
  std::vector<OptimiserReport> optimisers;  ///< those that ran, in order
  /// The options used, derived lengths filled in; with the size field
  /// (`size_field.kind` "lfs"), `size` and the lengths that follow the
  /// field stay 0.
  MeshingOptions options;
  SizeFieldReport size_field;    ///< the size used
  SurfaceReport surface;         ///< the input's checks
  /// What CGAL warned about during the call, one line each (CGAL would
  /// print these on std::cerr; they are collected here instead).
  std::vector<std::string> warnings;
  /// Mesh_3's weight of each output vertex, in the result's vertex order
  /// (#V; length², the power |x − v|² − w): Mesh_3 refines a regular
  /// triangulation, in which protecting balls of sharp features have
  /// weight r² and the sliver exuder "pumps" weights; other vertices have
  /// 0. The tetrahedra are a subcomplex of that regular triangulation, so
  /// `GeometryOptions::vertex_weights` = these gives power duals with no
  /// negative entry on interior simplices (docs/inner-products.md).
  Eigen::VectorXd vertex_weights;
};

/// Tetrahedralises the region enclosed by `surface` (closed triangles in
/// R^3, as `require_closed_volume_boundary` demands).
///
/// Result: `vertices` (#V × 3), `simplices` (#T × 4) positively oriented
/// (det[b−a, c−a, d−a] > 0), every vertex used; `simplex_labels` = Mesh_3's
/// subdomain index (1); one LabelBlock "Triangles" (dimension 2) with the
/// boundary facets, oriented outward (right-hand normal out of the mesh),
/// labels = surface patch index (≥ 1: the parts of the surface between
/// sharp features, so at least one per closed component; all 1 when
/// `feature_angle` ≤ 0); `element_name`
/// "Tetrahedra", `index_base` 0, `source` "tetrahedralize(<surface source>,
/// size=h)" (with the size field "size=lfs field h_min..h_max").
/// Every closed component of the surface gets initial points of its own
/// (a few of its vertices), so none is left out; this is checked.
/// @throws InputError naming the surface's source for an unmeshable
///         surface (see require_closed_volume_boundary), invalid options,
///         an empty result or a component left out (size too large), or
///         `max_vertices` reached.
Mesh tetrahedralize(const Mesh& surface, const MeshingOptions& options = {},
                    MeshingStatistics* statistics = nullptr);

/// The triangle surface of the box [lower, upper] (8 vertices, 12
/// triangles, two per side, outward), source "box_surface(...)".
/// @throws InputError unless lower < upper in every coordinate (finite).
Mesh box_surface(const Eigen::Vector3d& lower, const Eigen::Vector3d& upper);

/// Tetrahedralises the box [lower, upper] with target edge length `h`
/// (overrides `options.size`): `tetrahedralize(box_surface(lower, upper))`.
/// The box's 8 corners are mesh vertices and its 12 edges chains of mesh
/// edges (sharp features at 90°; `options.feature_angle` must stay below
/// 90), so its volume is exact up to round-off.
/// @throws InputError for a bad box, h ≤ 0, or feature_angle ∉ (0, 90).
Mesh tetrahedralize_box(const Eigen::Vector3d& lower, const Eigen::Vector3d& upper, double h,
                        const MeshingOptions& options = {}, MeshingStatistics* statistics = nullptr);

}  // namespace dec::cgal
