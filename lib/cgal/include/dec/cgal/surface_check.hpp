#pragma once
/// @file cgal/surface_check.hpp
/// Is a triangle surface in R^3 the boundary of a volume that Mesh_3 can
/// tetrahedralise? Closed, manifold, consistently oriented, no zero-area
/// face, no self-intersection; and, for information, its orientation
/// against the region it encloses and that region's volume.
///
/// Part of the optional component dec::cgal (CGAL's Polygon_mesh_processing,
/// GPL-3.0-or-later). Nothing here repairs the surface: the checks report,
/// `require_closed_volume_boundary` refuses.
///
/// Numbering in messages and in `SurfaceDefect::vertices`: faces are rows of
/// `Mesh::simplices`, vertices rows of `Mesh::vertices` (0-based) in the
/// fields; messages print them as the file numbers them (`Mesh::index_base`,
/// or `Mesh::vertex_ids` where the file has its own vertex numbers), e.g.
/// "ball.mesh: Triangles 7 [3 9 12]: ...".
///
/// The enclosed region is the one Mesh_3 meshes: the points from which a
/// ray crosses the surface an odd number of times (CGAL::Side_of_triangle_mesh,
/// the inside test of Polyhedral_mesh_domain_3). So nested closed shells
/// enclose the region between them (a sphere inside a sphere gives a
/// hollow ball), and the orientation of the triangles does not change the
/// region: an inward-oriented shell is reported (`inward_components`) but
/// is no obstacle to meshing.

#include <dec/mesh.hpp>
#include <dec/types.hpp>

#include <string>
#include <vector>

namespace dec::cgal {

/// One kind of problem on a surface: how often it occurs and the first
/// occurrence (faces in file order, the edges of a face [v0 v1], [v1 v2],
/// [v2 v0] in that order).
struct SurfaceDefect {
  /// Elements with this problem (edges, vertices, faces, pairs of faces or
  /// components, as the field says); 0 when there is none.
  Index count = 0;
  /// Row of the first face concerned, or −1.
  Index face = -1;
  /// Row of a second face concerned (the other face at a conflicting edge,
  /// the other face of an intersecting pair), or −1.
  Index other_face = -1;
  /// The element: the edge's two vertices, the vertex, or empty for a face
  /// (rows of `Mesh::vertices`).
  std::vector<int> vertices;
  /// One line naming the source, the element in the file's numbering and
  /// the reason; empty when `count` is 0.
  std::string message;
};

/// What `check_surface` found. Counts are of the surface's own elements.
struct SurfaceReport {
  Index triangles = 0;
  Index vertices = 0;    ///< vertices used by some triangle
  Index edges = 0;
  Index components = 0;  ///< components of triangles connected through shared edges
  /// The component of each face, 0 … components − 1, numbered by first
  /// appearance in file order.
  Eigen::VectorXi face_component;

  /// Edges in exactly one triangle. The surface is closed iff count is 0.
  SurfaceDefect boundary_edges;
  /// Edges in three or more triangles.
  SurfaceDefect non_manifold_edges;
  /// Vertices whose triangles do not form one fan (e.g. two spheres
  /// touching at a vertex): `vertices` = {the vertex}.
  SurfaceDefect non_manifold_vertices;
  /// Edges of two triangles that run through it in the same direction
  /// (one of them is flipped): `face` and `other_face` are the two.
  SurfaceDefect orientation_conflicts;
  /// Faces with zero area (collinear corners, exact predicate).
  SurfaceDefect degenerate_faces;
  /// Pairs of faces that intersect other than in a shared vertex or edge
  /// (CGAL::Polygon_mesh_processing::self_intersections); `face` <
  /// `other_face` is the pair that comes first in file order.
  SurfaceDefect self_intersections;
  /// Closed components whose triangles face into the enclosed region
  /// (signed volume of the opposite sign to the region's side): `face` is
  /// the first face of the first one. Allowed for meshing.
  SurfaceDefect inward_components;

  /// The self-intersection test needs an edge-manifold, consistently
  /// orientable surface (it runs on a CGAL::Surface_mesh): false, and
  /// `self_intersections.count` 0, when it could not run.
  bool self_intersection_checked = false;
  /// The orientation and volume need a closed manifold surface without
  /// self-intersections: false (and both left at 0) otherwise.
  bool volume_checked = false;
  /// Volume of the enclosed region (odd crossing parity), > 0.
  double enclosed_volume = 0;

  bool closed() const { return boundary_edges.count == 0; }
  bool manifold() const { return non_manifold_edges.count == 0 && non_manifold_vertices.count == 0; }
  bool consistently_oriented() const { return orientation_conflicts.count == 0; }
  /// Closed, checked, and every component faces out of the enclosed region.
  bool outward_oriented() const { return volume_checked && inward_components.count == 0; }
  bool self_intersecting() const { return self_intersections.count > 0; }
  /// Everything Mesh_3 needs holds (`require_closed_volume_boundary` passes).
  bool meshable() const;
  /// The defect that makes the surface unmeshable, in the order
  /// non-manifold edges, boundary edges, non-manifold vertices,
  /// orientation conflicts, zero-area faces, self-intersections; nullptr
  /// when `meshable()`.
  const SurfaceDefect* first_problem() const;
};

/// Checks a triangle surface in R^3 (#F × 3 `simplices`, #V × 3 `vertices`).
/// @throws InputError (naming `surface.source` and the element) when it is
///         not a surface at all: not triangles in R^3, an index out of
///         range, a vertex repeated in a face, a face given twice, a
///         non-finite coordinate.
SurfaceReport check_surface(const Mesh& surface);

/// @throws InputError with the message of `report.first_problem()` (source,
///         face number and vertices in the file's numbering, reason) unless
///         `report.meshable()`. Nothing is repaired.
void require_closed_volume_boundary(const Mesh& surface, const SurfaceReport& report);
/// As above, checking the surface first (`check_surface`).
void require_closed_volume_boundary(const Mesh& surface);

}  // namespace dec::cgal
