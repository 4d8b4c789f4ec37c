# Shared by the command-line test scripts (cmake -P): drive `lensvp` as a user would.
# Needs LENSVP (the binary) and WORK (a scratch directory, emptied here; commands run in it).
#   run(TRUE args...)   expects exit status 0
#   run(FALSE args...)  expects exit status 2 (a user's error: one line saying what is wrong)
# Afterwards OUT and ERR hold what it printed.
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})
function(run expect_ok)
  execute_process(COMMAND ${LENSVP} ${ARGN} WORKING_DIRECTORY ${WORK} RESULT_VARIABLE rc OUTPUT_VARIABLE out
                  ERROR_VARIABLE err)
  if(expect_ok AND NOT rc EQUAL 0)
    message(FATAL_ERROR "lensvp ${ARGN} failed (${rc}): ${out}${err}")
  elseif(NOT expect_ok AND NOT rc EQUAL 2)
    message(FATAL_ERROR "lensvp ${ARGN} should have failed with exit 2, got ${rc}: ${out}${err}")
  endif()
  set(OUT "${out}" PARENT_SCOPE)
  set(ERR "${err}" PARENT_SCOPE)
endfunction()
# text matches regex, else fail saying what was being checked.
function(expect_match text regex what)
  if(NOT text MATCHES "${regex}")
    message(FATAL_ERROR "${what}: '${text}' does not match '${regex}'")
  endif()
endfunction()
# The last command's error message says `needle`.
function(expect_error needle)
  if(NOT ERR MATCHES "${needle}")
    message(FATAL_ERROR "error should say '${needle}': ${ERR}")
  endif()
endfunction()
# var = the last command's JSON output at key (and sub-keys).
function(json_get var key)
  string(JSON v ERROR_VARIABLE jerr GET "${OUT}" ${key} ${ARGN})
  if(jerr)
    message(FATAL_ERROR "JSON lacks ${key} ${ARGN}: ${OUT}")
  endif()
  set(${var} "${v}" PARENT_SCOPE)
endfunction()
# run(FALSE args... OPTION ""): an empty value (cmake drops "" from a list, so given apart).
function(run_empty_value option)
  execute_process(COMMAND ${LENSVP} ${ARGN} ${option} "" WORKING_DIRECTORY ${WORK} RESULT_VARIABLE rc OUTPUT_VARIABLE out
                  ERROR_VARIABLE err)
  if(NOT rc EQUAL 2)
    message(FATAL_ERROR "lensvp ${ARGN} ${option} '' should have failed with exit 2, got ${rc}: ${out}${err}")
  endif()
  set(OUT "${out}" PARENT_SCOPE)
  set(ERR "${err}" PARENT_SCOPE)
endfunction()
# The last command printed exactly one line on stderr.
function(expect_one_line what)
  string(REGEX MATCHALL "\n" nl "${ERR}")
  list(LENGTH nl n)
  if(NOT n EQUAL 1)
    message(FATAL_ERROR "${what}: expected one line on stderr, got ${n}: ${ERR}")
  endif()
endfunction()
