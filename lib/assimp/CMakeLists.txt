# dec::assimp: surface import through assimp (libassimp-dev), for the
# formats the core does not read itself (glTF, FBX, COLLADA, 3DS, ...).
if(NOT TARGET assimp::assimp)
  find_package(assimp REQUIRED)
endif()
# nlohmann_json (header-only) reads glTF's JSON for the pre-scan of
# declared counts; it is not part of the installed interface.
find_package(nlohmann_json 3 REQUIRED)
add_library(dec_assimp src/assimp_io.cpp src/declared_counts.cpp)
add_library(dec::assimp ALIAS dec_assimp)
set_target_properties(dec_assimp PROPERTIES EXPORT_NAME assimp POSITION_INDEPENDENT_CODE ON
  VERSION ${dec_VERSION} SOVERSION ${dec_VERSION_MAJOR}.${dec_VERSION_MINOR})
target_include_directories(dec_assimp PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# The core's internal headers (count_text.hpp), not installed.
target_include_directories(dec_assimp PRIVATE ${PROJECT_SOURCE_DIR}/lib/src)
target_link_libraries(dec_assimp PUBLIC dec::dec PRIVATE assimp::assimp $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>)
target_compile_options(dec_assimp PRIVATE $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra -Wpedantic>)
install(TARGETS dec_assimp EXPORT decTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/dec DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.hpp")
