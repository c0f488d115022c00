#pragma once
/// @file io/mesh_io.hpp
/// Reading and writing meshes by file extension (or a named format), with
/// a registry that optional components (assimp, CGAL, ...) extend.
///
/// Built-in formats (docs/io.md): Medit `.mesh`; OBJ, OFF, PLY (ascii and
/// binary) and STL (ascii and binary), read keeping the file's numbering;
/// Gmsh `.msh` 2.2 and 4.1 ASCII; TetGen `.node`/`.ele`; VTK `.vtu`
/// (write only). With the assimp component, every other surface format
/// assimp reads (renumbered, see `Mesh::renumbered`).

#include <dec/mesh.hpp>

#include <functional>
#include <string>
#include <vector>

namespace dec::io {

/// What a reader may do beyond reading the file as it is. Every repair is
/// opt-in and reported in Mesh::warnings.
struct ReadOptions {
  /// Format name (see readable_formats()); empty: from the extension.
  std::string format;
  /// Formats without shared vertices (STL, assimp's per-corner output)
  /// merge corners at exactly equal positions. A positive value also
  /// merges positions closer than `merge_tolerance` × the bounding-box
  /// diagonal (reported with the count merged).
  double merge_tolerance = 0;
  /// Polygons with more than three corners are an error unless this is
  /// set (CLI: --triangulate); then each is split into triangles by ear
  /// clipping in its best-fit plane (a convex polygon gives the fan from
  /// its first corner) and the count is reported. A polygon that is not
  /// simple or has zero area is an error naming it.
  bool triangulate = false;
  /// Files holding several meshes (OBJ groups/objects, assimp scenes,
  /// Gmsh entities are not meshes): empty name and index −1 merge them
  /// all; otherwise read only the mesh of that name, or at that index.
  std::string mesh_name;
  int mesh_index = -1;
};

/// A named cochain to write with a mesh, on the complex `Mesh::complex()`
/// builds (its numbering: degree 0 per complex vertex, degree n per top
/// simplex in file order, k in between per complex k-face).
struct Field {
  std::string name;
  int degree = 0;
  Eigen::VectorXd values;
};

struct WriteOptions {
  /// Format name (see writable_formats()); empty: from the extension.
  std::string format;
  /// Cochains to attach (VTU: any degree; PLY/OBJ: degree 0, PLY also
  /// degree n). A format that cannot hold a field is an error naming it.
  std::vector<Field> fields;
  /// PLY/STL: binary (little-endian) instead of ascii.
  bool binary = false;
};

using Reader = std::function<Mesh(const std::string& path, const ReadOptions& options)>;
using Writer = std::function<void(const std::string& path, const Mesh& mesh, const WriteOptions& options)>;

/// Registers (or replaces) the reader and/or writer for a format name and
/// its file extensions (lower case, without the dot).
/// An empty reader or writer keeps the one already registered for the
/// format (if any); extensions are added to the format's, and an extension
/// another format had moves to this one. Thread-safe.
void register_format(const std::string& format, const std::vector<std::string>& extensions,
                     Reader reader, Writer writer);

/// Formats that can be read / written, e.g. {"medit", "obj", ...}.
std::vector<std::string> readable_formats();
std::vector<std::string> writable_formats();

/// The format for a path from its extension ("mesh" → "medit"), matched
/// case-insensitively ("x.MESH" works).
/// @throws FileError naming the file for an unknown or missing extension.
std::string format_of(const std::string& path);

/// Reads `path` (format from options.format, else the extension).
/// @throws FileError for an unknown format or a bad file.
Mesh read_mesh(const std::string& path, const ReadOptions& options = {});
/// Writes `mesh` to `path` (format from options.format, else the extension).
void write_mesh(const std::string& path, const Mesh& mesh, const WriteOptions& options = {});

}  // namespace dec::io
