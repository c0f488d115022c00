# dec::petsc: DEC operators assembled per partition of the top simplices
# as PETSc MPIAIJ matrices, PETSc's solvers (CG + hypre BoomerAMG / AMS),
# SLEPc's eigensolvers and MUMPS's inertia, under MPI (docs/petsc.md).
# First stage: every rank holds the whole complex. PETSc is public (the
# header <dec/petsc.hpp> uses its types), so users link PETSc, SLEPc and
# MPI through this target.
if(NOT TARGET PETSc::PETSc)
  list(APPEND CMAKE_MODULE_PATH "${PROJECT_SOURCE_DIR}/cmake")
  find_package(PETSc REQUIRED)
endif()
add_library(dec_petsc src/petsc.cpp src/eigen.cpp)
add_library(dec::petsc ALIAS dec_petsc)
set_target_properties(dec_petsc PROPERTIES EXPORT_NAME petsc POSITION_INDEPENDENT_CODE ON
  VERSION ${dec_VERSION} SOVERSION ${dec_VERSION_MAJOR}.${dec_VERSION_MINOR})
# The core's internal rayleigh_ritz.hpp, shared with dec::suitesparse.
target_include_directories(dec_petsc PRIVATE ${PROJECT_SOURCE_DIR}/lib/src)
target_include_directories(dec_petsc PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(dec_petsc PUBLIC dec::dec PETSc::PETSc)
target_compile_options(dec_petsc PRIVATE $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra -Wpedantic>)
install(TARGETS dec_petsc EXPORT decTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/dec DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.hpp")
