# run(COMMAND...): runs a command in RUN_DIR, fails the script with its output when it exits
# non-zero, and leaves its standard output in run_output (the install tests' one helper).
function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err
                  WORKING_DIRECTORY ${RUN_DIR})
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "command failed (${rc}): ${ARGN}\n${out}\n${err}")
  endif()
  message(STATUS "${out}")
  set(run_output "${out}" PARENT_SCOPE)
endfunction()

# expect_same_file(EXPECTED GOT WHAT): fails naming WHAT unless the two files hold the same text;
# leaves the number of lines in same_file_rows (the flight tests compare decision logs so).
function(expect_same_file expected got what)
  file(READ ${expected} _expected)
  file(READ ${got} _got)
  if(NOT _got STREQUAL _expected)
    message(FATAL_ERROR "${what}: ${got} differs from ${expected}")
  endif()
  string(REGEX MATCHALL "\n" _rows "${_got}")
  list(LENGTH _rows _n)
  set(same_file_rows ${_n} PARENT_SCOPE)
endfunction()
