# Runs PROGRAM with ARGS (space separated) and expects exit status STATUS
# and the usage line, "usage: ...", on stdout or stderr (bench/CMakeLists.txt).
separate_arguments(arguments UNIX_COMMAND "${ARGS}")
execute_process(COMMAND ${PROGRAM} ${arguments} RESULT_VARIABLE status OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT status STREQUAL "${STATUS}")
  message(FATAL_ERROR "${PROGRAM} ${ARGS}: exit status '${status}', expected ${STATUS}\n${out}${err}")
endif()
if(NOT "${out}${err}" MATCHES "usage: ")
  message(FATAL_ERROR "${PROGRAM} ${ARGS}: no usage line\n${out}${err}")
endif()
