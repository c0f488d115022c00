# dec_optional_component(NAME DOC PACKAGE)
#
# Defines the cache option DEC_WITH_<NAME> = AUTO (default), ON or OFF.
# AUTO builds the component when find_package(<PACKAGE>) succeeds, looked
# up again at every configure (a package installed later is picked up);
# ON makes a missing package a configure error; OFF does not look for it.
# In the calling scope DEC_WITH_<NAME> is then ON or OFF.
function(dec_optional_component name doc package)
  set(var DEC_WITH_${name})
  set(${var} AUTO CACHE STRING "${doc} (AUTO, ON or OFF)")
  set_property(CACHE ${var} PROPERTY STRINGS AUTO ON OFF)
  string(TOUPPER "${${var}}" mode)
  if(mode STREQUAL "OFF" OR mode STREQUAL "FALSE" OR mode STREQUAL "0" OR mode STREQUAL "NO")
    set(${var} OFF PARENT_SCOPE)
    return()
  endif()
  if(${package} STREQUAL "SuiteSparse" OR ${package} STREQUAL "PETSc")
    list(APPEND CMAKE_MODULE_PATH "${PROJECT_SOURCE_DIR}/cmake")
  endif()
  find_package(${package} QUIET)
  if(${package}_FOUND)
    set(${var} ON PARENT_SCOPE)
  elseif(mode STREQUAL "AUTO")
    set(${var} OFF PARENT_SCOPE)
  else()
    message(FATAL_ERROR "DEC_WITH_${name}=${${var}} but ${package} was not found")
  endif()
endfunction()
