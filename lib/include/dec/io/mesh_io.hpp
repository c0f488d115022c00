#pragma once
/// @file io/mesh_io.hpp
/// Reading and writing meshes by file extension, with a registry that
/// optional components (assimp, CGAL, ...) extend.

#include <dec/mesh.hpp>

#include <functional>
#include <string>
#include <vector>

namespace dec::io {

using Reader = std::function<Mesh(const std::string& path)>;
using Writer = std::function<void(const std::string& path, const Mesh& mesh)>;

/// Registers (or replaces) the reader and/or writer for a format name and
/// its file extensions (lower case, without the dot).
/// An empty reader or writer keeps the one already registered for the
/// format (if any); extensions are added to the format's, and an extension
/// another format had moves to this one. Thread-safe.
void register_format(const std::string& format, const std::vector<std::string>& extensions,
                     Reader reader, Writer writer);

/// Formats that can be read / written, e.g. {"medit"}.
std::vector<std::string> readable_formats();
std::vector<std::string> writable_formats();

/// The format for a path from its extension ("mesh" → "medit"), matched
/// case-insensitively ("x.MESH" works).
/// @throws FileError naming the file for an unknown or missing extension.
std::string format_of(const std::string& path);

/// Reads `path` in `format` (empty: from the extension).
/// @throws FileError for an unknown format or a bad file.
Mesh read_mesh(const std::string& path, const std::string& format = {});
/// Writes `mesh` to `path` in `format` (empty: from the extension).
void write_mesh(const std::string& path, const Mesh& mesh, const std::string& format = {});

}  // namespace dec::io
