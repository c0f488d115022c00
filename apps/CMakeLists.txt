find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
# The demos' study framework (study.hpp: mesh sequences, the runner, typed
# results), their reports (report.hpp: CSV, plots, progress) and reference
# values (maxwell_reference.hpp): a library of apps/ that the tests link.
add_library(dec_study STATIC study.cpp report.cpp maxwell_reference.cpp)
target_include_directories(dec_study PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(dec_study PUBLIC dec::dec CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_options(dec_study PRIVATE $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra>)
add_executable(dec_cli dec.cpp cmd_info.cpp cmd_generate.cpp cmd_demo.cpp cmd_verify.cpp cmd_export.cpp
  cmd_tetrahedralize.cpp mesh_input.cpp output_paths.cpp boundary_loops.cpp cmd_formats.cpp cmd_harmonic.cpp cmd_maxwell.cpp
  cmd_transport.cpp transport.cpp resources.cpp)
set_target_properties(dec_cli PROPERTIES OUTPUT_NAME dec)
target_link_libraries(dec_cli PRIVATE dec_study dec::dec CLI11::CLI11 nlohmann_json::nlohmann_json)
if(TARGET dec::cgal)
  target_link_libraries(dec_cli PRIVATE dec::cgal)
endif()
if(TARGET dec::assimp)
  target_link_libraries(dec_cli PRIVATE dec::assimp)
endif()
if(TARGET dec::suitesparse)
  target_sources(dec_cli PRIVATE harmonic_common.cpp harmonic_poisson.cpp boundary_parts.cpp harmonic_spectrum.cpp
    harmonic_hodge.cpp maxwell_common.cpp maxwell_cavity.cpp maxwell_pulse.cpp petsc_backend.cpp)
  target_link_libraries(dec_cli PRIVATE dec::suitesparse)
endif()
# With dec::petsc: the harmonic demos' --solver petsc-amg / petsc-jacobi
# (docs/petsc.md), run under mpirun.
if(TARGET dec::petsc AND TARGET dec::suitesparse)
  target_link_libraries(dec_cli PRIVATE dec::petsc)
  target_compile_definitions(dec_cli PRIVATE DEC_CLI_PETSC)
endif()
target_compile_options(dec_cli PRIVATE $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra>)
# The core's count_text.hpp (counts with commas in messages), its one internal header used here.
target_include_directories(dec_cli PRIVATE ${PROJECT_SOURCE_DIR}/lib/src)
# Installed next to lib/: find a shared libdec there.
set_target_properties(dec_cli PROPERTIES INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
install(TARGETS dec_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
