# Issue #13: SIGINT / SIGTERM stop a run at the next frame boundary: the summary and --stats
# ("interrupted": true, the frames done) are written, no image is truncated; a second
# signal exits at once, leaving no partial file either.
include(${CMAKE_CURRENT_LIST_DIR}/lensvp_cli.cmake)
# Starts a long run, waits for its third frame on disk, sends the signal(s); RC, OUT, ERR.
function(run_and_signal signals)
  execute_process(
    COMMAND sh -c "\"$0\" run --frames 100000 --out frames --stats s.json & p=$!
                   i=0; while [ ! -e frames/frame_00002.png ] && [ $i -lt 600 ]; do sleep 0.1; i=$((i+1)); done
                   for s in ${signals}; do kill -$s $p; done
                   wait $p" ${LENSVP}
    WORKING_DIRECTORY ${WORK} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err TIMEOUT 120)
  set(RC "${rc}" PARENT_SCOPE)
  set(OUT "${out}" PARENT_SCOPE)
  set(ERR "${err}" PARENT_SCOPE)
endfunction()
function(expect_whole_frames)
  file(GLOB left ${WORK}/frames/.*tmp*)
  if(left)
    message(FATAL_ERROR "temporary files left: ${left}")
  endif()
  file(GLOB frames ${WORK}/frames/frame_*.png)
  list(LENGTH frames n)
  if(n LESS 3)
    message(FATAL_ERROR "only ${n} frames written")
  endif()
  foreach(f ${frames})  # each one a whole PNG (correct reads it back)
    execute_process(COMMAND ${LENSVP} correct ${f} ${WORK}/check.png --k 0 --force RESULT_VARIABLE rc
                    OUTPUT_QUIET ERROR_VARIABLE err)
    if(NOT rc EQUAL 0)
      message(FATAL_ERROR "${f} is not a whole PNG: ${err}")
    endif()
  endforeach()
  set(N_FRAMES ${n} PARENT_SCOPE)
endfunction()

run_and_signal(INT)
if(NOT RC EQUAL 130)
  message(FATAL_ERROR "SIGINT: exit ${RC} (expected 130): ${OUT}${ERR}")
endif()
expect_match("${OUT}" "interrupted by SIGINT: stopped at a frame boundary" "the summary says it was interrupted")
expect_match("${OUT}" "rc100: [0-9]+ output frames" "the summary is printed")
file(READ ${WORK}/s.json stats)
string(JSON interrupted GET "${stats}" interrupted)
string(JSON done GET "${stats}" output_frames)
if(NOT interrupted STREQUAL "ON" AND NOT interrupted STREQUAL "true")
  message(FATAL_ERROR "--stats lacks \"interrupted\": true: ${interrupted}")
endif()
expect_whole_frames()
if(NOT done EQUAL N_FRAMES)
  message(FATAL_ERROR "--stats says ${done} frames, ${N_FRAMES} written")
endif()

file(REMOVE_RECURSE ${WORK}/frames ${WORK}/s.json)
run_and_signal(TERM)
if(NOT RC EQUAL 143)
  message(FATAL_ERROR "SIGTERM: exit ${RC} (expected 143): ${OUT}${ERR}")
endif()
expect_match("${OUT}" "interrupted by SIGTERM" "SIGTERM summary")

# A second signal: out at once, no partial file (the stats may or may not have been written).
file(REMOVE_RECURSE ${WORK}/frames ${WORK}/s.json)
run_and_signal("INT INT")
if(NOT RC EQUAL 130)
  message(FATAL_ERROR "two SIGINTs: exit ${RC} (expected 130): ${OUT}${ERR}")
endif()
expect_whole_frames()
file(GLOB left ${WORK}/.*tmp*)
if(left)
  message(FATAL_ERROR "temporary files left: ${left}")
endif()

# Issue #28: waiting for gdb is interruptible: SIGINT ends the run as any interrupted run
# (exit 130, the stats written and marked interrupted), not only SIGKILL.
file(REMOVE ${WORK}/g.json ${WORK}/gdb.err)
execute_process(
  COMMAND sh -c "\"$0\" run --frames 4 --firmware --gdb 0 --stats g.json 2> gdb.err & p=$!
                 i=0; while ! grep -q 'waiting for gdb' gdb.err 2>/dev/null && [ $i -lt 300 ]; do sleep 0.1; i=$((i+1)); done
                 kill -INT $p
                 wait $p" ${LENSVP}
  WORKING_DIRECTORY ${WORK} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err TIMEOUT 60)
if(NOT rc EQUAL 130)
  file(READ ${WORK}/gdb.err gerr)
  message(FATAL_ERROR "SIGINT while waiting for gdb: exit ${rc} (expected 130): ${out}${err}${gerr}")
endif()
file(READ ${WORK}/g.json gstats)
string(JSON interrupted GET "${gstats}" interrupted)
expect_match("${interrupted}" "ON|true" "the stats say the run was interrupted")

# gdb's kill ends the run as an interrupted one: exit 130, the stats marked interrupted.
file(REMOVE ${WORK}/k.json ${WORK}/kill.err)
file(WRITE ${WORK}/kill_client.py [=[
import re, socket, subprocess, sys, time
p = subprocess.Popen([sys.argv[1], "run", "--frames", "4", "--firmware", "--gdb", "0", "--stats", "k.json", "--quiet"],
                     stderr=subprocess.PIPE, text=True)
line = p.stderr.readline()
port = int(re.search(r"127\.0\.0\.1:(\d+)", line).group(1))
s = socket.create_connection(("127.0.0.1", port), timeout=10)
s.sendall(b"$k#6b")
try:
    s.recv(16)
except OSError:
    pass
p.stderr.read()
sys.exit(p.wait(timeout=60))
]=])
execute_process(COMMAND /usr/bin/python3 ${WORK}/kill_client.py ${LENSVP} WORKING_DIRECTORY ${WORK}
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err TIMEOUT 90)
if(NOT rc EQUAL 130)
  message(FATAL_ERROR "gdb kill: exit ${rc} (expected 130): ${out}${err}")
endif()
file(READ ${WORK}/k.json kstats)
string(JSON interrupted GET "${kstats}" interrupted)
expect_match("${interrupted}" "ON|true" "the stats of a run gdb killed say it was interrupted")
