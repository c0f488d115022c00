# dec_optional_component(NAME DOC PACKAGE)
#
# Defines the cache option DEC_WITH_<NAME>. Unset, it becomes ON when
# find_package(<PACKAGE>) succeeds and OFF otherwise; set ON explicitly, a
# missing package is a configure error; set OFF, the package is not looked
# for. The components' code arrives with their own issues; the option and
# the lookup are fixed now so that they can plug in.
function(dec_optional_component name doc package)
  set(var DEC_WITH_${name})
  if(DEFINED ${var} AND NOT ${var})
    return()
  endif()
  if(${package} STREQUAL "SuiteSparse")
    list(APPEND CMAKE_MODULE_PATH "${PROJECT_SOURCE_DIR}/cmake")
  endif()
  find_package(${package} QUIET)
  if(${package}_FOUND)
    set(${var} ON CACHE BOOL "${doc}")
  elseif(DEFINED ${var} AND ${var})
    message(FATAL_ERROR "DEC_WITH_${name}=ON but ${package} was not found")
  else()
    set(${var} OFF CACHE BOOL "${doc}")
  endif()
  set(${var} ${${var}} PARENT_SCOPE)
endfunction()
