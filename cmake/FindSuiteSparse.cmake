# Debian's SuiteSparse 5.12 ships no CMake config and no pkg-config files
# (build notes), so this module finds the headers and libraries directly.
# Defines SuiteSparse_FOUND, the imported target SuiteSparse::SuiteSparse
# and SuiteSparse_BLAS_VENDOR ("OpenBLAS", or "generic" when only another
# BLAS was found).
#
# BLAS is chosen here, not left to the runtime alternatives: CHOLMOD's
# supernodal factorisation ran 13x faster with OpenBLAS than with the
# reference BLAS (build notes). The libraries link libblas.so.3, which
# Debian's alternatives may point at the reference BLAS; linking
# libopenblas directly makes its symbols the ones that are bound. Set
# BLA_VENDOR before finding the package to choose another vendor.
find_path(SuiteSparse_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse)
set(_ss_libs cholmod umfpack spqr amd camd colamd ccolamd suitesparseconfig)
set(SuiteSparse_LIBRARIES)
set(_ss_missing FALSE)
foreach(_lib IN LISTS _ss_libs)
  find_library(SuiteSparse_${_lib}_LIBRARY ${_lib})
  if(SuiteSparse_${_lib}_LIBRARY)
    list(APPEND SuiteSparse_LIBRARIES ${SuiteSparse_${_lib}_LIBRARY})
  else()
    set(_ss_missing TRUE)
  endif()
endforeach()
if(_ss_missing)
  set(SuiteSparse_LIBRARIES "")
endif()

# BLAS/LAPACK: OpenBLAS first (it carries LAPACK too), then any.
set(_ss_blas "")
if(DEFINED BLA_VENDOR)
  find_package(BLAS QUIET)
  find_package(LAPACK QUIET)
  set(SuiteSparse_BLAS_VENDOR "${BLA_VENDOR}")
else()
  set(BLA_VENDOR OpenBLAS)
  find_package(BLAS QUIET)
  if(BLAS_FOUND)
    find_package(LAPACK QUIET)
    set(SuiteSparse_BLAS_VENDOR OpenBLAS)
  endif()
  unset(BLA_VENDOR)
  if(NOT BLAS_FOUND)
    find_package(BLAS QUIET)
    find_package(LAPACK QUIET)
    set(SuiteSparse_BLAS_VENDOR generic)
  endif()
endif()
if(BLAS_FOUND)
  set(_ss_blas ${LAPACK_LIBRARIES} ${BLAS_LIBRARIES})
endif()

include(FindPackageHandleStandardArgs)
find_package_handle_standard_args(SuiteSparse REQUIRED_VARS SuiteSparse_INCLUDE_DIR SuiteSparse_LIBRARIES)
if(SuiteSparse_FOUND AND NOT TARGET SuiteSparse::SuiteSparse)
  add_library(SuiteSparse::SuiteSparse INTERFACE IMPORTED)
  # BLAS first: its symbols are then bound before libblas.so.3's.
  set_target_properties(SuiteSparse::SuiteSparse PROPERTIES
    INTERFACE_INCLUDE_DIRECTORIES "${SuiteSparse_INCLUDE_DIR}"
    INTERFACE_LINK_LIBRARIES "${_ss_blas};${SuiteSparse_LIBRARIES};${_ss_blas}")
endif()
unset(_ss_blas)
unset(_ss_libs)
unset(_ss_missing)
