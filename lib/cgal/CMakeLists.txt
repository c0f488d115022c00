# dec::cgal: tetrahedralisation with CGAL (GPL-3.0-or-later parts of CGAL:
# Mesh_3, Triangulation_3, Polygon_mesh_processing, Surface_mesh).
#
# CGAL 5.5 is header-only; CGAL::CGAL brings Boost, GMP/MPFR and
# -frounding-math. It is linked PRIVATE: the public headers take and return
# dec::Mesh and never include CGAL, so users of dec::cgal compile none of it.
# CGAL is heavy to compile (the Mesh_3 translation unit takes minutes), so it
# lives in a few translation units, one per CGAL package family:
#   surface_check.cpp   Surface_mesh + Polygon_mesh_processing (checks)
#   tetrahedralize.cpp  Mesh_3 (the only Mesh_3 TU)
#   size_field.cpp      AABB_tree + Spatial_searching (the default sizing field)
#   delaunay.cpp        Delaunay_triangulation_3 / _2
#   version.cpp         CGAL's version string only
if(NOT TARGET CGAL::CGAL)
  find_package(CGAL REQUIRED)
endif()

add_library(dec_cgal
  src/surface_check.cpp
  src/tetrahedralize.cpp
  src/size_field.cpp
  src/delaunay.cpp
  src/version.cpp
)
add_library(dec::cgal ALIAS dec_cgal)
target_include_directories(dec_cgal PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# The core's internal headers (union_find.hpp), not installed.
target_include_directories(dec_cgal PRIVATE ${PROJECT_SOURCE_DIR}/lib/src)
target_link_libraries(dec_cgal PUBLIC dec::dec PRIVATE CGAL::CGAL)
target_compile_features(dec_cgal PUBLIC cxx_std_17)
# Our own code warnings-clean; CGAL's headers come from /usr/include (a
# system directory), so their warnings are not ours.
target_compile_options(dec_cgal PRIVATE $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra -Wpedantic>)
# GCC 12 reports -Wmaybe-uninitialized inside Boost.Graph's adjacency_list
# as instantiated by Polyhedral_mesh_domain_with_features_3 (a middle-end
# warning, so the system-header exemption does not apply); not our code.
set_source_files_properties(src/tetrahedralize.cpp PROPERTIES
  COMPILE_OPTIONS $<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized>)
set_target_properties(dec_cgal PROPERTIES
  EXPORT_NAME cgal
  OUTPUT_NAME dec_cgal
  POSITION_INDEPENDENT_CODE ON
  VERSION ${dec_VERSION}
  SOVERSION ${dec_VERSION_MAJOR}.${dec_VERSION_MINOR}
  WINDOWS_EXPORT_ALL_SYMBOLS ON)

install(TARGETS dec_cgal EXPORT decTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/dec DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
  FILES_MATCHING PATTERN "*.hpp")
