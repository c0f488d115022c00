# The core library: needs Eigen only.
add_library(dec
  src/complex.cpp
  src/local_faces.cpp
  src/face_sort.cpp
  src/cochain.cpp
  src/mesh.cpp
  src/generators.cpp
  src/de_rham.cpp
  src/homotopy.cpp
  src/io/medit.cpp
  src/io/mesh_io.cpp
)
add_library(dec::dec ALIAS dec)
target_include_directories(dec PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(dec PUBLIC Eigen3::Eigen)
target_compile_features(dec PUBLIC cxx_std_17)
target_compile_options(dec PRIVATE $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra -Wpedantic>)
set_target_properties(dec PROPERTIES POSITION_INDEPENDENT_CODE ON)
