cmake_minimum_required(VERSION 3.20)
project(dec VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Discrete exterior calculus on simplicial complexes")

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  # Geometry kernels are several times faster at -O3 (build notes); Release
  # is CMake's -O3 -DNDEBUG.
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(DEC_BUILD_APPS "Build the dec command-line program" ON)
option(DEC_BUILD_TESTS "Build the GoogleTest suites" ON)
option(DEC_BUILD_BENCHMARKS "Build the Google Benchmark programs" OFF)

include(GNUInstallDirs)

# Optional components. Each defaults to ON when its Debian package is
# installed; set it OFF to build without it, ON to require it.
include(cmake/DecOptionalComponent.cmake)
dec_optional_component(CGAL "CGAL tetrahedralisation (GPL-3.0-or-later)" CGAL)
dec_optional_component(ASSIMP "assimp surface-mesh import" assimp)
dec_optional_component(SUITESPARSE "SuiteSparse sparse direct solvers" SuiteSparse)
dec_optional_component(PETSC "PETSc distributed assembly and solvers under MPI" PETSc)
# The solver component's eigensolvers need Spectra (header-only,
# libspectra-dev) as well.
if(DEC_WITH_SUITESPARSE AND NOT TARGET Spectra::Spectra)
  find_package(spectra 1.0 CONFIG QUIET)
  if(NOT spectra_FOUND)
    get_property(_dec_cached CACHE DEC_WITH_SUITESPARSE PROPERTY VALUE)
    string(TOUPPER "${_dec_cached}" _dec_cached)
    if(_dec_cached STREQUAL "AUTO")
      message(STATUS "SuiteSparse found but Spectra (libspectra-dev) not: building without the solver component")
      set(DEC_WITH_SUITESPARSE OFF)
    else()
      message(FATAL_ERROR "DEC_WITH_SUITESPARSE=ON needs Spectra too (Debian package libspectra-dev)")
    endif()
  endif()
endif()

if(NOT TARGET Eigen3::Eigen)
  find_package(Eigen3 3.4 REQUIRED NO_MODULE)
endif()

add_subdirectory(lib)

if(DEC_BUILD_APPS)
  add_subdirectory(apps)
endif()

if(DEC_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

if(DEC_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()

message(STATUS "dec ${PROJECT_VERSION}: CGAL=${DEC_WITH_CGAL} assimp=${DEC_WITH_ASSIMP} SuiteSparse=${DEC_WITH_SUITESPARSE}")
