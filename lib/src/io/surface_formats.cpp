/// @file io/surface_formats.cpp
/// Registry entries of the surface formats: OBJ, OFF, PLY, STL (obj.cpp,
/// off.cpp, ply.cpp, stl.cpp), each read and written by its path overloads.

#include <dec/io/surface.hpp>

#include "io_support.hpp"

namespace dec::io::detail {
namespace {

// The parameter types pick the path overloads.
FormatEntry entry(const char* name, Mesh (*read)(const std::string&, const ReadOptions&),
                  void (*write)(const std::string&, const Mesh&, const WriteOptions&)) {
  return {name, {name}, read, write};
}

}  // namespace

std::vector<FormatEntry> surface_formats() {
  return {
      entry("obj", read_obj, write_obj),
      entry("off", read_off, write_off),
      entry("ply", read_ply, write_ply),
      entry("stl", read_stl, write_stl),
  };
}

}  // namespace dec::io::detail
