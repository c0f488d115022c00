#pragma once
/// @file cgal/delaunay.hpp
/// The Delaunay triangulation of a point set in R^3 (tetrahedra) or R^2
/// (triangles), with CGAL's Delaunay_triangulation_3 / _2 and exact
/// predicates (CGAL::Exact_predicates_inexact_constructions_kernel), so
/// the empty-circumsphere property holds exactly for the input doubles.
/// Degenerate (cospherical / cocircular) configurations are resolved by
/// CGAL's symbolic perturbation: the result is one of the Delaunay
/// triangulations, deterministically.
///
/// Part of the optional component dec::cgal (CGAL's Triangulation_3 is
/// GPL-3.0-or-later).

#include <dec/mesh.hpp>
#include <dec/types.hpp>

namespace dec::cgal {

/// Delaunay triangulation of the rows of `points.vertices` (#V × 3 or
/// #V × 2; the mesh's simplices, if any, are ignored). The result keeps
/// `vertices` exactly as given, in input order (every point is a vertex of
/// the triangulation), `vertex_ids` and `index_base` of the input, and has
/// the finite cells only as `simplices` (#T × 4 or #T × 3), positively
/// oriented (det of the edge vectors from the first vertex > 0); no
/// labels; `element_name` "Tetrahedra" / "Triangles", `source`
/// "delaunay(<points' source>)".
/// @throws InputError naming `points.source`: two points at the same
///         position (naming both, in the file's numbering), fewer than
///         d + 1 affinely independent points (all coplanar / collinear:
///         no d-simplex), a non-finite coordinate, or not 2 or 3 columns.
Mesh delaunay(const Mesh& points);

/// As above for a bare matrix (#V × 3 or #V × 2), source "points";
/// messages name rows 0-based, e.g. "vertex 4 (0.5, 0, 1)".
Mesh delaunay(const PositionMatrix& points);

}  // namespace dec::cgal
