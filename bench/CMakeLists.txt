# Benchmarks: not tests. Run with scripts/dev bench (or build the target
# and run it); each reports ratios against a baseline measured in the same
# run.
add_executable(bench_build bench_build.cpp)
target_link_libraries(bench_build PRIVATE dec::dec)
add_executable(bench_homotopy bench_homotopy.cpp)
target_link_libraries(bench_homotopy PRIVATE dec::dec)
add_executable(bench_geometry bench_geometry.cpp)
target_link_libraries(bench_geometry PRIVATE dec::dec)
add_executable(bench_io bench_io.cpp)
target_link_libraries(bench_io PRIVATE dec::dec)
if(TARGET dec::assimp)
  target_link_libraries(bench_io PRIVATE dec::assimp assimp::assimp)
endif()
if(TARGET dec::suitesparse)
  add_executable(bench_solvers bench_solvers.cpp)
  target_link_libraries(bench_solvers PRIVATE dec::suitesparse)
endif()
