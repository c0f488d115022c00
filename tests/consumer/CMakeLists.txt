# A project that uses an installed dec, as another project would:
#
#   cmake -S tests/consumer -B <dir> -DCMAKE_PREFIX_PATH=<dec prefix>
#
# Run by the "package" CTest test (tests/consumer/run.cmake).
#   WANT_COMPONENT  components to require, e.g. CGAL (a ;-list)
#   WANT_VERSION    the version to ask for (default 0.1)
cmake_minimum_required(VERSION 3.20)
project(dec_consumer LANGUAGES CXX)

set(WANT_VERSION 0.1 CACHE STRING "dec version to require")
set(WANT_COMPONENT "" CACHE STRING "dec components to require")

if(WANT_COMPONENT)
  find_package(dec ${WANT_VERSION} REQUIRED COMPONENTS ${WANT_COMPONENT})
else()
  find_package(dec ${WANT_VERSION} REQUIRED)
endif()
message(STATUS "consumer: dec ${dec_VERSION} at ${dec_DIR}: CGAL=${dec_WITH_CGAL} assimp=${dec_WITH_ASSIMP} SuiteSparse=${dec_WITH_SUITESPARSE} PETSc=${dec_WITH_PETSC}")

# Every installed public header compiles on its own (none needs a file
# that was not installed, or an include path the package does not give).
get_target_property(_inc dec::dec INTERFACE_INCLUDE_DIRECTORIES)
set(_headers_cpp "")
foreach(_dir IN LISTS _inc)
  file(GLOB_RECURSE _hs RELATIVE "${_dir}" "${_dir}/dec/*.hpp")
  list(SORT _hs)
  foreach(_h IN LISTS _hs)
    string(MAKE_C_IDENTIFIER "${_h}" _id)
    set(_tu "${CMAKE_CURRENT_BINARY_DIR}/headers/${_id}.cpp")
    file(CONFIGURE OUTPUT "${_tu}" CONTENT "#include <${_h}>\n#include <${_h}>\n")
    list(APPEND _headers_cpp "${_tu}")
  endforeach()
endforeach()
if(NOT _headers_cpp)
  message(FATAL_ERROR "consumer: no dec/*.hpp under ${_inc}")
endif()
add_library(consumer_headers OBJECT ${_headers_cpp})
target_link_libraries(consumer_headers PRIVATE dec::dec)
# <dec/petsc.hpp> needs PETSc's headers: they come with dec::petsc.
if(TARGET dec::petsc)
  target_link_libraries(consumer_headers PRIVATE dec::petsc)
  add_executable(consumer_petsc petsc_main.cpp)
  target_link_libraries(consumer_petsc PRIVATE dec::petsc)
endif()

add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE dec::dec)
