#pragma once
/// @file io/vtu.hpp
/// VTK XML UnstructuredGrid (`.vtu`) output with cochains attached, for
/// ParaView and other VTK tools. Write only. docs/io-volume.md has the
/// layout.
///
/// The main file OUT.vtu holds:
/// - Points: every row of `Mesh::vertices`, padded with zeros to 3D
///   (Float64); rows no top simplex uses are kept (the file's numbering).
/// - Cells: the top simplices in file order (VTK_VERTEX 1, VTK_LINE 3,
///   VTK_TRIANGLE 5 or VTK_TETRA 10: 1 to 4 vertices a simplex).
/// - CellData "label": `simplex_labels` (Int32), when present.
/// - PointData "vertex_label": `vertex_labels` (Int32), when present.
/// - Fields (cochains on the complex Mesh::complex() builds): degree 0 as
///   PointData, one value per complex vertex placed at its row
///   (SimplicialComplex::input_vertex()), NaN at unused rows; degree n
///   as CellData, one value per top simplex.
/// Fields of a degree k with 0 < k < n go to OUT.k-forms.vtu next to it
/// (OUT = the path without its `.vtu`): the same Points, the complex's
/// k-simplices as cells in the complex's numbering (lines or triangles,
/// vertices mapped back to rows), those fields as CellData. With any such
/// file, OUT.vtm (a vtkMultiBlockDataSet) lists OUT.vtu and the k-form
/// files, so ParaView opens them together.
///
/// Ascii by default, with 17 significant digits (an exact round trip);
/// `WriteOptions::binary` writes the arrays as appended raw binary
/// (header_type UInt64, the machine's byte order), several times smaller
/// and faster for big meshes. Label blocks are not written.

#include <dec/io/mesh_io.hpp>
#include <dec/mesh.hpp>

#include <string>
#include <vector>

namespace dec::io {

/// Writes `mesh` with `options.fields` (options.format is ignored) and
/// returns the paths written: `path` first, then OUT.k-forms.vtu by
/// increasing k, then OUT.vtm.
/// @throws FileError, before writing anything, naming the path and the
/// reason: vertices of 0 or more than 3 columns, top simplices of more
/// than 4 vertices, an index out of range, a label count that differs
/// from the row count, a field of a degree outside 0..n, of a size other
/// than the complex's count for its degree (naming the field and the
/// expected count), with an empty or repeated name; and when the mesh
/// does not make a complex (only checked when there are fields).
std::vector<std::string> write_vtu(const std::string& path, const Mesh& mesh, const WriteOptions& options = {});

/// The file write_vtu writes the k-form fields to: OUT.k-forms.vtu.
std::string vtu_form_path(const std::string& path, int k);

}  // namespace dec::io
