#pragma once
/// @file cgal/size_field.hpp
/// A mesh sizing field from a closed surface's local feature size: the
/// default target size of `tetrahedralize` (tetrahedralize.hpp).
///
/// The local feature size is estimated by the local thickness of the
/// shape on either side of the surface: at a surface sample x with unit
/// normal n, rays are cast along −n and +n (and four rays 20° around
/// each), and
///
///     lfs(x) ≈ ½ · min( median of the inner rays' first hits,
///                        median of the outer rays' first hits )
///
/// (the shape diameter function of Shapira, Shamir & Cohen-Or, "Consistent
/// mesh partitioning and skeletonisation using the shape diameter
/// function", Visual Computer 24, 2008, taken on both sides). For a smooth
/// surface the inward ray runs through the diameter of the maximal inner
/// ball touching x, so half its length is at least that ball's radius,
/// and equal to it on spheres, cylinders and slabs: a thin part of
/// thickness t gets t/2, a gap of width w between two parts (outside)
/// w/2. Unlike the Amenta–Bern poles (distances to the Voronoi diagram's
/// poles, which approximate the medial axis), it does not fall to 0 at
/// every convex sharp edge of a polyhedron, where the true lfs does and
/// Mesh_3 protects the edge anyway. A ray that leaves the shape counts
/// as infinitely long. Against noise, the estimate at a sample is then
/// the median of the estimates at it and its 8 nearest samples, and at
/// least its distance to the nearest other sample (no feature below the
/// sampling's spacing is resolved; Amenta & Bern, "Surface reconstruction
/// by Voronoi filtering", 1999, epsilon-sampling): a folded triangle of a
/// scan, whose rays hit its neighbours at 1e-5, changes nothing.
///
/// Samples: the surface's vertices plus points on its edges and faces at
/// spacing ≤ `max_size` / 4, so large flat faces (CAD parts) are seen.
///
/// The field, with s_j = `lfs_factor` · lfs(x_j) made `grading`-Lipschitz
/// over the samples (s_j ≤ s_i + grading·|x_i − x_j| between each sample
/// and its 8 nearest, by Dijkstra):
///
///     size(x) = clamp( min over the 8 samples x_j nearest to x of
///                      s_j + grading · |x − x_j|,  min_size, max_size )
///
/// (nearest samples by CGAL's Kd-tree, Orthogonal_k_neighbor_search).
/// Everything is deterministic: the same surface and options give the same
/// field, bit for bit.
///
/// Part of the optional component dec::cgal (CGAL's AABB_tree and
/// Spatial_searching are GPL-3.0-or-later).

#include <dec/mesh.hpp>

#include <Eigen/Core>

#include <memory>

namespace dec::cgal {

/// The constants of the default sizing field. Lengths are absolute.
struct SizeFieldOptions {
  /// Target size per unit of local feature size. 0.5 puts about two
  /// tetrahedra across a part of thickness 2·lfs (so it has interior
  /// vertices) and resolves a gap of width 2·lfs with two facets.
  double lfs_factor = 0.5;
  /// Growth of the size per unit distance from a sample (a Lipschitz
  /// constant, dimensionless): 0.5 lets neighbouring tetrahedra differ in
  /// size by a ratio of about 1.5, which Mesh_3's radius–edge bound of 3
  /// accommodates.
  double grading = 0.5;
  /// Upper clamp h_max; 0: a tenth of the surface's bounding-box diagonal
  /// (the old uniform default size).
  double max_size = 0;
  /// Lower clamp h_min; 0: the smallest size at which the estimated
  /// number of mesh vertices stays within `vertex_budget`, at least
  /// h_max / 1000.
  double min_size = 0;
  /// Vertices the mesh may have (estimated; see SizeField::
  /// estimated_vertices), used to choose h_min when `min_size` is 0.
  /// `tetrahedralize` stops Mesh_3 at twice this many (unless
  /// MeshingOptions::max_vertices is set): with sharp features protected
  /// it then meshes again without protection (announced), else fails.
  /// 20,000: several times cheburashka's 4,808 (refined in 0.4–0.7 s here).
  Index vertex_budget = 20000;
};

/// A sizing field for the region a closed surface encloses (see the file
/// comment). It copies what it needs from the surface: it does not refer
/// to it after construction.
class SizeField {
 public:
  /// @param surface closed triangles in R^3 (#F × 3 simplices), as
  ///        `tetrahedralize` accepts them; vertices no face uses are ignored.
  /// @throws InputError for no triangles, non-finite or negative options,
  ///         or a surface whose bounding box is a point.
  explicit SizeField(const Mesh& surface, const SizeFieldOptions& options = {});
  ~SizeField();
  SizeField(SizeField&&) noexcept;
  SizeField& operator=(SizeField&&) noexcept;
  SizeField(const SizeField&) = delete;
  SizeField& operator=(const SizeField&) = delete;

  /// size(x), within [min_size(), max_size()].
  double operator()(const Eigen::Vector3d& x) const;

  /// #S × 3 sample positions on the surface (its vertices first, in row
  /// order of the vertices the faces use, then edge and face points).
  const Eigen::MatrixX3d& samples() const;
  /// #S local feature size estimates at the samples (+inf where the
  /// median ray left the shape on both sides: a closed surface does not
  /// allow it, but round-off at a grazing ray can).
  const Eigen::VectorXd& local_feature_size() const;
  /// #S values of the field at the samples (clamped).
  const Eigen::VectorXd& sample_size() const;
  double min_size() const;  ///< h_min used
  double max_size() const;  ///< h_max used
  /// Mesh vertices this field should give, estimated from the surface area
  /// and enclosed volume as A_j / (1.2 s_j²) summed over the samples' areas
  /// plus V / (2 s̄³), s̄ the area-weighted cubic mean size at the surface
  /// (the constants fitted on Mesh_3's uniform meshes of a ball and a
  /// cube). An overestimate where the interior is coarser than the surface.
  double estimated_vertices() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace dec::cgal
