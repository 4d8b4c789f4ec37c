# One firmware test on the board, as a CI runs it: `lensvp run --firmware ELF` with every
# --fail-on-* and --require-verdict; the exit status, the one line on stderr, the console on
# stdout and --stats' verdict must be what the test expects.
#   -DLENSVP= -DWORK= -DELF= -DSTATUS=<exit status> -DLINE=<regex on stderr, "" none>
#   -DCONSOLE=<regex on stdout> [-DARGS=<more run options, ;-separated>]
include(${CMAKE_CURRENT_LIST_DIR}/../cli/lensvp_cli.cmake)
execute_process(COMMAND ${LENSVP} run --platform rc100 --firmware ${ELF} --fail-on-trap --fail-on-error
                        --fail-on-hang --require-verdict --frames 30 --stats ${WORK}/s.json ${ARGS}
                WORKING_DIRECTORY ${WORK} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL STATUS)
  message(FATAL_ERROR "exit status ${rc}, expected ${STATUS}:\n${out}${err}")
endif()
if(LINE AND NOT err MATCHES "${LINE}")
  message(FATAL_ERROR "stderr does not say '${LINE}':\n${err}")
endif()
if(NOT LINE AND NOT STATUS EQUAL 0)
  message(FATAL_ERROR "a failing test needs its LINE")
endif()
if(CONSOLE AND NOT out MATCHES "${CONSOLE}")
  message(FATAL_ERROR "the console does not show '${CONSOLE}':\n${out}")
endif()
file(READ ${WORK}/s.json stats)
string(JSON verdict_status GET "${stats}" verdict exit_status)
if(NOT verdict_status EQUAL STATUS)
  message(FATAL_ERROR "--stats verdict.exit_status ${verdict_status}, expected ${STATUS}")
endif()
