#pragma once
/// @file io/io_support.hpp (internal)
/// Checks shared by the format writers.

#include <dec/io/mesh_io.hpp>

#include <string>
#include <vector>

namespace dec::io::detail {

/// A built-in format as the registry starts with it.
struct FormatEntry {
  std::string name;
  std::vector<std::string> extensions;  // lower case, no dot
  Reader reader;
  Writer writer;
};

/// The built-in formats of each module (surface_formats.cpp: obj, off, ply, stl;
/// gmsh.cpp, tetgen.cpp, vtu.cpp: the volume formats).
std::vector<FormatEntry> surface_formats();
std::vector<FormatEntry> volume_formats();

/// @throws FileError naming the path and the first field when `options`
/// has fields that `format` cannot hold.
void require_no_fields(const std::string& path, const std::string& format, const WriteOptions& options);

}  // namespace dec::io::detail
