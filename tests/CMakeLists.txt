find_package(GTest REQUIRED)
include(GoogleTest)

# dec_add_test(NAME SOURCES... [LABELS l...])
# Every suite is labelled; the default test command runs all but "slow".
function(dec_add_test name)
  cmake_parse_arguments(T "" "" "LABELS" ${ARGN})
  add_executable(${name} ${T_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE dec::dec GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE DEC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  if(NOT T_LABELS)
    set(T_LABELS unit)
  endif()
  gtest_discover_tests(${name} PROPERTIES LABELS "${T_LABELS}" DISCOVERY_TIMEOUT 60)
endfunction()

dec_add_test(test_complex test_complex.cpp)
dec_add_test(test_cochain test_cochain.cpp)
dec_add_test(test_generators test_generators.cpp)
dec_add_test(test_medit test_medit.cpp)
dec_add_test(test_mesh test_mesh.cpp)
dec_add_test(test_de_rham test_de_rham.cpp)
dec_add_test(test_homotopy test_homotopy.cpp)
# White-box test of an internal piece of the library.
dec_add_test(test_face_sort test_face_sort.cpp)
target_include_directories(test_face_sort PRIVATE ${PROJECT_SOURCE_DIR}/lib/src)

# The dec program as a subprocess (tests/test_cli.cpp, docs/cli-json.md).
if(TARGET dec_cli)
  # apps/ found it, but imported targets are local to that directory.
  find_package(nlohmann_json 3 REQUIRED)
  add_executable(test_cli test_cli.cpp)
  target_link_libraries(test_cli PRIVATE GTest::gtest GTest::gtest_main nlohmann_json::nlohmann_json)
  target_compile_definitions(test_cli PRIVATE DEC_CLI="$<TARGET_FILE:dec_cli>" DEC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(test_cli dec_cli)
  gtest_discover_tests(test_cli PROPERTIES LABELS "cli" DISCOVERY_TIMEOUT 60)
endif()
