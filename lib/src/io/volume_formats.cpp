/// @file io/volume_formats.cpp
/// Registry entries of the volume formats: Gmsh (read), TetGen (read),
/// VTU (write). Their read options (merging, triangulation, mesh
/// selection) do not apply: these formats share vertices, hold simplices
/// only and one mesh per file.

#include <dec/io/gmsh.hpp>
#include <dec/io/tetgen.hpp>
#include <dec/io/vtu.hpp>

#include "io_support.hpp"

namespace dec::io::detail {

std::vector<FormatEntry> volume_formats() {
  return {
      {"gmsh", {"msh"}, [](const std::string& path, const ReadOptions&) { return read_gmsh(path); }, nullptr},
      {"tetgen",
       {"node", "ele"},
       [](const std::string& path, const ReadOptions&) { return read_tetgen(path); },
       nullptr},
      {"vtu",
       {"vtu"},
       nullptr,
       [](const std::string& path, const Mesh& mesh, const WriteOptions& options) { write_vtu(path, mesh, options); }},
  };
}

}  // namespace dec::io::detail
