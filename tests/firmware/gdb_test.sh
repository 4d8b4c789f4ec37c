#!/usr/bin/env bash
# A firmware engineer's session, in CI: boot the rv32 image with --gdb, and with gdb-multiarch
# break at the boot function, read a register and a device register, step, break in the key
# handler's K write and see the new k, then continue to the end of the run.  Every step has a
# timeout: nothing here can hang the CI.
#   gdb_test.sh LENSVP ELF WORK
set -euo pipefail
lensvp=$1 elf=$2 work=$3
rm -rf "$work" && mkdir -p "$work" && cd "$work"
fail() { echo "FAIL: $*"; echo "--- lensvp:"; cat lensvp.err || true; echo "--- gdb:"; cat gdb.out || true; exit 1; }

printf '30 +\n' > keys.txt
timeout 120 "$lensvp" run --firmware "$elf" --frames 4 --keys keys.txt --gdb 0 --stats s.json --quiet 2> lensvp.err &
pid=$!
port=""
for _ in $(seq 600); do  # up to 60 s (sanitizer builds start slowly)
  port=$(grep -o '127\.0\.0\.1:[0-9]*' lensvp.err 2>/dev/null | head -1 | cut -d: -f2 || true)
  [ -n "$port" ] && break
  sleep 0.1
done
[ -n "$port" ] || fail "no 'waiting for gdb' line"
grep -q "waiting for gdb on 127.0.0.1:$port" lensvp.err || fail "the stub must listen on 127.0.0.1 only"

# The port is taken: a second run refuses it with one line and exit status 2.
set +e
timeout 20 "$lensvp" run --firmware "$elf" --frames 1 --gdb "$port" --quiet 2> busy.err
rc=$?
set -e
[ "$rc" -eq 2 ] || fail "a port in use: exit $rc, not 2"
grep -q "cannot listen on 127.0.0.1:$port" busy.err || fail "port in use: $(cat busy.err)"

timeout 120 gdb-multiarch --batch -nx \
  -ex 'set confirm off' -ex 'set pagination off' \
  -ex "file $elf" -ex "target remote 127.0.0.1:$port" \
  -ex 'break lensvp_fw_boot' -ex 'continue' \
  -ex 'printf "sp=0x%x\n", $sp' \
  -ex 'x/wx 0x40000000' \
  -ex 'printf "pc_before=0x%x\n", $pc' -ex 'stepi' -ex 'printf "pc_after=0x%x\n", $pc' \
  -ex 'delete' -ex 'break lensvp_drv_write_k' -ex 'continue' -ex 'continue' \
  -ex 'printf "k=%u keys=%u\n", $a0, lensvp_fw.keys' \
  -ex 'printf "mcause=0x%x\n", $mcause' \
  -ex 'delete' -ex 'continue' > gdb.out 2>&1 || fail "gdb-multiarch failed"
wait "$pid" || fail "lensvp exited with $?"

grep -q 'Breakpoint 1, lensvp_fw_boot' gdb.out || fail "no stop at the boot function"
grep -q 'sp=0x1[0-9a-f][0-9a-f][0-9a-f]$' gdb.out || fail "sp is not in the stack at the top of the 8 KiB RAM"
grep -qE '^0x40000000:\s+0x4c565031' gdb.out || fail "the ID register did not read LVP1 through debug transport"
before=$(sed -n 's/^pc_before=//p' gdb.out)
after=$(sed -n 's/^pc_after=//p' gdb.out)
[ -n "$before" ] && [ -n "$after" ] && [ "$before" != "$after" ] || fail "stepi did not move the pc ($before -> $after)"
grep -q 'k_q16=k_q16@entry=19661' gdb.out || fail "the boot's K write (k = 0.3) was not hit"
grep -q '^k=22938 keys=1$' gdb.out || fail "the key press's K write (0.3 + 0.05) was not hit"
grep -q '^mcause=0x8000000b$' gdb.out || fail "the key was not served from the external interrupt"
grep -q 'exited normally' gdb.out || fail "the run did not end under gdb"
grep -q '"k_final": *0.350006' s.json || fail "stats: $(cat s.json)"
# The displayed frames under gdb are those of the same run without it, and the key changed them.
timeout 120 "$lensvp" run --firmware "$elf" --frames 4 --keys keys.txt --stats plain.json --quiet
printf '# no key\n' > nokey.txt
timeout 120 "$lensvp" run --firmware "$elf" --frames 4 --keys nokey.txt --stats nokey.json --quiet
sums() { tr -d ' \n' < "$1" | grep -o '"output_checksums":\[[^]]*\]'; }
[ -n "$(sums s.json)" ] && [ "$(sums s.json)" = "$(sums plain.json)" ] || fail "gdb changed the displayed frames"
[ "$(sums s.json)" != "$(sums nokey.json)" ] || fail "the key press did not change the displayed frames"
echo "gdb session OK (port $port)"
