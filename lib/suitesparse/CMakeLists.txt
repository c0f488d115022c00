# dec::suitesparse: sparse linear solvers (docs/solvers.md) with
# SuiteSparse backends (CHOLMOD, UMFPACK, SPQR) next to Eigen's CG and
# SimplicialLDLT. SuiteSparse stays private: the public headers include
# only Eigen and dec, so users need no SuiteSparse include path.
if(NOT TARGET SuiteSparse::SuiteSparse)
  list(APPEND CMAKE_MODULE_PATH "${PROJECT_SOURCE_DIR}/cmake")
  find_package(SuiteSparse REQUIRED)
endif()
if(NOT SuiteSparse_BLAS_VENDOR STREQUAL "OpenBLAS")
  message(STATUS "dec::suitesparse: OpenBLAS not found, linking BLAS '${BLAS_LIBRARIES}' "
                 "(CHOLMOD is ~13x slower with the reference BLAS: install libopenblas-dev)")
endif()
# Spectra (libspectra-dev, header-only) for the shift-invert Lanczos of
# src/eigen.cpp; private, and only its headers are used.
if(NOT TARGET Spectra::Spectra)
  find_package(spectra 1.0 CONFIG REQUIRED)
endif()
add_library(dec_suitesparse
  src/linear_solver.cpp
  src/cholmod_backend.cpp
  src/umfpack_backend.cpp
  src/spqr_backend.cpp
  src/eigen_backends.cpp
  src/dirichlet.cpp
  src/eigen.cpp
  src/hodge.cpp
  src/maxwell.cpp)
add_library(dec::suitesparse ALIAS dec_suitesparse)
set_target_properties(dec_suitesparse PROPERTIES EXPORT_NAME suitesparse POSITION_INDEPENDENT_CODE ON
  VERSION ${dec_VERSION} SOVERSION ${dec_VERSION_MAJOR}.${dec_VERSION_MINOR})
# The core's internal rayleigh_ritz.hpp, shared with dec::petsc.
target_include_directories(dec_suitesparse PRIVATE ${PROJECT_SOURCE_DIR}/lib/src)
target_include_directories(dec_suitesparse PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
find_package(Threads REQUIRED)  # MaxwellLeapfrog::set_threads
target_link_libraries(dec_suitesparse PUBLIC dec::dec PRIVATE Threads::Threads SuiteSparse::SuiteSparse
  $<BUILD_INTERFACE:Spectra::Spectra>)  # header-only: nothing to export
target_compile_options(dec_suitesparse PRIVATE $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra -Wpedantic>)
install(TARGETS dec_suitesparse EXPORT decTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/dec DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.hpp")
