# lensvp run: what the summary and --stats report — the k in force after key presses beside the
# boot k, warnings held back by --quiet / --max-warnings, and the built-in pattern moving.
include(${CMAKE_CURRENT_LIST_DIR}/lensvp_cli.cmake)

# k: the boot value; k_end: the K register at the end, after two '+' presses of 0.05.
file(WRITE ${WORK}/keys.txt "40 +\n60 +\n")
run(TRUE run --firmware --frames 6 --keys ${WORK}/keys.txt --stats ${WORK}/keys.json --quiet)
file(READ ${WORK}/keys.json OUT)
json_get(k k)
json_get(k_end k_end)
expect_match("${k}" "^0\\.(3|2999999)" "boot k")
expect_match("${k_end}" "^0\\.(4|39999)" "k in force at the end")
run(TRUE run --frames 2 --k 0.25 --stats ${WORK}/plain.json --quiet)
file(READ ${WORK}/plain.json OUT)
json_get(k_end k_end)
expect_match("${k_end}" "^0\\.25" "k_end without keys is the boot k (Q16.16)")

# Underrun warnings: none with --quiet, N with --max-warnings N and a line for the rest.
function(expect_underrun_warnings count what)
  string(REGEX MATCHALL "underrun pixel" shown "${ERR}")
  list(LENGTH shown n)
  if(NOT n EQUAL count)
    message(FATAL_ERROR "${what}: ${n} underrun warnings printed, not ${count}: ${ERR}")
  endif()
endfunction()
run(TRUE run --interp four --frames 2 --quiet)
if(ERR MATCHES "underrun")
  message(FATAL_ERROR "--quiet printed warnings: ${ERR}")
endif()
run(TRUE run --interp four --frames 2 --quiet --max-warnings 3)
expect_underrun_warnings(3 "--max-warnings 3")
expect_error("further underruns counted, not reported")  # (the display reports 3: none held back)
run(TRUE run --interp four --frames 2 --stats ${WORK}/w.json)
expect_underrun_warnings(10 "by default")
run(FALSE run --frames 1 --max-warnings -1)
# More than the models' own 10: the display reports as many as asked for.
run(TRUE run --interp four --frames 2 --quiet --max-warnings 50)
expect_underrun_warnings(50 "--max-warnings 50")
# Every frame underruns: the sustainable rate below the display's says why, and output_fps is
# frames over their whole periods (never above the display's rate).
run(TRUE run --interp four --frames 2 --max-warnings 0 --stats ${WORK}/four.json --force)
expect_match("${OUT}" "output 0 frames without underrun \\(0.00 fps of 59.94\\)" "four: no good frame")
expect_match("${OUT}" "sustainable 14.99 fps \\(a display that slow; the 59.94 fps one is not held at this clock"
             "four: the sustainable rate says why it is below the display's")
run(TRUE run --frames 3 --stats ${WORK}/good.json --force --quiet)
file(READ ${WORK}/good.json good)
string(JSON fps GET "${good}" output_fps)
# (the display's 59.9404762 fps to the picosecond the line period is held in; by sim time: 60.13)
if(NOT fps MATCHES "^59\\.94047")
  message(FATAL_ERROR "3 good frames: output_fps ${fps}, not the display's 59.9404762")
endif()

# The built-in pattern's marker moves: displayed frames from 3 on (decoded video) differ.
run(TRUE run --frames 9 --stats ${WORK}/m.json --quiet)
file(READ ${WORK}/m.json OUT)
set(sums "")
foreach(i RANGE 3 8)
  json_get(c output_checksums ${i})
  list(APPEND sums "${c}")
endforeach()
list(REMOVE_DUPLICATES sums)
list(LENGTH sums distinct)
if(distinct LESS 3)
  message(FATAL_ERROR "displayed frames 3..8 show only ${distinct} different pictures: the marker does not move")
endif()

# Start-up: a run on the built-in pattern loads neither OpenCV's imgcodecs nor videoio (about 220
# shared libraries); writing frames loads them, through the media plugin (models/media).
execute_process(COMMAND ${CMAKE_COMMAND} -E env LD_DEBUG=libs ${LENSVP} run --frames 1 --quiet
                RESULT_VARIABLE rc ERROR_VARIABLE dbg OUTPUT_QUIET)
if(NOT rc EQUAL 0 OR dbg MATCHES "libopencv_imgcodecs|libopencv_videoio|liblensvp_media")
  message(FATAL_ERROR "a pattern run loaded the image/video libraries (exit ${rc})")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} -E env LD_DEBUG=libs ${LENSVP} run --frames 1 --quiet --out ${WORK}/frames
                RESULT_VARIABLE rc ERROR_VARIABLE dbg OUTPUT_QUIET)
if(NOT rc EQUAL 0 OR NOT dbg MATCHES "liblensvp_media" OR NOT EXISTS ${WORK}/frames/frame_00000.png)
  message(FATAL_ERROR "--out should load the media plugin and write frame_00000.png (exit ${rc})")
endif()
