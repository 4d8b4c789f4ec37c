#!/usr/bin/python3
"""--itrace and --coverage on the shipped firmware's boot, against independent references.

--itrace: one line per retired instruction (their count equals `instructions` in --stats), each
instruction's bits are those in the ELF, and its disassembly agrees with GNU objdump's
(-M no-aliases,numeric: mnemonic and operands); --trace-window bounds it.  --coverage: an lcov
tracefile that Debian's genhtml renders, the boot's functions hit, the key handler's not.

    itrace_coverage_test.py LENSVP ELF WORK
"""
import json
import os
import re
import shutil
import subprocess
import sys

lensvp, elf, work = sys.argv[1:4]
shutil.rmtree(work, ignore_errors=True)
os.makedirs(work)


def fail(msg):
    print("FAIL:", msg)
    sys.exit(1)


def run(*args):
    p = subprocess.run([lensvp, "run", "--firmware", elf, "--quiet", "--force", *args], cwd=work,
                       capture_output=True, text=True, timeout=600)
    if p.returncode != 0:
        fail(f"lensvp {' '.join(args)}: exit {p.returncode}\n{p.stderr}")
    return p


# 1. The whole boot and one frame's interrupts.
run("--frames", "1", "--itrace", "it.txt", "--coverage", "cov.info", "--stats", "s.json")
stats = json.load(open(os.path.join(work, "s.json")))
lines = [l for l in open(os.path.join(work, "it.txt")) if not l.startswith("#")]
instructions = stats["counters"]["rv32"]["instructions"]
if len(lines) != instructions:
    fail(f"{len(lines)} trace lines, {instructions} instructions retired")
if stats["traces"]["itrace"]["lines"] != instructions or stats["traces"]["itrace"]["truncated"]:
    fail(f"stats traces.itrace: {stats['traces']['itrace']}")

# objdump's view of every instruction: address -> (bits, "mnemonic operands").
dump = subprocess.run(["riscv64-unknown-elf-objdump", "-d", "-M", "no-aliases,numeric", elf],
                      capture_output=True, text=True, check=True).stdout
ref = {}
for m in re.finditer(r"^[ \t]*([0-9a-f]+):[ \t]+([0-9a-f]+)[ \t]+(\S+)[ \t]*([^\n#<]*)", dump, re.M):
    ref[int(m.group(1), 16)] = (int(m.group(2), 16), m.group(3), m.group(4).strip())

row = re.compile(r"^\s*([0-9.]+) 0x([0-9a-f]{8}) ([0-9a-f]{4,8}) (\S*)\s+(\S+)(.*)$")
checked = set()
last_t = -1.0
for l in lines:
    m = row.match(l)
    if not m:
        fail(f"not a trace line: {l!r}")
    t, pc, bits, mnem, rest = float(m.group(1)), int(m.group(2), 16), int(m.group(3), 16), m.group(5), m.group(6)
    if t < last_t:
        fail(f"time goes back at {l!r}")
    last_t = t
    if pc not in ref:
        fail(f"pc 0x{pc:x} is no instruction objdump knows")
    rbits, rmnem, rops = ref[pc]
    if bits != rbits:
        fail(f"0x{pc:x}: bits {bits:x}, the ELF has {rbits:x}")
    if pc in checked or len(m.group(3)) == 4:  # compressed: objdump names the c. form, ours the base
        continue
    checked.add(pc)
    ops = re.sub(r"\s{2,}.*$", "", rest.strip())  # the operands, before the register written
    # objdump -M numeric says x10 where we say a0; branch/jump targets are hex addresses in both.
    names = ["zero", "ra", "sp", "gp", "tp", "t0", "t1", "t2", "s0", "s1"] + [f"a{i}" for i in range(8)] + \
            [f"s{i}" for i in range(2, 12)] + [f"t{i}" for i in range(3, 7)]
    ours = re.sub(r"\b(" + "|".join(sorted(names, key=len, reverse=True)) + r")\b",
                  lambda r: f"x{names.index(r.group(1))}", ops)
    theirs = re.sub(r"\b0x0*([0-9a-f]+)\b", r"0x\1", rops)
    ours = re.sub(r"\b0x0*([0-9a-f]+)\b", r"0x\1", ours).replace(" ", "")
    if rmnem in ("beq", "bne", "blt", "bge", "bltu", "bgeu", "jal"):  # objdump: the target in bare hex
        ours = re.sub(r"0x([0-9a-f]+)$", r"\1", ours)
    theirs = theirs.replace(" ", "")
    if mnem != rmnem or (ours != theirs and not rmnem.startswith("csr")):
        fail(f"0x{pc:x}: we say '{mnem} {ops}', objdump '{rmnem} {rops}'")
if len(checked) < 100:
    fail(f"only {len(checked)} distinct 32-bit instructions compared")

# 2. The window: the first millisecond only.
run("--frames", "1", "--itrace", "win.txt", "--trace-window", "0:1", "--stats", "w.json")
w = [l for l in open(os.path.join(work, "win.txt")) if not l.startswith("#")]
if not w or not 0 < len(w) < len(lines) or float(w[-1].split()[0]) > 1000.0:
    fail(f"--trace-window 0:1 kept {len(w)} lines, the last at {w[-1].split()[0] if w else '-'} us")

# 3. Coverage: genhtml reads it; the boot ran, the key handler did not.
cov = stats["coverage"]
if not (cov["lines"] > 100 and 0 < cov["lines_hit"] < cov["lines"] and cov["functions_hit"] > 5):
    fail(f"coverage figures: {cov}")
info = open(os.path.join(work, "cov.info")).read()
if not re.search(r"^FNDA:[1-9][0-9]*,lensvp_fw_boot$", info, re.M):
    fail("lensvp_fw_boot not counted as run")
if not re.search(r"^FNDA:0,lensvp_drv_pop_key$", info, re.M):
    fail("lensvp_drv_pop_key (only a key press calls it) counted as run without a key")
if not re.search(r"^DA:[0-9]+,0$", info, re.M) or not re.search(r"^DA:[0-9]+,[1-9][0-9]*$", info, re.M):
    fail("no line both run and not run")
genhtml = shutil.which("genhtml")
if genhtml:
    p = subprocess.run([genhtml, "-q", "-o", os.path.join(work, "html"), os.path.join(work, "cov.info")],
                       capture_output=True, text=True)
    index = os.path.join(work, "html", "index.html")
    if p.returncode != 0 or not os.path.exists(index):
        fail(f"genhtml failed: {p.stderr}")
    if not re.search(r"headerCovTableEntry\w*\">\s*[0-9.]+\s*%", open(index).read()):
        fail("genhtml's page has no coverage figure")
else:
    print("note: genhtml (lcov) not installed: the tracefile was not rendered (scripts/deps installs lcov)")
print(f"ok: {len(lines)} instructions traced, {len(checked)} distinct ones agree with objdump, "
      f"{cov['lines_hit']}/{cov['lines']} lines covered")
