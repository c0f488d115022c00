#pragma once
/// @file io/medit.hpp
/// Medit `.mesh` ASCII (INRIA MeshVersionFormatted 1 and 2), read and write.
///
/// Reading: the highest-dimensional simplicial block (Tetrahedra, else
/// Triangles, else Edges) gives the top simplices; lower-dimensional
/// blocks are kept as LabelBlocks (boundary / subdomain labels, as CGAL
/// writes them), every element reference as a label. Vertex and element
/// numbers in the file are 1-based and converted to 0-based; messages use
/// the file's 1-based numbers. Non-simplicial blocks (Quadrilaterals,
/// Hexahedra, Prisms) and unknown keywords are errors, not skipped.
/// Blocks of vertex or edge lists with no geometry meaning for the complex
/// (Corners, RequiredVertices, Ridges, RequiredEdges) are skipped only
/// after checking their indices.
///
/// Details of the reader:
/// - Keywords match case-insensitively; `#` starts a comment to the end of
///   the line; `End` is optional and anything after it is ignored.
/// - Dimension must be 2 or 3 and come before Vertices; element blocks
///   must come after Vertices; a keyword may appear only once.
/// - Empty element blocks (count 0) are dropped: they neither choose the
///   top dimension nor become label blocks. No non-empty Edges, Triangles
///   or Tetrahedra is an error (empty mesh).
/// - Checked here: syntax, counts, vertex indices in 1..#V, finite
///   coordinates. Left to Mesh::complex(): repeated vertices inside an
///   element, duplicate elements.
/// - Result: `source` = the path or name given, `element_name` = the top
///   block's keyword, `index_base` = 1, labels = the references (never
///   empty).

#include <dec/mesh.hpp>

#include <iosfwd>
#include <string>

namespace dec::io {

/// @throws FileError naming the file, line and reason.
Mesh read_medit(const std::string& path);
/// `name` is used in messages.
Mesh read_medit(std::istream& in, const std::string& name);

/// Writes MeshVersionFormatted 2 with full double precision (round trip
/// exact). Missing labels are written as 0. Label blocks are written under
/// the keyword of their dimension (not their `name`), in increasing
/// dimension with the top simplices. @throws FileError, before writing
/// anything, for what Medit cannot hold or read_medit would reject:
/// vertices not 2D/3D, top dimension not 1..3, an index out of range, a
/// non-finite coordinate, a label count that differs from the row count,
/// two blocks of one dimension. The stream overload names the output
/// "Medit output" in messages.
void write_medit(const std::string& path, const Mesh& mesh);
void write_medit(std::ostream& out, const Mesh& mesh);

}  // namespace dec::io
