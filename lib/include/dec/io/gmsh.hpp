#pragma once
/// @file io/gmsh.hpp
/// Gmsh `.msh` ASCII, versions 2.2 and 4.1 (also 2.0 and 2.1, whose ASCII
/// layout is 2.2's), read only. docs/io-volume.md has the details.
///
/// What a file gives:
/// - `vertices`: #nodes × 3, rows in the order of `$Nodes` (always three
///   columns, also when every z is 0: a planar mesh stays embedded in
///   R^3; drop the column yourself for a 2D mesh in R^2). Parametric
///   coordinates of 4.1 nodes are checked and dropped.
/// - `simplices`: the elements of the highest dimension present (points
///   (type 15) < lines (1) < triangles (2) < tetrahedra (4)), in file
///   order; `simplex_labels` their physical tag (2.2: the first tag; 4.1:
///   the first physical tag of the element's entity), 0 when none.
/// - `label_blocks`: one per lower dimension that has elements, named
///   "point", "line" or "triangle", labels = physical tags as above. They
///   must be faces of the top mesh: Mesh::complex() rejects them otherwise.
/// - `label_names`: `$PhysicalNames`, by (dimension, physical tag).
/// - `vertex_ids`: the node tags when they are not 1, 2, …, #nodes in file
///   order (gaps, any order); element node references and messages use
///   tags. `index_base` = 1, `element_name` = "tetrahedron", "triangle"
///   or "line" (Mesh::complex() then names the i-th top element
///   "tetrahedron i", counted from 1 in file order, not by element tag).
///
/// Refused, with a FileError naming the file, the line, the node or element
/// tag and the reason: binary files and other versions (re-save as ASCII
/// 4.1 or 2.2), every element type other than the four above (quadrangles,
/// hexahedra, prisms, pyramids, second- and higher-order elements: named
/// by tag and type, never skipped), partitioned 4.1 files, counts that
/// disagree with the data, unknown or duplicate node tags, NaN/Inf
/// coordinates, truncated or malformed sections. Unknown sections
/// (`$NodeData`, `$Periodic`, …) are skipped to their `$End` marker.
/// A 2.2 element in two physical groups of the top dimension is listed
/// twice by Gmsh; Mesh::complex() then reports duplicate simplices.

#include <dec/mesh.hpp>

#include <iosfwd>
#include <string>

namespace dec::io {

/// @throws FileError naming the file, line, element and reason.
Mesh read_gmsh(const std::string& path);
/// `name` is used in messages and as Mesh::source.
Mesh read_gmsh(std::istream& in, const std::string& name);

}  // namespace dec::io
