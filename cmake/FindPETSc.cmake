# FindPETSc: Debian's petsc-dev and slepc-dev through their pkg-config
# files (neither ships a CMake package), with MPI (C API, from C++) from
# CMake's FindMPI. Defines PETSc_FOUND and the imported target
# PETSc::PETSc (PETSc + SLEPc + MPI's C interface): dec::petsc's
# eigensolvers are SLEPc's, so the component needs both.
find_package(PkgConfig QUIET)
if(PkgConfig_FOUND)
  pkg_check_modules(PC_PETSc QUIET IMPORTED_TARGET PETSc)
  pkg_check_modules(PC_SLEPc QUIET IMPORTED_TARGET SLEPc)
endif()
set(MPI_CXX_SKIP_MPICXX ON)  # the C API from C++, without the deprecated C++ bindings
find_package(MPI QUIET COMPONENTS CXX)
include(FindPackageHandleStandardArgs)
find_package_handle_standard_args(PETSc REQUIRED_VARS PC_PETSc_FOUND PC_SLEPc_FOUND MPI_CXX_FOUND
                                  VERSION_VAR PC_PETSc_VERSION)
if(PETSc_FOUND AND NOT TARGET PETSc::PETSc)
  add_library(PETSc::PETSc INTERFACE IMPORTED)
  target_link_libraries(PETSc::PETSc INTERFACE PkgConfig::PC_SLEPc PkgConfig::PC_PETSc MPI::MPI_CXX)
endif()
