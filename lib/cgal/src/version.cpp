// The CGAL release of this build (version.hpp): only CGAL's version header.

#include <dec/cgal/version.hpp>

#include <CGAL/version.h>

namespace dec::cgal {

std::string cgal_version() { return CGAL_VERSION_STR; }

}  // namespace dec::cgal
