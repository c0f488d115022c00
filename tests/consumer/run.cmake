# The "package" test (tests/CMakeLists.txt): install the build tree into a
# scratch prefix, then configure, build and run tests/consumer against it.
#
#   cmake -DARGS=<file> [-DCONFIG=<cfg>] -P run.cmake
#
# ARGS sets DEC_BUILD_DIR, DEC_CONSUMER_SRC, WORK_DIR, DEC_VERSION,
# DEC_WITH_CGAL, GENERATOR, CXX_COMPILER, PREFIX_PATH, EIGEN3_DIR.
cmake_minimum_required(VERSION 3.20)
include("${ARGS}")
if(CMAKE_HOST_WIN32)
  set(sep ";")
else()
  set(sep ":")
endif()

if(CONFIG)
  set(config_args --config "${CONFIG}")
  set(build_type "${CONFIG}")
else()
  set(config_args)
  set(build_type Release)
endif()

# run(NAME [EXPECT_FAIL] COMMAND ...): log and run; fail the test unless the
# command's result is as expected. The output is left in `out`, and with
# every run of white space as one space (CMake wraps its messages) in `flat`.
function(run name)
  cmake_parse_arguments(R "EXPECT_FAIL" "" "COMMAND" ${ARGN})
  string(TIMESTAMP t0 "%s")
  list(JOIN R_COMMAND " " shown)
  message(STATUS "[${name}] ${shown}")
  execute_process(COMMAND ${R_COMMAND} RESULT_VARIABLE rc OUTPUT_VARIABLE o ERROR_VARIABLE o)
  string(TIMESTAMP t1 "%s")
  math(EXPR dt "${t1} - ${t0}")
  if(R_EXPECT_FAIL AND rc EQUAL 0)
    message("${o}")
    message(FATAL_ERROR "[${name}] succeeded but should have failed")
  elseif(NOT R_EXPECT_FAIL AND NOT rc EQUAL 0)
    message("${o}")
    message(FATAL_ERROR "[${name}] failed (${rc})")
  endif()
  message(STATUS "[${name}] done, ${dt} s")
  set(out "${o}" PARENT_SCOPE)
  string(REGEX REPLACE "[ \t\r\n]+" " " f "${o}")
  set(flat "${f}" PARENT_SCOPE)
endfunction()

file(REMOVE_RECURSE "${WORK_DIR}")
set(prefix "${WORK_DIR}/prefix")

# 1. Install what was built.
run(install COMMAND "${CMAKE_COMMAND}" --install "${DEC_BUILD_DIR}" --prefix "${prefix}" ${config_args})
foreach(f include/dec/version.hpp include/dec/complex.hpp include/dec/io/medit.hpp)
  if(NOT EXISTS "${prefix}/${f}")
    message(FATAL_ERROR "[install] ${f} is missing")
  endif()
endforeach()
file(GLOB_RECURSE configs "${prefix}/*/decConfig.cmake")
file(GLOB_RECURSE stray "${prefix}/*test_*")
if(NOT configs)
  message(FATAL_ERROR "[install] no decConfig.cmake under ${prefix}")
endif()
if(stray)
  message(FATAL_ERROR "[install] tests were installed: ${stray}")
endif()

# 2. Configure, build and run the consumer.
# The build's own CMAKE_PREFIX_PATH goes through the environment (searched
# after the variable), which keeps ;-lists out of the command lines.
set(configure_args -G "${GENERATOR}" "-DCMAKE_CXX_COMPILER=${CXX_COMPILER}" "-DCMAKE_PREFIX_PATH=${prefix}")
if(PREFIX_PATH)
  cmake_path(CONVERT "${PREFIX_PATH}" TO_NATIVE_PATH_LIST native)
  if(DEFINED ENV{CMAKE_PREFIX_PATH} AND NOT "$ENV{CMAKE_PREFIX_PATH}" STREQUAL "")
    set(native "${native}${sep}$ENV{CMAKE_PREFIX_PATH}")
  endif()
  set(ENV{CMAKE_PREFIX_PATH} "${native}")
endif()
if(EIGEN3_DIR)
  list(APPEND configure_args "-DEigen3_DIR=${EIGEN3_DIR}")
endif()
if(NOT CONFIG)
  list(APPEND configure_args -DCMAKE_BUILD_TYPE=${build_type})
endif()
set(bin "${WORK_DIR}/consumer")
run(configure COMMAND "${CMAKE_COMMAND}" -S "${DEC_CONSUMER_SRC}" -B "${bin}" ${configure_args})
string(FIND "${out}" "at ${prefix}/" at)
if(at EQUAL -1)
  message("${out}")
  message(FATAL_ERROR "[configure] the consumer did not find dec under ${prefix}")
endif()
run(build COMMAND "${CMAKE_COMMAND}" --build "${bin}" -j 2 ${config_args})
if(CONFIG)
  set(exe "${bin}/${CONFIG}/consumer")
else()
  set(exe "${bin}/consumer")
endif()
run(run COMMAND "${exe}")
message("${out}")
if(NOT out MATCHES "dec ${DEC_VERSION} ")
  message(FATAL_ERROR "[run] the consumer did not print \"dec ${DEC_VERSION}\"")
endif()
# With dec::petsc: a program that links it alone (PETSc, SLEPc and MPI
# come with the target).
get_filename_component(petsc_exe "${exe}" DIRECTORY)
set(petsc_exe "${petsc_exe}/consumer_petsc")
if(EXISTS "${petsc_exe}")
  run(run-petsc COMMAND "${petsc_exe}")
  message("${out}")
endif()

# 3. What must not configure.
# A component the library was built without: a clear error, no crash.
if(NOT DEC_WITH_CGAL)
  run(component-CGAL EXPECT_FAIL COMMAND "${CMAKE_COMMAND}" -S "${DEC_CONSUMER_SRC}" -B "${WORK_DIR}/no-cgal"
      ${configure_args} -DWANT_COMPONENT=CGAL)
  if(NOT flat MATCHES "built without the CGAL component")
    message("${out}")
    message(FATAL_ERROR "[component-CGAL] failed, but not with the expected message")
  endif()
else()
  run(component-CGAL COMMAND "${CMAKE_COMMAND}" -S "${DEC_CONSUMER_SRC}" -B "${WORK_DIR}/cgal"
      ${configure_args} -DWANT_COMPONENT=CGAL)
endif()
# A component that does not exist.
run(component-unknown EXPECT_FAIL COMMAND "${CMAKE_COMMAND}" -S "${DEC_CONSUMER_SRC}" -B "${WORK_DIR}/unknown"
    ${configure_args} -DWANT_COMPONENT=NoSuchThing)
if(NOT flat MATCHES "no component \"NoSuchThing\"")
  message("${out}")
  message(FATAL_ERROR "[component-unknown] failed, but not with the expected message")
endif()
# The next minor version (0.x: minor versions are incompatible).
string(REGEX MATCH "^([0-9]+)\\.([0-9]+)" _ "${DEC_VERSION}")
math(EXPR next_minor "${CMAKE_MATCH_2} + 1")
run(version EXPECT_FAIL COMMAND "${CMAKE_COMMAND}" -S "${DEC_CONSUMER_SRC}" -B "${WORK_DIR}/version"
    ${configure_args} -DWANT_VERSION=${CMAKE_MATCH_1}.${next_minor})
if(NOT flat MATCHES "compatible with requested version")
  message("${out}")
  message(FATAL_ERROR "[version] failed, but not for the version")
endif()

message(STATUS "package test passed")
