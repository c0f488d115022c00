# Benchmarks: not tests. Run with scripts/dev bench (or build the target
# and run it); each reports ratios against a baseline measured in the same
# run.
add_executable(bench_build bench_build.cpp)
target_link_libraries(bench_build PRIVATE dec::dec)
add_executable(bench_homotopy bench_homotopy.cpp)
target_link_libraries(bench_homotopy PRIVATE dec::dec)
add_executable(bench_geometry bench_geometry.cpp)
target_link_libraries(bench_geometry PRIVATE dec::dec)
add_executable(bench_intrinsic bench_intrinsic.cpp)
target_link_libraries(bench_intrinsic PRIVATE dec::dec)
add_executable(bench_wedge bench_wedge.cpp)
target_link_libraries(bench_wedge PRIVATE dec::dec)
add_executable(bench_lie bench_lie.cpp)
target_link_libraries(bench_lie PRIVATE dec::dec)
add_executable(bench_io bench_io.cpp)
target_link_libraries(bench_io PRIVATE dec::dec)
if(TARGET dec::assimp)
  target_link_libraries(bench_io PRIVATE dec::assimp assimp::assimp)
endif()
if(TARGET dec::suitesparse)
  add_executable(bench_solvers bench_solvers.cpp)
  target_link_libraries(bench_solvers PRIVATE dec::suitesparse)
  add_executable(bench_maxwell bench_maxwell.cpp)
  target_link_libraries(bench_maxwell PRIVATE dec::suitesparse)
endif()
if(TARGET dec::cgal)
  add_executable(bench_weighted_duals bench_weighted_duals.cpp)
  target_link_libraries(bench_weighted_duals PRIVATE dec::cgal)
endif()

# Their arguments (bench_support.hpp, Arguments): --help prints the usage
# line (exit 0), a bad argument the usage line with exit 2, never an
# uncaught exception (std::atoi read "--help" as 0, and box(0) threw).
if(DEC_BUILD_TESTS)
  foreach(case "--help=0" "abc=2" "0=2" "-5=2" "99999999999999999999=2" "1.5=2" "4 4 4=2")
    string(REGEX MATCH "^(.*)=([0-9]+)$" _ "${case}")
    string(MAKE_C_IDENTIFIER "bench_arguments_${CMAKE_MATCH_1}" name)
    add_test(NAME ${name} COMMAND ${CMAKE_COMMAND} -DPROGRAM=$<TARGET_FILE:bench_geometry> "-DARGS=${CMAKE_MATCH_1}"
             -DSTATUS=${CMAKE_MATCH_2} -P ${CMAKE_CURRENT_SOURCE_DIR}/check_arguments.cmake)
    set_tests_properties(${name} PROPERTIES LABELS robust TIMEOUT 30)
  endforeach()
endif()
