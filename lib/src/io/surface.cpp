/// @file io/surface.cpp
/// OBJ, OFF, PLY and STL readers and writers (in progress).

#include "io_support.hpp"

namespace dec::io::detail {

std::vector<FormatEntry> surface_formats() { return {}; }

}  // namespace dec::io::detail
