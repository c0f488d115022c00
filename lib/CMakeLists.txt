# The core library: needs Eigen only.
include(CMakePackageConfigHelpers)

add_library(dec
  src/complex.cpp
  src/local_faces.cpp
  src/face_sort.cpp
  src/cochain.cpp
  src/mesh.cpp
  src/generators.cpp
  src/examples.cpp
  src/refine.cpp
  src/de_rham.cpp
  src/homotopy.cpp
  src/smith_normal_form.cpp
  src/geometry.cpp
  src/whitney.cpp
  src/sharp.cpp
  src/wedge.cpp
  src/constant_forms.cpp
  src/flat.cpp
  src/contraction.cpp
  src/calculus.cpp
  src/flows.cpp
  src/intrinsic.cpp
  src/inner_product.cpp
  src/io/atomic_file.cpp
  src/io/mapped_file.cpp
  src/io/read_file.cpp
  src/io/medit.cpp
  src/io/mesh_io.cpp
  src/io/merge.cpp
  src/io/surface_support.cpp
  src/io/ear_clipping.cpp
  src/io/surface_formats.cpp
  src/io/obj.cpp
  src/io/off.cpp
  src/io/ply.cpp
  src/io/stl.cpp
  src/io/volume_formats.cpp
  src/io/gmsh.cpp
  src/io/tetgen.cpp
  src/io/vtu.cpp
)
add_library(dec::dec ALIAS dec)
target_include_directories(dec PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
find_package(Threads REQUIRED)  # the parallel per-simplex loops (src/parallel.hpp)
target_link_libraries(dec PUBLIC Eigen3::Eigen PRIVATE Threads::Threads)
target_compile_features(dec PUBLIC cxx_std_17)
target_compile_options(dec PRIVATE $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra -Wpedantic>)
set_target_properties(dec PROPERTIES POSITION_INDEPENDENT_CODE ON)
# Static by default; BUILD_SHARED_LIBS=ON builds libdec.so.MAJOR.MINOR
# (0.x: the ABI may change with every minor version), default visibility.
set_target_properties(dec PROPERTIES
  VERSION ${dec_VERSION}
  SOVERSION ${dec_VERSION_MAJOR}.${dec_VERSION_MINOR}
  WINDOWS_EXPORT_ALL_SYMBOLS ON)

# <dec/version.hpp>: version and built components, generated into the
# build tree (never the source tree) and installed with the headers.
foreach(_c CGAL ASSIMP SUITESPARSE PETSC)
  if(DEC_WITH_${_c})
    set(DEC_WITH_${_c}_BOOL ON)
  else()
    set(DEC_WITH_${_c}_BOOL OFF)
  endif()
endforeach()
configure_file(${PROJECT_SOURCE_DIR}/cmake/version.hpp.in
  ${PROJECT_BINARY_DIR}/include/dec/version.hpp @ONLY)

# Installation and the exported package: find_package(dec) + dec::dec
# (README "Using dec from your CMake project").
set(DEC_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/dec)
install(TARGETS dec EXPORT decTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/dec DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
  FILES_MATCHING PATTERN "*.hpp")
install(FILES ${PROJECT_BINARY_DIR}/include/dec/version.hpp
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/dec)
install(EXPORT decTargets NAMESPACE dec:: FILE decTargets.cmake
  DESTINATION ${DEC_INSTALL_CMAKEDIR})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/decConfig.cmake.in
  ${PROJECT_BINARY_DIR}/decConfig.cmake
  INSTALL_DESTINATION ${DEC_INSTALL_CMAKEDIR})
if(dec_VERSION_MAJOR EQUAL 0)
  set(_dec_compat SameMinorVersion)  # 0.x: minor versions may break the API
else()
  set(_dec_compat SameMajorVersion)
endif()
write_basic_package_version_file(${PROJECT_BINARY_DIR}/decConfigVersion.cmake
  VERSION ${dec_VERSION} COMPATIBILITY ${_dec_compat})
install(FILES ${PROJECT_BINARY_DIR}/decConfig.cmake ${PROJECT_BINARY_DIR}/decConfigVersion.cmake
  DESTINATION ${DEC_INSTALL_CMAKEDIR})
if(DEC_WITH_SUITESPARSE)
  # decConfig.cmake finds SuiteSparse with this module (no upstream config).
  install(FILES ${PROJECT_SOURCE_DIR}/cmake/FindSuiteSparse.cmake
    DESTINATION ${DEC_INSTALL_CMAKEDIR})
endif()
if(DEC_WITH_PETSC)
  # decConfig.cmake finds PETSc, SLEPc and MPI with this module (PETSc and
  # SLEPc ship pkg-config files, no CMake config).
  install(FILES ${PROJECT_SOURCE_DIR}/cmake/FindPETSc.cmake DESTINATION ${DEC_INSTALL_CMAKEDIR})
endif()

# Optional components: separate libraries (dec::cgal, dec::assimp), so the
# core's dependencies stay Eigen alone (and its licence simple).
if(DEC_WITH_CGAL)
  add_subdirectory(cgal)
endif()
if(DEC_WITH_ASSIMP)
  add_subdirectory(assimp)
endif()
if(DEC_WITH_SUITESPARSE)
  add_subdirectory(suitesparse)
endif()
if(DEC_WITH_PETSC)
  add_subdirectory(petsc)
endif()
