#pragma once
/// @file cgal/version.hpp
/// The CGAL release the optional component dec::cgal was built with.

#include <string>

namespace dec::cgal {

/// CGAL's version string at build time, e.g. "5.5.1" (CGAL_VERSION_STR).
/// Meshes from `tetrahedralize` are reproducible for one CGAL version.
std::string cgal_version();

}  // namespace dec::cgal
