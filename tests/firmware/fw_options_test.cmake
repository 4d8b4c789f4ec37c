# The firmware-test options as a user meets them: --console to a file (the bytes as sent, no
# prefix, stdout without them), --fail-on-trap any on a firmware without exceptions, and
# every misuse refused in one line with exit 2 before anything runs.
#   -DLENSVP= -DWORK= -DHELLO=<sw/tests/hello.elf> -DSTORE_BUG=<sw/tests/bug_store_unmapped.elf>
include(${CMAKE_CURRENT_LIST_DIR}/../cli/lensvp_cli.cmake)

run(TRUE run --firmware ${HELLO} --frames 3 --quiet --require-verdict --console con.txt)
file(READ ${WORK}/con.txt console)
expect_match("${console}" "^hello from the rv32 core\nnumber -42" "--console FILE holds the bytes as sent")
if(OUT MATCHES "console\\|")
  message(FATAL_ERROR "with --console FILE nothing of the console goes to stdout: ${OUT}")
endif()
run(FALSE run --firmware ${HELLO} --frames 3 --quiet --console con.txt)
expect_error("'con.txt' exists")

# The shipped firmware takes no exception, does not hang and runs the unit: exit 0.
run(TRUE run --firmware --frames 3 --quiet --fail-on-trap any --fail-on-error --fail-on-hang 20 --stats s.json)
file(READ ${WORK}/s.json stats)
string(JSON verdict TYPE "${stats}" verdict)
if(NOT verdict STREQUAL "NULL")
  message(FATAL_ERROR "a run nothing ended early has verdict null: ${verdict}")
endif()

run(FALSE run --frames 3 --console c2.txt)
expect_error("--console needs the rv32 image")
run(FALSE run --firmware host --frames 3 --fail-on-trap)
expect_error("--fail-on-trap needs the rv32 image")
run(FALSE run --frames 3 --require-verdict)
expect_error("--require-verdict needs the rv32 image")
run(FALSE run --platform hd720 --frames 3 --fail-on-error)
expect_error("options of --platform rc100")
run(FALSE run --firmware ${HELLO} --frames 3 --fail-on-trap=sometimes)
expect_error("--fail-on-trap")
run(FALSE run --firmware ${HELLO} --frames 3 --fail-on-hang 0)
expect_error("--fail-on-hang")
run(FALSE run --firmware ${HELLO} --frames 3 --console-in missing.txt)
expect_error("--console-in")
file(WRITE ${WORK}/in.txt "x\n")
run(FALSE run --firmware ${HELLO} --frames 3 --console in.txt --console-in in.txt)
expect_error("in.txt")
run(FALSE run --firmware ${HELLO} --frames 3 --console same.json --stats same.json)
expect_error("same")

# Without any --fail-on-*: exit 0, but the summary and --stats say what went wrong.
run(TRUE run --firmware ${STORE_BUG} --frames 2 --stats bug.json)
expect_match("${OUT}" "firmware trouble: it stopped at an exception \\(lensvp_last_trap: mcause 7" "the summary")
file(READ ${WORK}/bug.json stats)
string(JSON mcause GET "${stats}" firmware last_trap mcause)
string(JSON mtval GET "${stats}" firmware last_trap mtval)
if(NOT mcause EQUAL 7 OR NOT mtval STREQUAL "0x4010000c")
  message(FATAL_ERROR "firmware.last_trap: mcause ${mcause}, mtval ${mtval}")
endif()
