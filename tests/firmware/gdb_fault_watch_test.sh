#!/usr/bin/env bash
# gdb-multiarch against the board as a firmware engineer uses it for faults and data:
#  1. a planted store to an unmapped address stops gdb at the faulting instruction with
#     SIGSEGV (not in the trap handler), `bt` shows main; continuing delivers it to the
#     firmware's handler, which gives up, and --fail-on-trap ends the run (exit 4);
#  2. a hardware watchpoint (Z2) on the firmware's vsync counter stops where the ISR writes it,
#     `bt` from the ISR reaches the interrupted code through the trap entry's CFI, and the
#     monitor commands answer.  Every step has a timeout: nothing here can hang the CI.
#   gdb_fault_watch_test.sh LENSVP FW_ELF BUG_ELF WORK
set -euo pipefail
lensvp=$1 fw=$2 bug=$3 work=$4
rm -rf "$work" && mkdir -p "$work" && cd "$work"
fail() { echo "FAIL: $*"; echo "--- lensvp:"; cat lensvp.err || true; echo "--- gdb:"; cat gdb.out || true; exit 1; }

# start ELF ARGS...: lensvp in the background, waiting for gdb; sets pid and port.
start() {
  local elf=$1
  shift
  rm -f lensvp.err
  timeout 120 "$lensvp" run --firmware "$elf" --gdb 0 --quiet "$@" 2> lensvp.err &
  pid=$!
  port=""
  for _ in $(seq 600); do
    port=$(grep -o '127\.0\.0\.1:[0-9]*' lensvp.err 2>/dev/null | head -1 | cut -d: -f2 || true)
    [ -n "$port" ] && break
    sleep 0.1
  done
  [ -n "$port" ] || fail "no 'waiting for gdb' line"
}

# 1. The fault stops gdb where it happens.
start "$bug" --frames 3 --fail-on-trap
timeout 120 gdb-multiarch --batch -nx -ex 'set confirm off' -ex 'set pagination off' \
  -ex "file $bug" -ex "target remote 127.0.0.1:$port" \
  -ex 'continue' -ex 'bt' -ex 'x/i $pc' -ex 'printf "mcause_before=0x%x\n", $mcause' \
  -ex 'continue' > gdb.out 2>&1 || true
set +e
wait "$pid"
rc=$?
set -e
grep -q 'Program received signal SIGSEGV' gdb.out || fail "the store access fault did not stop gdb with SIGSEGV"
grep -qE '^#0 .* main \(\)' gdb.out || fail "gdb did not stop in main at the faulting store"
grep -qE '=> 0x[0-9a-f]+ <main\+[0-9]+>:\s+s[wbh]' gdb.out || fail "pc is not the faulting store"
grep -q 'mcause_before=0x0$' gdb.out || fail "the trap was taken before gdb saw the fault"
[ "$rc" -eq 4 ] || fail "delivered to the handler that gives up, --fail-on-trap should end the run with 4, got $rc"
grep -q 'firmware trap: store access fault' lensvp.err || fail "no --fail-on-trap line"

# 2. A watchpoint on the vsync counter, a backtrace from the ISR, the monitor.
start "$fw" --frames 3
timeout 120 gdb-multiarch --batch -nx -ex 'set confirm off' -ex 'set pagination off' \
  -ex "file $fw" -ex "target remote 127.0.0.1:$port" \
  -ex 'watch lensvp_fw.vsyncs' -ex 'continue' -ex 'bt' \
  -ex 'monitor cpu' -ex 'monitor frames' -ex 'monitor help' \
  -ex 'delete' -ex 'continue' > gdb.out 2>&1 || true
wait "$pid" || fail "lensvp exited with $?"
grep -q 'Hardware watchpoint 1: lensvp_fw.vsyncs' gdb.out || fail "gdb did not use a hardware watchpoint (Z2)"
grep -q 'Old value = 0' gdb.out && grep -q 'New value = 1' gdb.out || fail "the watchpoint did not show 0 -> 1"
grep -qE '^#0 .*lensvp_fw_isr' gdb.out || fail "the watchpoint did not stop in the ISR"
grep -qE '^#[0-9]+ +<signal handler called>' gdb.out || fail "bt does not show the trap entry (a signal frame)"
grep -qE '^#[0-9]+ .*(lensvp_start|hal_wait_for_interrupt)' gdb.out || fail "bt does not reach the interrupted code (CFI)"
grep -q 'instructions, .* cycles' gdb.out || fail "monitor cpu did not answer"
grep -q 'output frames, .* underrun pixels' gdb.out || fail "monitor frames did not answer"
grep -q 'reset-counters' gdb.out || fail "monitor help does not list the commands"
grep -q 'exited normally' gdb.out || fail "the run did not end under gdb"
echo "ok"
