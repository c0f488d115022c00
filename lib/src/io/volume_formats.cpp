/// @file io/volume_formats.cpp
/// Registry entries of the volume formats (Gmsh, TetGen, VTU) (in progress).

#include "io_support.hpp"

namespace dec::io::detail {

std::vector<FormatEntry> volume_formats() { return {}; }

}  // namespace dec::io::detail
