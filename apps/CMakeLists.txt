find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
add_executable(dec_cli dec.cpp cmd_info.cpp cmd_generate.cpp cmd_demo.cpp cmd_verify.cpp cmd_export.cpp)
set_target_properties(dec_cli PROPERTIES OUTPUT_NAME dec)
target_link_libraries(dec_cli PRIVATE dec::dec CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_options(dec_cli PRIVATE $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra>)
# Installed next to lib/: find a shared libdec there.
set_target_properties(dec_cli PROPERTIES INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
install(TARGETS dec_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
