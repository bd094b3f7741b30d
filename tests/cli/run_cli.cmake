# Runs the CLI once and checks its exit status and its output.
# -DCLI=<exe> -DARGS=<;-list> -DEXPECT_RC=<n> -DEXPECT_REGEX=<regex> [-DEXPECT_LINES=1]
set(argv ${ARGS})  # the -D value arrives as one string: re-split it into arguments
execute_process(COMMAND ${CLI} ${argv} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc STREQUAL EXPECT_RC)
  message(FATAL_ERROR "exit status ${rc}, expected ${EXPECT_RC}\nstdout: ${out}\nstderr: ${err}")
endif()
set(all "${out}${err}")
if(NOT all MATCHES "${EXPECT_REGEX}")
  message(FATAL_ERROR "output does not match '${EXPECT_REGEX}'\nstdout: ${out}\nstderr: ${err}")
endif()
if(EXPECT_LINES)
  # Errors must be one line on stderr.
  string(REGEX MATCHALL "\n" newlines "${err}")
  list(LENGTH newlines n)
  if(NOT n EQUAL 1)
    message(FATAL_ERROR "expected a one-line error, got ${n} lines:\n${err}")
  endif()
endif()
message(STATUS "ok: exit ${rc}")
