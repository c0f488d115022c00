#pragma once
/// @file io/tetgen.hpp
/// TetGen `.node` / `.ele` / `.face` (and Triangle's 2D `.node` / `.ele`),
/// read only. docs/io-volume.md has the details.
///
/// Reading X.node or X.ele reads X.node and X.ele, and X.face when it
/// exists (3D only):
/// - X.node: "#points dim #attributes marker-flag" (the last two may be
///   left out: 0), then "index x y [z] [attributes…] [marker]". dim is 3
///   (TetGen) or 2 (Triangle). The first index, 0 or 1, is the index base;
///   the others must follow consecutively (as both programs require).
///   Attributes are checked and dropped; markers → `vertex_labels`.
/// - X.ele: "#elements nodes-per-element #attributes", then "index n1 …
///   [attributes…]" with dim + 1 nodes (tetrahedra or triangles); 10 (or
///   6 in 2D) nodes, second order, is refused. The first attribute (the
///   region attribute, -A) → `simplex_labels`; it must be an integer,
///   possibly written as a real with no fraction ("2", "2.0"): a
///   fractional value is an error, not rounded. Element indices start at
///   the node file's base and are consecutive.
/// - X.face: "#faces marker-flag", then "index a b c [marker]
///   [adjacent-tet adjacent-tet]" (the two neighbours -nn adds are
///   checked and dropped) → a LabelBlock "face" of dimension 2, labels =
///   markers (empty without them). Faces must be faces of the tetrahedra
///   (Mesh::complex() checks).
/// `#` starts a comment; blank lines are allowed; every record is one
/// line and must have exactly the fields its header declares.
/// Result: `source` = the .ele file, `element_name` = "tetrahedron" or
/// "triangle", `index_base` = the node file's base, `vertex_ids` empty.

#include <dec/mesh.hpp>

#include <iosfwd>
#include <string>

namespace dec::io {

/// `path` is X.node or X.ele (the extension in any letter case); the
/// other files are looked for as X.node, X.ele, X.face (lower case). The
/// .node file is parsed before the .ele file is opened.
/// @throws FileError naming the file, line, element and reason.
Mesh read_tetgen(const std::string& path);
/// From streams; messages name them `name`.node, `name`.ele, `name`.face.
/// `face` may be null.
Mesh read_tetgen(std::istream& node, std::istream& ele, const std::string& name, std::istream* face = nullptr);

}  // namespace dec::io
