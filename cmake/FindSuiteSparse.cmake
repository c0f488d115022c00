# Debian's SuiteSparse 5.12 ships no CMake config and no pkg-config files
# (build notes), so this module finds the headers and libraries directly.
# Defines SuiteSparse_FOUND and the imported target SuiteSparse::SuiteSparse.
find_path(SuiteSparse_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse)
set(_ss_libs cholmod umfpack spqr amd camd colamd ccolamd suitesparseconfig)
set(SuiteSparse_LIBRARIES)
foreach(_lib IN LISTS _ss_libs)
  find_library(SuiteSparse_${_lib}_LIBRARY ${_lib})
  if(SuiteSparse_${_lib}_LIBRARY)
    list(APPEND SuiteSparse_LIBRARIES ${SuiteSparse_${_lib}_LIBRARY})
  else()
    set(_ss_missing TRUE)
  endif()
endforeach()
include(FindPackageHandleStandardArgs)
if(_ss_missing)
  set(SuiteSparse_LIBRARIES "")
endif()
find_package_handle_standard_args(SuiteSparse REQUIRED_VARS SuiteSparse_INCLUDE_DIR SuiteSparse_LIBRARIES)
if(SuiteSparse_FOUND AND NOT TARGET SuiteSparse::SuiteSparse)
  find_package(BLAS QUIET)
  find_package(LAPACK QUIET)
  add_library(SuiteSparse::SuiteSparse INTERFACE IMPORTED)
  set_target_properties(SuiteSparse::SuiteSparse PROPERTIES
    INTERFACE_INCLUDE_DIRECTORIES "${SuiteSparse_INCLUDE_DIR}"
    INTERFACE_LINK_LIBRARIES "${SuiteSparse_LIBRARIES};${LAPACK_LIBRARIES};${BLAS_LIBRARIES}")
endif()
