#pragma once
/// @file io/surface.hpp
/// Surface-mesh formats of the core library, read keeping the file's
/// numbering: Wavefront OBJ, OFF (Geomview), PLY (ascii, binary little-
/// and big-endian) and STL (ascii and binary). docs/io-surface.md has the
/// details; in short:
///
/// Numbering. Vertex rows are the file's vertices in file order and top
/// simplices its faces in file order (`vertex_ids` stays empty), except
/// - STL, which has no shared vertices: corners at equal positions are
///   merged into vertices numbered by first appearance (`renumbered`);
/// - polygons triangulated at the user's request
///   (ReadOptions::triangulate, by ear clipping): each polygon's triangles
///   take its place, and `element_name` becomes "triangle";
/// - PLY triangle strips (element tristrips): their triangles follow
///   the faces before them, and `element_name` is "triangle".
/// `index_base` is 1 for OBJ (its indices are 1-based), 0 for the others;
/// `element_name` is "face" (OBJ, OFF, PLY), "line" (an OBJ of `l`
/// elements only) or "facet" (STL); `source` is the path or the name given.
///
/// Checks. Syntax, counts against the data, index ranges, finite
/// coordinates, faces with fewer than three corners or a repeated corner,
/// polygons (unless triangulated), STL facets whose corners merge (zero
/// area). Everything else (duplicate faces, non-manifold edges) is left to
/// Mesh::complex(). Every problem is one FileError naming the file, the
/// line (text) or the element (binary data) and the reason; a count in a
/// file never allocates more than the rest of the file could hold.
///
/// Warnings (Mesh::warnings): everything read but not kept (OBJ w ≠ 1,
/// vertex colours, points, free-form geometry, line elements beside
/// faces; OFF colours and normals), every repair (triangulation, STL
/// merging with its counts) and the object chosen with mesh_name /
/// mesh_index. The unused-vertex warning is read_mesh's, not the readers'.
///
/// ReadOptions: `triangulate` (all formats with polygons), `merge_tolerance`
/// (STL only; the other formats share vertices already and ignore it),
/// `mesh_name` / `mesh_index` (OBJ objects or groups, ascii STL solids; for
/// OFF, PLY and binary STL, which hold one mesh, only index 0 or none).
/// `format` is read_mesh's.

#include <dec/io/mesh_io.hpp>

#include <iosfwd>
#include <string>
#include <string_view>

namespace dec::io {

// --- readers ------------------------------------------------------------
// Each reader comes in three forms: from a path (`source` = the path), and
// from a stream or from the file's bytes in memory, with `name` used in
// messages and as `source`.
// @throws FileError naming the file, line or element, and the reason.

/// Wavefront OBJ: `v x y z [w]` (and `v x y z r g b` colours, ignored with
/// a warning), `f` corners `v`, `v/vt`, `v/vt/vn`, `v//vn`, negative
/// (relative) indices; `l` polylines are the top simplices (segments) of
/// a file without faces, and ignored with a warning beside faces; `p`
/// ignored with a warning; `vt`, `vn`, materials and smoothing groups
/// ignored. Objects: the `o` names, or the `g` names in a file without
/// `o`, in order of first use by an element (mesh_name / mesh_index).
Mesh read_obj(const std::string& path, const ReadOptions& options = {});
Mesh read_obj(std::istream& in, const std::string& name, const ReadOptions& options = {});
Mesh read_obj(std::string_view text, const std::string& name, const ReadOptions& options = {});

/// OFF: headers `[ST][C][N][4][n]OFF` (4OFF: positions in R^4, not
/// homogeneous; nOFF: the dimension follows), `#` comments, the counts
/// line "vertices faces [edges]", one vertex or face per line, faces
/// `k i_1 … i_k [colour…]` with 0-based indices.
Mesh read_off(const std::string& path, const ReadOptions& options = {});
Mesh read_off(std::istream& in, const std::string& name, const ReadOptions& options = {});
Mesh read_off(std::string_view text, const std::string& name, const ReadOptions& options = {});

/// PLY 1.0, ascii, binary_little_endian or binary_big_endian: element
/// `vertex` with scalar x, y, z of any PLY type, element `face` with a
/// list `vertex_indices` (or `vertex_index`) of any integer types; other
/// properties and elements are skipped. Truncated binary data is an error
/// naming the element.
Mesh read_ply(const std::string& path, const ReadOptions& options = {});
Mesh read_ply(std::istream& in, const std::string& name, const ReadOptions& options = {});
Mesh read_ply(std::string_view text, const std::string& name, const ReadOptions& options = {});

/// STL, binary when the size is 84 + 50 × the triangle count of bytes
/// 80–83 (even if the header starts with "solid"), ascii otherwise.
/// Corners at exactly equal positions (−0 = +0) merge into one vertex,
/// numbered by first appearance; with merge_tolerance > 0, so do vertices
/// closer than tolerance × the bounding-box diagonal, transitively
/// (merge_coincident_vertices, io/merge.hpp). A facet whose corners merge
/// is an error (zero area). Ascii files may hold several solids (mesh_name picks
/// the solids of that name, mesh_index the index-th solid).
Mesh read_stl(const std::string& path, const ReadOptions& options = {});
Mesh read_stl(std::istream& in, const std::string& name, const ReadOptions& options = {});
Mesh read_stl(std::string_view bytes, const std::string& name, const ReadOptions& options = {});

// --- writers ------------------------------------------------------------
// Every check comes before the first byte is written: positions finite,
// indices in range, at least one top simplex, the top dimension the format
// holds (triangles; OBJ also line segments), the ambient dimension (2 or 3,
// written with z = 0 for 2; OFF any, as OFF, 4OFF or nOFF) and the fields.
// Ascii numbers carry 17 significant digits, so that reading back gives
// the same doubles bit for bit. Labels (vertex_labels, simplex_labels,
// label_blocks) have no place in these formats and are not written.
// Stream overloads name the output "OBJ output", "OFF output", ... in
// messages. @throws FileError (or InputError from Mesh::complex() when a
// degree-0 field needs the complex and the mesh cannot form one).

/// OBJ, 1-based. Fields: at most one, of degree 0, written as the `vt`
/// u-coordinate of each vertex (v = 0; rows the complex leaves out get
/// NaN) with a comment naming it, so that a viewer maps it to a colour
/// through a 1D texture; every corner is then written `v/vt`.
void write_obj(const std::string& path, const Mesh& mesh, const WriteOptions& options = {});
void write_obj(std::ostream& out, const Mesh& mesh, const WriteOptions& options = {});

/// OFF (4OFF for 4D positions, nOFF for other dimensions but 2 and 3).
/// No fields.
void write_off(const std::string& path, const Mesh& mesh, const WriteOptions& options = {});
void write_off(std::ostream& out, const Mesh& mesh, const WriteOptions& options = {});

/// PLY, ascii or (WriteOptions::binary) binary_little_endian, double x y z
/// and `list uchar int vertex_indices`. Fields: each degree-0 field is a
/// double vertex property named after it (NaN on rows the complex leaves
/// out), each degree-n field a double face property; names must be PLY
/// words (no spaces) distinct from x, y, z and vertex_indices.
void write_ply(const std::string& path, const Mesh& mesh, const WriteOptions& options = {});
void write_ply(std::ostream& out, const Mesh& mesh, const WriteOptions& options = {});

/// STL, ascii (17 digits, one solid "dec") or (WriteOptions::binary)
/// binary, float32, with a header that does not start with "solid".
/// Facet normals are the unit right-hand normals (0 for degenerate
/// triangles). 3D or 2D positions only; binary: each coordinate must fit a
/// float. No fields.
void write_stl(const std::string& path, const Mesh& mesh, const WriteOptions& options = {});
void write_stl(std::ostream& out, const Mesh& mesh, const WriteOptions& options = {});

}  // namespace dec::io
