# Runs a program and checks its exit code and output (cmake -P script).
#   -DPROGRAM=path  -DARGS=a|b|c (arguments separated by '|')  -DWORKDIR=dir
#   -DEXPECT_EXIT=n
#   -DEXPECT_STDERR=regex   (optional) stderr must match
#   -DEXPECT_STDOUT=regex   (optional) stdout must match
#   -DONE_LINE=ON           (optional) stderr is exactly one line
string(REPLACE "|" ";" args "${ARGS}")
execute_process(COMMAND ${PROGRAM} ${args}
                WORKING_DIRECTORY ${WORKDIR}
                RESULT_VARIABLE code OUTPUT_VARIABLE out ERROR_VARIABLE err)
message(STATUS "exit ${code}\nstdout: ${out}\nstderr: ${err}")
if(NOT code STREQUAL "${EXPECT_EXIT}")
  message(FATAL_ERROR "exit code ${code}, expected ${EXPECT_EXIT}")
endif()
if(DEFINED EXPECT_STDERR AND NOT err MATCHES "${EXPECT_STDERR}")
  message(FATAL_ERROR "stderr does not match \"${EXPECT_STDERR}\"")
endif()
if(DEFINED EXPECT_STDOUT AND NOT out MATCHES "${EXPECT_STDOUT}")
  message(FATAL_ERROR "stdout does not match \"${EXPECT_STDOUT}\"")
endif()
if(ONE_LINE)
  string(REGEX MATCHALL "\n" newlines "${err}")
  list(LENGTH newlines n)
  if(NOT n EQUAL 1)
    message(FATAL_ERROR "stderr has ${n} lines, expected exactly one")
  endif()
endif()
