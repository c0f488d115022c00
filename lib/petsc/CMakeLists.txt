# dec::petsc: DEC operators assembled per partition of the top simplices
# as PETSc MPIAIJ matrices, and PETSc's solvers (CG + hypre BoomerAMG)
# under MPI (docs/petsc.md). First stage: every rank holds the whole
# complex; built in the build tree only (not installed or exported yet).
if(NOT TARGET PETSc::PETSc)
  list(APPEND CMAKE_MODULE_PATH "${PROJECT_SOURCE_DIR}/cmake")
  find_package(PETSc REQUIRED)
endif()
add_library(dec_petsc src/petsc.cpp src/eigen.cpp)
add_library(dec::petsc ALIAS dec_petsc)
target_include_directories(dec_petsc PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(dec_petsc PUBLIC dec::dec PETSc::PETSc)
target_compile_options(dec_petsc PRIVATE $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra -Wpedantic>)
