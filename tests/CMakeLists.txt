find_package(GTest REQUIRED)
include(GoogleTest)

# Real public meshes (scans, CAD parts) that the corpus tests run over when
# the folder exists; they are not shipped with the project.
set(DEC_REAL_MESHES "${PROJECT_SOURCE_DIR}/../shared/meshes/real" CACHE PATH
    "Folder of real surface meshes (.obj) for the corpus tests; skipped when absent")

# dec_discover_tests(TARGET LABELS...): the gtest cases of TARGET as CTest
# tests with every label. gtest_discover_tests's PROPERTIES lose a list's
# escaping on the way to the discovered tests (CMake 3.25: "LABELS unit
# robust" there), so the labels are set by a CTest include file that runs
# after the discovered tests are added.
function(dec_discover_tests target)
  gtest_discover_tests(${target} TEST_LIST ${target}_TESTS DISCOVERY_TIMEOUT 60)
  set(labels "${ARGN}")
  file(CONFIGURE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/${target}_labels.cmake @ONLY CONTENT [[
foreach(test IN LISTS @target@_TESTS)
  set_tests_properties("${test}" PROPERTIES LABELS "@labels@")
endforeach()
]])
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${CMAKE_CURRENT_BINARY_DIR}/${target}_labels.cmake)
endfunction()

# dec_add_test(NAME SOURCES... [LABELS l...] [LINK targets...])
# Every suite is labelled; the default test command runs all but "slow".
# LINK adds libraries beyond dec::dec (a component's suite links it).
function(dec_add_test name)
  cmake_parse_arguments(T "" "" "LABELS;LINK" ${ARGN})
  add_executable(${name} ${T_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE dec::dec ${T_LINK} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE DEC_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                             DEC_REAL_MESHES="${DEC_REAL_MESHES}")
  if(NOT T_LABELS)
    set(T_LABELS unit)
  endif()
  dec_discover_tests(${name} ${T_LABELS})
endfunction()

dec_add_test(test_complex test_complex.cpp)
dec_add_test(test_cochain test_cochain.cpp)
dec_add_test(test_generators test_generators.cpp)
dec_add_test(test_medit test_medit.cpp)
dec_add_test(test_mesh test_mesh.cpp)
dec_add_test(test_examples test_examples.cpp)
dec_add_test(test_refine test_refine.cpp)
# Sizes at the index type's limits, refused before allocating: "robust" too.
dec_add_test(test_size_limits test_size_limits.cpp LABELS unit robust)
dec_add_test(test_de_rham test_de_rham.cpp)
dec_add_test(test_homotopy test_homotopy.cpp)
# Complexes at the hard limits (a book of 5·10^4 pages): "robust" too.
dec_add_test(test_homotopy_limits test_homotopy_limits.cpp LABELS unit robust)
dec_add_test(test_smith_normal_form test_smith_normal_form.cpp)
dec_add_test(test_integral_homology test_integral_homology.cpp)
dec_add_test(test_whitney test_whitney.cpp)
dec_add_test(test_wedge test_wedge.cpp)
dec_add_test(test_dual_wedge test_dual_wedge.cpp)
dec_add_test(test_flat test_flat.cpp)
dec_add_test(test_contraction test_contraction.cpp)
dec_add_test(test_calculus test_calculus.cpp)
dec_add_test(test_flows test_flows.cpp)
dec_add_test(test_intrinsic test_intrinsic.cpp)
dec_add_test(test_geometry test_geometry.cpp)
dec_add_test(test_weighted_duals test_weighted_duals.cpp)
# Stars at the edges of double (scales 1e-150 … 1e150, stretches 1e±9).
dec_add_test(test_scales test_scales.cpp LABELS unit robust)
dec_add_test(test_merge test_merge.cpp)
dec_add_test(test_surface_io test_surface_io.cpp)
dec_add_test(test_volume_io test_volume_io.cpp)
dec_add_test(test_sample_meshes test_sample_meshes.cpp)
# No data lost on a failed write, no unbounded read (docs/io.md).
dec_add_test(test_robust_io test_robust_io.cpp LABELS unit robust)
# The optional components' suites, when the component is built.
if(TARGET dec::cgal)
  dec_add_test(test_cgal test_cgal.cpp LINK dec::cgal)
  dec_add_test(test_cgal_weights test_cgal_weights.cpp LINK dec::cgal)
endif()
if(TARGET dec::assimp)
  # Its hard-limit cases (COLLADA and glTF counts, issue 19) are "robust" too.
  dec_add_test(test_assimp test_assimp.cpp LINK dec::assimp LABELS unit robust)
endif()
if(TARGET dec::suitesparse)
  dec_add_test(test_solvers test_solvers.cpp LINK dec::suitesparse)
  dec_add_test(test_eigen test_eigen.cpp LINK dec::suitesparse)
  dec_add_test(test_hodge test_hodge.cpp LINK dec::suitesparse)
  dec_add_test(test_maxwell test_maxwell.cpp LINK dec::suitesparse)
  dec_add_test(test_intrinsic_spectrum test_intrinsic_spectrum.cpp LINK dec::suitesparse)
endif()
# White-box test of an internal piece of the library.
dec_add_test(test_face_sort test_face_sort.cpp)
target_include_directories(test_face_sort PRIVATE ${PROJECT_SOURCE_DIR}/lib/src)
# The demo applications' study library (apps/CMakeLists.txt: dec_study).
# dec::petsc under MPI on 1 and 2 ranks (label mpi; oversubscribed where
# the machine has fewer cores; OpenMPI refuses root unless told).
if(TARGET dec::petsc)
  add_executable(test_petsc test_petsc.cpp)
  target_link_libraries(test_petsc PRIVATE dec::petsc GTest::gtest)
  foreach(ranks 1 2)
    add_test(NAME petsc_${ranks}_ranks
      COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} ${ranks} --oversubscribe $<TARGET_FILE:test_petsc>)
    set_tests_properties(petsc_${ranks}_ranks PROPERTIES LABELS "mpi" TIMEOUT 300
      ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_rmaps_base_oversubscribe=1")
  endforeach()
endif()

if(TARGET dec_study)
  dec_add_test(test_report test_report.cpp LINK dec_study)
  dec_add_test(test_maxwell_reference test_maxwell_reference.cpp LINK dec_study)
  dec_add_test(test_study test_study.cpp LINK dec_study)
  if(TARGET dec::suitesparse)
    target_link_libraries(test_study PRIVATE dec::suitesparse)  # the runner's SolverError
  endif()
endif()

# The dec program as a subprocess (tests/test_cli.cpp, docs/cli-json.md).
if(TARGET dec_cli)
  # apps/ found it, but imported targets are local to that directory.
  find_package(nlohmann_json 3 REQUIRED)
  # dec_add_cli_test(NAME [LABELS l...]): a suite that runs DEC_CLI,
  # labelled "cli" (and LABELS); it sees <dec/version.hpp> (which components
  # were built) and the sources.
  function(dec_add_cli_test name)
    cmake_parse_arguments(T "" "" "LABELS" ${ARGN})
    add_executable(${name} ${name}.cpp)
    target_link_libraries(${name} PRIVATE GTest::gtest GTest::gtest_main nlohmann_json::nlohmann_json)
    target_include_directories(${name} PRIVATE ${PROJECT_BINARY_DIR}/include)
    target_compile_definitions(${name} PRIVATE DEC_CLI="$<TARGET_FILE:dec_cli>" DEC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    add_dependencies(${name} dec_cli)
    dec_discover_tests(${name} cli ${T_LABELS})
  endfunction()
  dec_add_cli_test(test_cli)
  dec_add_cli_test(test_cli_io)
  dec_add_cli_test(test_cli_transport)
  target_compile_definitions(test_cli_transport PRIVATE DEC_REAL_MESHES="${DEC_REAL_MESHES}")
  # No data lost on a failed write, no unbounded read (docs/io.md).
  dec_add_cli_test(test_cli_robust LABELS robust)
  # Jobs beyond the memory estimate or the index type, refused in one line, fast.
  dec_add_cli_test(test_cli_limits LABELS robust)
  # Every subcommand's options fuzzed with extreme values: one line or success, fast.
  dec_add_cli_test(test_cli_options LABELS robust)
  target_compile_definitions(test_cli_io PRIVATE DEC_REAL_MESHES="${DEC_REAL_MESHES}")
  # dec harmonic (docs/harmonic.md): only with the solver component.
  if(TARGET dec::suitesparse)
    dec_add_cli_test(test_cli_harmonic)
    target_compile_definitions(test_cli_harmonic PRIVATE DEC_REAL_MESHES="${DEC_REAL_MESHES}")
    dec_add_cli_test(test_cli_maxwell)
    # The PETSc solvers of dec harmonic under mpirun (docs/petsc.md).
    if(TARGET dec::petsc)
      dec_add_cli_test(test_cli_petsc LABELS mpi)
      target_compile_definitions(test_cli_petsc PRIVATE DEC_PROGRAM="$<TARGET_FILE:dec_cli>")
      # run() starts DEC_CLI: here the MPI launcher, the program its argument.
      get_target_property(_dec_defs test_cli_petsc COMPILE_DEFINITIONS)
      list(FILTER _dec_defs EXCLUDE REGEX "^DEC_CLI=")
      set_target_properties(test_cli_petsc PROPERTIES COMPILE_DEFINITIONS "${_dec_defs};DEC_CLI=\"${MPIEXEC_EXECUTABLE}\"")
    endif()
    # Every demo on every sample and real mesh; its largest runs are "slow".
    dec_add_cli_test(test_cli_corpus)
    target_compile_definitions(test_cli_corpus PRIVATE DEC_REAL_MESHES="${DEC_REAL_MESHES}")
    add_executable(test_cli_corpus_large test_cli_corpus.cpp)
    target_link_libraries(test_cli_corpus_large PRIVATE GTest::gtest GTest::gtest_main nlohmann_json::nlohmann_json)
    target_include_directories(test_cli_corpus_large PRIVATE ${PROJECT_BINARY_DIR}/include)
    target_compile_definitions(test_cli_corpus_large PRIVATE DEC_CLI="$<TARGET_FILE:dec_cli>"
                               DEC_SOURCE_DIR="${PROJECT_SOURCE_DIR}" DEC_REAL_MESHES="${DEC_REAL_MESHES}" DEC_CORPUS_LARGE)
    add_dependencies(test_cli_corpus_large dec_cli)
    gtest_discover_tests(test_cli_corpus_large PROPERTIES LABELS "slow" DISCOVERY_TIMEOUT 60)
  endif()
  if(TARGET dec::cgal)
    dec_add_cli_test(test_cli_tetrahedralize)
  endif()
endif()

# The examples of docs/api.md compile and run as tests.
foreach(example tour files)
  add_executable(doc_${example} ${PROJECT_SOURCE_DIR}/docs/examples/${example}.cpp)
  target_link_libraries(doc_${example} PRIVATE dec::dec)
  add_test(NAME doc_${example} COMMAND doc_${example})
  set_tests_properties(doc_${example} PROPERTIES LABELS docs)
endforeach()
set_tests_properties(doc_files PROPERTIES WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})

# --- The installed package (tests/consumer, README "Using dec from your
# CMake project"): install this build tree into a scratch prefix, then
# build and run a separate project that uses find_package(dec) and
# dec::dec; also check that requiring a component that was not built (or
# does not exist) or an incompatible version fails at configure time.
# Runs after the build, as ctest does; label "package".
file(CONFIGURE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/consumer_args.cmake @ONLY CONTENT [[
set(DEC_BUILD_DIR "@PROJECT_BINARY_DIR@")
set(DEC_CONSUMER_SRC "@CMAKE_CURRENT_SOURCE_DIR@/consumer")
set(WORK_DIR "@CMAKE_CURRENT_BINARY_DIR@/consumer_work")
set(DEC_VERSION "@dec_VERSION@")
set(DEC_WITH_CGAL "@DEC_WITH_CGAL@")
set(GENERATOR "@CMAKE_GENERATOR@")
set(CXX_COMPILER "@CMAKE_CXX_COMPILER@")
set(PREFIX_PATH "@CMAKE_PREFIX_PATH@")
set(EIGEN3_DIR "@Eigen3_DIR@")
]])
get_property(_dec_multi_config GLOBAL PROPERTY GENERATOR_IS_MULTI_CONFIG)
if(_dec_multi_config)
  set(_dec_config_arg -DCONFIG=$<CONFIG>)
else()
  set(_dec_config_arg)
endif()
add_test(NAME package_consumer
  COMMAND ${CMAKE_COMMAND} -DARGS=${CMAKE_CURRENT_BINARY_DIR}/consumer_args.cmake ${_dec_config_arg}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run.cmake)
set_tests_properties(package_consumer PROPERTIES LABELS package TIMEOUT 300 RUN_SERIAL TRUE)

# --- The readers under AddressSanitizer and UndefinedBehaviorSanitizer
# (tests/fuzz_readers.cpp, label "asan"): the core is compiled a second
# time with the sanitizers, and a deterministic mutation driver feeds every
# reader truncated and corrupted files. With -DDEC_BUILD_FUZZERS=ON and
# clang the same driver is also a libFuzzer target (docs/io.md, "Fuzzing").
option(DEC_TEST_SANITIZERS "Build the reader fuzz test under ASan and UBSan" ON)
option(DEC_BUILD_FUZZERS "Build libFuzzer targets (needs clang)" OFF)
if((DEC_TEST_SANITIZERS OR DEC_BUILD_FUZZERS) AND CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  get_target_property(_dec_sources dec SOURCES)
  list(TRANSFORM _dec_sources PREPEND ${PROJECT_SOURCE_DIR}/lib/)
  add_library(dec_sanitized STATIC ${_dec_sources})
  target_include_directories(dec_sanitized PUBLIC ${PROJECT_SOURCE_DIR}/lib/include ${PROJECT_BINARY_DIR}/include)
  target_link_libraries(dec_sanitized PUBLIC Eigen3::Eigen)
  target_compile_features(dec_sanitized PUBLIC cxx_std_17)
  set(_dec_sanitizers -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  target_compile_options(dec_sanitized PUBLIC ${_dec_sanitizers} -O1 -g)
  target_link_options(dec_sanitized PUBLIC ${_dec_sanitizers})
  if(DEC_TEST_SANITIZERS)
    add_executable(fuzz_readers fuzz_readers.cpp)
    target_link_libraries(fuzz_readers PRIVATE dec_sanitized)
    add_test(NAME fuzz_readers COMMAND fuzz_readers 300)
    set_tests_properties(fuzz_readers PROPERTIES LABELS asan TIMEOUT 600
      ENVIRONMENT "ASAN_OPTIONS=detect_leaks=1:abort_on_error=1;UBSAN_OPTIONS=print_stacktrace=1")
  endif()
  if(DEC_BUILD_FUZZERS)
    if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
      message(FATAL_ERROR "DEC_BUILD_FUZZERS needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
    endif()
    add_executable(fuzz_readers_libfuzzer fuzz_readers.cpp)
    target_compile_definitions(fuzz_readers_libfuzzer PRIVATE DEC_LIBFUZZER)
    target_compile_options(fuzz_readers_libfuzzer PRIVATE -fsanitize=fuzzer)
    target_link_options(fuzz_readers_libfuzzer PRIVATE -fsanitize=fuzzer)
    target_link_libraries(fuzz_readers_libfuzzer PRIVATE dec_sanitized)
  endif()
endif()
