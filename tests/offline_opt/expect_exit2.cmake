# Runs EXE CFG --out OUT; passes iff it exits with 2 and prints exactly one stderr line.
execute_process(COMMAND ${EXE} ${CFG} --out ${OUT} RESULT_VARIABLE rc ERROR_VARIABLE err
                OUTPUT_VARIABLE out)
string(STRIP "${err}" err)
string(REGEX MATCHALL "\n" nl "${err}")
list(LENGTH nl nlines)
if(NOT rc EQUAL 2)
  message(FATAL_ERROR "expected exit code 2, got ${rc}; stderr: ${err}")
endif()
if(NOT nlines EQUAL 0 OR err STREQUAL "")
  message(FATAL_ERROR "expected one stderr line, got: ${err}")
endif()
message(STATUS "rejected as expected: ${err}")
