#!/usr/bin/python3
"""Replays the hostile-user findings of the reliability issue (#28) against any build.

    hostile_cases.py --lensvp BIN --root SRCDIR --elf FIRMWARE.elf [--work DIR] [--only SUBSTR] [--json FILE]

BIN is the `lensvp` binary under test, SRCDIR the source tree whose scripts/ (sweep, report) go
with it, FIRMWARE.elf the real rv32 image (build/sw/lensvp_fw_rv32.elf; give the same one to an
old and a new build: the crafted images are made from it by patching bytes).  Every finding of
the issue is one or more cases; each runs in a fresh directory under --work (default: a new
temporary directory, removed at the end), every process in its own session with a timeout (a
hang is a FAIL, its whole process group is killed).  A case checks behaviour, not wording —
exit status, the number of lines on stderr, what is left on disk — so that it means the same on
a build from before the fixes.  Prints one line a case, then "N of M hold" per group (high,
medium, low) and in total; exit status 0 when every case holds, 1 otherwise.

Standard library only; no shell: every command is an argument list.
"""

import argparse
import csv
import json
import os
import re
import resource
import select
import shutil
import signal
import socket
import stat
import struct
import subprocess
import sys
import tempfile
import time
import traceback
import zlib

DEFAULT_TIMEOUT = 20.0        # s a command may take before it counts as hung
QUICK = 5.0                   # s for what must be refused "at once" (FIFOs, big ELFs, signals)
MEMORY_LIMIT = 4 << 30        # RLIMIT_AS of every child: an unbounded read or a MemoryError cannot take the machine


# --- the case registry ----------------------------------------------------------------------------

class Fail(Exception):
    """A case does not hold; the message says why."""


class Case:
    def __init__(self, group, cid, description, fn):
        self.group, self.id, self.description, self.fn = group, cid, description, fn

    @property
    def name(self):
        return f"{self.group}/{self.id}"


CASES = []
GROUPS = ("high", "medium", "low")


def case(group, cid):
    """Registers fn(t) as case GROUP/ID; its docstring's first line is the description."""
    assert group in GROUPS

    def register(fn):
        doc = (fn.__doc__ or fn.__name__).strip().splitlines()[0]
        assert all(c.name != f"{group}/{cid}" for c in CASES), cid
        CASES.append(Case(group, cid, doc, fn))
        return fn
    return register


def check(cond, why):
    if not cond:
        raise Fail(why)


def short(text, n=160):
    """text on one line, cut to n characters, for a FAIL's detail."""
    text = " ".join(str(text).split())
    return text if len(text) <= n else text[:n - 3] + "..."


# --- running commands -----------------------------------------------------------------------------

class Result:
    """What a finished (or killed) command did."""

    def __init__(self, args, rc, out, err, wall, hung, maxrss=0):
        self.args, self.rc, self.out, self.err, self.wall, self.hung = args, rc, out, err, wall, hung
        self.maxrss = maxrss  # bytes: the command's peak resident memory

    def lines(self):
        return [line for line in self.err.splitlines() if line.strip()]

    def status(self):
        if self.hung:
            return f"hung (killed after {self.wall:.0f} s)"
        if self.rc < 0:
            return f"killed by {signal.Signals(-self.rc).name}"
        return f"exit {self.rc}"


def _limits(fsize=None, memory=MEMORY_LIMIT):
    """preexec_fn: resource limits of a child (a file-size limit as a full disk: EFBIG, not SIGXFSZ)."""
    def apply():
        if memory:
            resource.setrlimit(resource.RLIMIT_AS, (memory, memory))
        if fsize is not None:
            resource.setrlimit(resource.RLIMIT_FSIZE, (fsize, fsize))
            signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
    return apply


def _read_log(path, limit=8 << 20):
    with open(path, "rb") as f:
        return f.read(limit).decode("utf-8", "replace")


def _count_lines(path):
    n = 0
    with open(path, "rb") as f:
        for chunk in iter(lambda: f.read(1 << 20), b""):
            n += chunk.count(b"\n")
    return n


class Proc:
    """A command running in the background (its own session); stdout and stderr go to files.
    It is reaped with wait4, so that its own peak memory (maxrss) is known."""

    def __init__(self, t, args, cwd, env, fsize, memory):
        t.n_commands += 1
        base = os.path.join(t.logs, f"{t.n_commands:02d}")
        self.out_path, self.err_path = base + ".out", base + ".err"
        self.args = [str(a) for a in args]
        with open(self.out_path, "wb") as out, open(self.err_path, "wb") as err:
            self.p = subprocess.Popen(self.args, cwd=cwd or t.dir, env=env or t.env, stdin=subprocess.DEVNULL,
                                      stdout=out, stderr=err, start_new_session=True,
                                      preexec_fn=_limits(fsize, memory))
        self.start = time.monotonic()
        self.rc, self.maxrss, self.end = None, 0, None
        t.procs.append(self)

    @property
    def pid(self):
        return self.p.pid

    def _reap(self, block=False):
        if self.rc is None:
            pid, status, usage = os.wait4(self.pid, 0 if block else os.WNOHANG)
            if pid:
                self.rc = self.p.returncode = os.waitstatus_to_exitcode(status)
                self.maxrss, self.end = usage.ru_maxrss * 1024, time.monotonic()
        return self.rc

    def running(self):
        return self._reap() is None

    def signal(self, sig, group=False):
        if self.running():
            (os.killpg if group else os.kill)(self.pid, sig)

    def kill(self):
        """SIGKILL to its whole process group (what it started too), and reaps it."""
        try:
            os.killpg(self.pid, signal.SIGKILL)
        except (ProcessLookupError, PermissionError):
            pass
        self._reap(block=True)

    def stderr_so_far(self):
        return _read_log(self.err_path)

    def wait(self, timeout):
        """Waits up to timeout s; a command still running then is killed (group) and hung."""
        end = time.monotonic() + timeout
        while self.running() and time.monotonic() < end:
            time.sleep(0.01)
        hung = self.running()
        if hung:
            self.kill()
        return Result(self.args, self.rc, _read_log(self.out_path), _read_log(self.err_path), self.end - self.start,
                      hung, self.maxrss)


class T:
    """One case's surroundings: the build under test and a fresh directory."""

    def __init__(self, opts, case_dir, fixtures):
        self.lensvp, self.root, self.elf, self.timeout = opts.lensvp, opts.root, opts.elf_copy, opts.timeout
        self.dir = os.path.join(case_dir, "cwd")
        self.logs = os.path.join(case_dir, "logs")
        os.makedirs(self.dir)
        os.makedirs(self.logs)
        self.procs, self.n_commands, self.fixtures = [], 0, fixtures
        env = {k: v for k, v in os.environ.items() if k not in ("LENSVP", "LENSVP_PYTHON")}
        env["PYTHONDONTWRITEBYTECODE"] = "1"  # no __pycache__ in the source tree under test
        self.env = env

    def path(self, *names):
        return os.path.join(self.dir, *names)

    def write(self, name, data):
        path = self.path(name)
        os.makedirs(os.path.dirname(path), exist_ok=True)
        with open(path, "wb" if isinstance(data, (bytes, bytearray)) else "w") as f:
            f.write(data)
        return path

    def read(self, name):
        with open(self.path(name), "rb") as f:
            return f.read()

    def script(self, name):
        return os.path.join(self.root, "scripts", name)

    def spawn(self, args, cwd=None, env=None, fsize=None, memory=MEMORY_LIMIT):
        return Proc(self, args, cwd, env, fsize, memory)

    def run(self, args, timeout=None, cwd=None, env=None, fsize=None, memory=MEMORY_LIMIT, allow_hang=False):
        """Runs args to its end (or its timeout); a hang is a FAIL unless allow_hang."""
        r = self.spawn(args, cwd, env, fsize, memory).wait(timeout or self.timeout)
        if r.hung and not allow_hang:
            raise Fail(f"hung: no end within {r.wall:.0f} s ({short(' '.join(os.path.basename(a) for a in r.args[:4]), 60)})")
        return r

    def lv(self, *args, **kw):
        """lensvp ARGS."""
        return self.run([self.lensvp, *args], **kw)

    def sweep(self, *args, **kw):
        """SRCDIR/scripts/sweep ARGS --lensvp BIN."""
        return self.run([self.script("sweep"), *args, "--lensvp", self.lensvp], **kw)

    def report(self, *args, **kw):
        """SRCDIR/scripts/report ARGS (no --lensvp unless given; LENSVP is never set)."""
        return self.run([self.script("report"), *args], **kw)

    def cleanup(self):
        for p in self.procs:
            if p.running():
                p.kill()


def one_line_error(r, status=2):
    """None when r is a refusal as the issue demands (exit `status`, exactly one non-empty line
    on stderr, no traceback, no assertion, no source path); else why not."""
    if r.hung or r.rc < 0:
        return r.status()
    lines = r.lines()
    if r.rc != status:
        return f"{r.status()}, not {status}" + (f": {short(lines[0] if lines else r.out, 120)}" if lines or r.out else "")
    for bad in ("Traceback", "Assertion failed", "In file:"):
        if bad in r.err:
            return f"'{bad}' on stderr: {short(r.err, 120)}"
    if len(lines) != 1:
        return f"{len(lines)} lines on stderr, not one: {short(' | '.join(lines[:3]), 140)}"
    return None


def expect_refused(r, status=2):
    why = one_line_error(r, status)
    if why:
        raise Fail(why)
    return r


def expect_ok(r, what="the run"):
    check(not r.hung and r.rc == 0, f"{what}: {r.status()}: {short(' | '.join(r.lines()[-3:]), 140)}")
    return r


def load_json(path):
    try:
        with open(path) as f:
            return json.load(f)
    except (OSError, ValueError) as e:
        raise Fail(f"{os.path.basename(path)}: {short(e, 100)}")


def free_port():
    s = socket.socket()
    s.bind(("127.0.0.1", 0))
    port = s.getsockname()[1]
    s.close()
    return port


def wait_for(cond, timeout, step=0.05):
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        if cond():
            return True
        time.sleep(step)
    return cond()


def temporaries(directory):
    return sorted(n for n in os.listdir(directory) if "tmp" in n)


def tree(directory):
    """Every path under directory, relative to it (what a refused command must leave as it was)."""
    out = []
    for at, dirs, files in os.walk(directory):
        out += [os.path.relpath(os.path.join(at, n), directory) for n in dirs + files]
    return sorted(out)


# --- ELF32 little-endian: reading and patching the firmware image ---------------------------------

PT_LOAD, SHT_SYMTAB = 1, 2
# Elf32_Ehdr field offsets; Elf32_Phdr, Elf32_Shdr, Elf32_Sym fields as struct formats.
E_ENTRY, E_PHOFF, E_SHOFF, E_PHENTSIZE, E_PHNUM, E_SHENTSIZE, E_SHNUM = 24, 28, 32, 42, 44, 46, 48
PHDR = struct.Struct("<8I")                  # type offset vaddr paddr filesz memsz flags align
P_OFFSET, P_VADDR, P_PADDR, P_FILESZ, P_MEMSZ = 4, 8, 12, 16, 20
SHDR = struct.Struct("<10I")                 # name type flags addr offset size link info addralign entsize
SH_OFFSET, SH_SIZE, SH_LINK = 16, 20, 24
SYM = struct.Struct("<IIIBBH")               # name value size info other shndx
ST_NAME, ST_VALUE, ST_SIZE = 0, 4, 8


class Elf:
    """An ELF32 little-endian image as bytes, with the lookups the crafted images need."""

    def __init__(self, data):
        self.b = bytearray(data)
        if self.b[:4] != b"\x7fELF" or self.b[4] != 1 or self.b[5] != 1:
            raise ValueError("not an ELF32 little-endian file")

    def u16(self, off):
        return struct.unpack_from("<H", self.b, off)[0]

    def u32(self, off):
        return struct.unpack_from("<I", self.b, off)[0]

    def put16(self, off, v):
        struct.pack_into("<H", self.b, off, v)

    def put32(self, off, v):
        struct.pack_into("<I", self.b, off, v & 0xFFFFFFFF)

    @property
    def entry(self):
        return self.u32(E_ENTRY)

    def phdr(self, i):
        """File offset of program header i."""
        return self.u32(E_PHOFF) + i * self.u16(E_PHENTSIZE)

    def shdr(self, i):
        """File offset of section header i."""
        return self.u32(E_SHOFF) + i * self.u16(E_SHENTSIZE)

    def segments(self):
        """(index, type, offset, vaddr, filesz, memsz) of every program header."""
        out = []
        for i in range(self.u16(E_PHNUM)):
            typ, off, vaddr, _, filesz, memsz, _, _ = PHDR.unpack_from(self.b, self.phdr(i))
            out.append((i, typ, off, vaddr, filesz, memsz))
        return out

    def load_segment_of(self, vaddr):
        """Index of the PT_LOAD segment whose file bytes hold vaddr."""
        for i, typ, off, va, filesz, _ in self.segments():
            if typ == PT_LOAD and va <= vaddr < va + filesz:
                return i
        raise ValueError(f"0x{vaddr:x} is in no PT_LOAD segment's file bytes")

    def file_offset(self, vaddr):
        i = self.load_segment_of(vaddr)
        _, _, off, va, _, _ = self.segments()[i]
        return off + vaddr - va

    def symtab(self):
        """Section index of the (first) symbol table."""
        for i in range(self.u16(E_SHNUM)):
            if SHDR.unpack_from(self.b, self.shdr(i))[1] == SHT_SYMTAB:
                return i
        raise ValueError("no symbol table")

    def symbol(self, name):
        """(file offset of its Elf32_Sym, value, size) of the symbol `name` (.symtab/.strtab)."""
        sh = SHDR.unpack_from(self.b, self.shdr(self.symtab()))
        strtab = SHDR.unpack_from(self.b, self.shdr(sh[6]))[4]
        for off in range(sh[4], sh[4] + sh[5], SYM.size):
            st_name, value, size, _, _, _ = SYM.unpack_from(self.b, off)
            end = self.b.index(0, strtab + st_name)
            if self.b[strtab + st_name:end].decode("ascii", "replace") == name:
                return off, value, size
        raise ValueError(f"no symbol {name}")

    def set_symbol(self, name, value=None, size=None):
        off, _, _ = self.symbol(name)
        if value is not None:
            self.put32(off + ST_VALUE, value)
        if size is not None:
            self.put32(off + ST_SIZE, size)

    def put_words(self, vaddr, words):
        """Instruction words (32-bit, little-endian) at vaddr, inside the segment's file bytes."""
        off = self.file_offset(vaddr)
        for n, w in enumerate(words):
            self.put32(off + 4 * n, w)

    def append_symtab_copies(self, n):
        """A new section header table at the end of the file: the old one and n copies of the
        symbol table's header (e_shnum += n; it must stay below SHN_LORESERVE, 0xff00)."""
        count, size = self.u16(E_SHNUM), self.u16(E_SHENTSIZE)
        if count + n >= 0xFF00:
            raise ValueError("too many sections")
        table = self.b[self.u32(E_SHOFF):self.u32(E_SHOFF) + count * size]
        sym = self.b[self.shdr(self.symtab()):self.shdr(self.symtab()) + size]
        while len(self.b) % 4:
            self.b.append(0)
        at = len(self.b)
        self.b += table + sym * n
        self.put32(E_SHOFF, at)
        self.put16(E_SHNUM, count + n)

    def save(self, path):
        with open(path, "wb") as f:
            f.write(self.b)
        return path


# RV32I instruction words (the never-booting images are written over the entry point).
T0, T1 = 5, 6
WFI, MRET, ILLEGAL = 0x10500073, 0x30200073, 0x00000000
CSR_MTVEC = 0x305


def _i(imm, rs1, f3, rd, op):
    return ((imm & 0xFFF) << 20) | (rs1 << 15) | (f3 << 12) | (rd << 7) | op


def addi(rd, rs1, imm):
    return _i(imm, rs1, 0, rd, 0x13)


def jalr(rd, rs1, imm):
    return _i(imm, rs1, 0, rd, 0x67)


def lui(rd, imm20):
    return ((imm20 & 0xFFFFF) << 12) | (rd << 7) | 0x37


def auipc(rd, imm20):
    return ((imm20 & 0xFFFFF) << 12) | (rd << 7) | 0x17


def csrw(csr, rs1):
    return _i(csr, rs1, 1, 0, 0x73)


def sw(rs2, rs1, imm):
    return (((imm >> 5) & 0x7F) << 25) | (rs2 << 20) | (rs1 << 15) | (2 << 12) | ((imm & 0x1F) << 7) | 0x23


def jal(rd, off):
    o = off & 0x1FFFFF
    return ((((o >> 20) & 1) << 31) | (((o >> 1) & 0x3FF) << 21) | (((o >> 11) & 1) << 20) |
            (((o >> 12) & 0xFF) << 12) | (rd << 7) | 0x6F)


def bltu(rs1, rs2, off):
    o = off & 0x1FFF
    return ((((o >> 12) & 1) << 31) | (((o >> 5) & 0x3F) << 25) | (rs2 << 20) | (rs1 << 15) | (6 << 12) |
            (((o >> 1) & 0xF) << 8) | (((o >> 11) & 1) << 7) | 0x63)


def crafted(t, name, edit):
    """A copy of the firmware image changed by edit(elf), written as NAME in the case directory."""
    with open(t.elf, "rb") as f:
        e = Elf(f.read())
    edit(e)
    return e.save(t.path(name))


def run_crafted(t, edit, *extra):
    """run --firmware X.elf with a lens option (the boot block gets the run's configuration)."""
    return t.lv("run", "--firmware", crafted(t, "x.elf", edit), "--k", "0.25", "--frames", "1", "--quiet", *extra)


# --- files the cases need -------------------------------------------------------------------------

def png_chunk(kind, data):
    return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF)


def png(width, height, rows=None):
    """An 8-bit RGB PNG; rows: bytes of width*3 each (default a gradient), or only the header."""
    head = b"\x89PNG\r\n\x1a\n" + png_chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, 8, 2, 0, 0, 0))
    if rows is None:
        rows = [bytes((x * 4 + y) & 0xFF for x in range(width) for _ in range(3)) for y in range(height)]
    raw = b"".join(b"\0" + r for r in rows)
    return head + png_chunk(b"IDAT", zlib.compress(raw)) + png_chunk(b"IEND", b"")


def huge_png():
    """A 65535x65535 PNG header (valid signature, IHDR with its CRC) and a little data."""
    return (b"\x89PNG\r\n\x1a\n" + png_chunk(b"IHDR", struct.pack(">IIBBBBB", 65535, 65535, 8, 2, 0, 0, 0)) +
            png_chunk(b"IDAT", zlib.compress(b"\0" * 100)) + png_chunk(b"IEND", b""))


def huge_bmp():
    """A BMP header claiming 100000x100000 24-bit pixels, no pixel data."""
    return (b"BM" + struct.pack("<IHHI", 54, 0, 0, 54) +
            struct.pack("<IiiHHIIiiII", 40, 100000, 100000, 1, 24, 0, 0, 0, 0, 0, 0))


def raw_avi(width=64, height=48, frames=12):
    """An AVI of uncompressed I420 video (fccHandler and biCompression 'I420') whose frame
    payloads are all zeros: hdrl (avih, strl: strh 'vids', strf BITMAPINFOHEADER), movi, idx1."""
    frame_bytes = width * height * 3 // 2

    def chunk(fcc, data):
        return fcc + struct.pack("<I", len(data)) + data + (b"\0" if len(data) % 2 else b"")

    def lst(kind, data):
        return b"LIST" + struct.pack("<I", len(data) + 4) + kind + data

    avih = struct.pack("<10I4I", 40000, frame_bytes * 25, 0, 0x10, frames, 0, 1, frame_bytes, width, height, 0, 0, 0, 0)
    strh = (b"vids" + b"I420" + struct.pack("<IHHIIIIIIiI", 0, 0, 0, 0, 1, 25, 0, frames, frame_bytes, -1, 0) +
            struct.pack("<4h", 0, 0, width, height))
    strf = struct.pack("<IiiHH4sIiiII", 40, width, height, 1, 12, b"I420", frame_bytes, 0, 0, 0, 0)
    hdrl = lst(b"hdrl", chunk(b"avih", avih) + lst(b"strl", chunk(b"strh", strh) + chunk(b"strf", strf)))
    payload = b"\0" * frame_bytes
    movi_data, index, at = b"", b"", 4  # idx1 offsets: from the 'movi' fourcc
    for _ in range(frames):
        index += b"00db" + struct.pack("<III", 0x10, at, frame_bytes)
        c = chunk(b"00db", payload)
        movi_data += c
        at += len(c)
    body = b"AVI " + hdrl + lst(b"movi", movi_data) + chunk(b"idx1", index)
    return b"RIFF" + struct.pack("<I", len(body)) + body


TINY_STUDY = """name: tiny
parts:
  - name: a
    platform: rc100
    options: {frames: 1}
    axes: {interp: [four, cache1]}
  - name: b
    platform: rc100
    options: {frames: 1}
    axes: {k: [0.1, 0.2]}
"""


class Fixtures:
    """What several cases start from, made once a run with the build under test."""

    def __init__(self, opts, base):
        self.opts, self.base, self._results = opts, base, None

    def results(self, t):
        """A real sweep's results directory (4 one-frame points, two parts), copied into the case."""
        if self._results is None:
            ft = T(self.opts, os.path.join(self.base, "sweep"), self)
            study = ft.write("tiny.yaml", TINY_STUDY)
            r = ft.sweep(study, "--out", ft.path("results"), "--quiet", "-j", "2", timeout=120, allow_hang=True)
            ok = not r.hung and r.rc == 0 and os.path.exists(ft.path("results", "results.csv"))
            self._results = ft.path("results") if ok else f"the fixture sweep failed: {r.status()}: {short(r.err, 120)}"
        if not os.path.isdir(self._results):
            raise Fail(self._results)
        dest = t.path("results")
        shutil.copytree(self._results, dest, symlinks=True)
        return dest


# ==================================================================================================
# High
# ==================================================================================================

# A crafted ELF: every field it gives is checked before use.

@case("high", "elf_boot_block_past_ram_end")
def _(t):
    """ELF: lensvp_boot_block at 0x1ff0 runs past the end of the 8 KiB code RAM (heap corruption) -> one line, exit 2"""
    expect_refused(run_crafted(t, lambda e: e.set_symbol("lensvp_boot_block", value=0x1FF0)))


@case("high", "elf_boot_block_outside_ram")
def _(t):
    """ELF: lensvp_boot_block at 0x100000, outside the code RAM -> one line, exit 2"""
    expect_refused(run_crafted(t, lambda e: e.set_symbol("lensvp_boot_block", value=0x100000)))


@case("high", "elf_boot_block_wraps")
def _(t):
    """ELF: lensvp_boot_block at 0xfffffff0 (address + size wraps, SIGSEGV) -> one line, exit 2"""
    expect_refused(run_crafted(t, lambda e: e.set_symbol("lensvp_boot_block", value=0xFFFFFFF0)))


@case("high", "elf_entry_outside_ram")
def _(t):
    """ELF: entry point 0x4000, outside the RAM -> one line, exit 2"""
    expect_refused(run_crafted(t, lambda e: e.put32(E_ENTRY, 0x4000)))


@case("high", "elf_segment_past_ram")
def _(t):
    """ELF: the code segment moved to 0x1c00 (runs past the RAM) -> one line, exit 2"""
    def edit(e):
        i = e.load_segment_of(e.entry)
        e.put32(e.phdr(i) + P_VADDR, 0x1C00)
        e.put32(e.phdr(i) + P_PADDR, 0x1C00)
    expect_refused(run_crafted(t, edit))


@case("high", "elf_section_count_past_file")
def _(t):
    """ELF: e_shnum 0xfeff, the section headers past the end of the file -> one line, exit 2"""
    expect_refused(run_crafted(t, lambda e: e.put16(E_SHNUM, 0xFEFF)))


@case("high", "elf_symbol_name_past_strtab")
def _(t):
    """ELF: lensvp_boot_block's st_name far past the string table -> one line, exit 2"""
    expect_refused(run_crafted(t, lambda e: e.put32(e.symbol("lensvp_boot_block")[0] + ST_NAME, 0x7FFFFFFF)))


# scripts/report must never run a program named by data.

@case("high", "report_runs_binary_named_in_study_json")
def _(t):
    """scripts/report DIR without --lensvp/LENSVP runs the "lensvp" of DIR/study.json -> never"""
    results = t.fixtures.results(t)
    marker = t.path("ran")
    planted = t.write("planted.sh", f"#!/bin/sh\ntouch '{marker}'\n")
    os.chmod(planted, 0o755)
    st = load_json(os.path.join(results, "study.json"))
    st["lensvp"] = planted
    with open(os.path.join(results, "study.json"), "w") as f:
        json.dump(st, f)
    t.report(results, timeout=60)
    check(not os.path.exists(marker), "report ran the program study.json names")


# The run's views: never written straight to the final path.

def view_to_dev_full(t, option):
    r = t.lv("run", "--frames", "2", "--quiet", option, "/dev/full")
    check(not r.hung and r.rc > 0, f"{option} /dev/full: {r.status()}")


@case("high", "series_dev_full")
def _(t):
    """--series /dev/full exited 0 -> a non-zero exit"""
    view_to_dev_full(t, "--series")


@case("high", "frame_series_dev_full")
def _(t):
    """--frame-series /dev/full -> a non-zero exit"""
    view_to_dev_full(t, "--frame-series")


@case("high", "timeline_dev_full")
def _(t):
    """--timeline /dev/full -> a non-zero exit"""
    view_to_dev_full(t, "--timeline")


def view_under_size_limit(t, option, name, limit):
    """run --force OPTION NAME over an old NAME under RLIMIT_FSIZE: non-zero exit, NAME kept whole."""
    old = f"old {name}\n"
    t.write(name, old)
    r = t.lv("run", "--frames", "3", "--quiet", "--force", option, name, fsize=limit)
    check(not r.hung and r.rc > 0, f"{r.status()} under a {limit}-byte file-size limit")
    kept = t.read(name).decode("utf-8", "replace") if os.path.exists(t.path(name)) else None
    check(kept in (None, old), f"{name} cut: {len(kept or '')} bytes at the final path")
    check(not temporaries(t.dir), f"temporaries left: {temporaries(t.dir)}")


@case("high", "series_file_size_limit")
def _(t):
    """--series under a file-size limit was cut and the run exited 0 -> non-zero, no cut file"""
    view_under_size_limit(t, "--series", "s.csv", 16 << 10)


@case("high", "frame_series_file_size_limit")
def _(t):
    """--frame-series under a file-size limit was cut and the run exited 0 -> non-zero, no cut file"""
    view_under_size_limit(t, "--frame-series", "f.csv", 128)


@case("high", "timeline_file_size_limit")
def _(t):
    """--timeline under a file-size limit was cut and the run exited 0 -> non-zero, no cut file"""
    view_under_size_limit(t, "--timeline", "t.json", 16 << 10)


@case("high", "vcd_file_size_limit")
def _(t):
    """--vcd under a file-size limit was cut and the run exited 0 -> non-zero, no cut file"""
    view_under_size_limit(t, "--vcd", "v.vcd", 16 << 10)


def view_killed(t, name, *options):
    """SIGKILL mid-run: NAME absent or its old content intact."""
    old = f"old {name}\n"
    t.write(name, old)
    p = t.spawn([t.lensvp, "run", "--frames", "100000", "--quiet", "--force", *options])
    time.sleep(1.5)
    check(p.running(), f"the run ended before the kill: {p.wait(1).status()}: {short(p.stderr_so_far(), 100)}")
    p.kill()
    kept = t.read(name).decode("utf-8", "replace") if os.path.exists(t.path(name)) else None
    check(kept in (None, old), f"after SIGKILL {name} holds {len(kept or '')} bytes of a cut run (was {len(old)})")


@case("high", "series_sigkill")
def _(t):
    """SIGKILL mid-run left a partial CSV (--force truncated the old file at the start) -> old content or none"""
    view_killed(t, "s.csv", "--series", "s.csv")


@case("high", "timeline_sigkill")
def _(t):
    """SIGKILL mid-run left a non-JSON timeline -> old content or none"""
    view_killed(t, "t.json", "--timeline", "t.json", "--trace-window", "f0:99999")


def view_through_symlink(t, option, link):
    t.write("victim.txt", "victim\n")
    os.symlink("victim.txt", t.path(link))
    r = t.lv("run", "--frames", "2", "--quiet", "--force", option, link)
    check(t.read("victim.txt") == b"victim\n", f"the link's target was written ({r.status()})")
    check(not os.path.islink(t.path(link)), f"the link was not replaced ({r.status()})")


@case("high", "series_force_symlink")
def _(t):
    """--force --series LINK wrote through the symlink -> the link replaced, its target unchanged"""
    view_through_symlink(t, "--series", "link.csv")


@case("high", "vcd_force_symlink")
def _(t):
    """--force --vcd LINK wrote through the symlink -> the link replaced, its target unchanged"""
    view_through_symlink(t, "--vcd", "link.vcd")


# ==================================================================================================
# Medium
# ==================================================================================================

# Sweep size: counted before anything is written.

def study_refused(t, text, *extra, out="o"):
    """sweep STUDY --out o --dry-run: one line, exit 2, nothing under --out."""
    study = t.write("s.yaml", text)
    expect_refused(t.sweep(study, "--out", t.path(out), "--dry-run", *extra))
    check(not os.path.exists(t.path(out)), f"the refused study wrote {t.path(out)}")


@case("medium", "sweep_count_200000_dry_run")
def _(t):
    """count: 200000 wrote 200,000 point dirs even with --dry-run -> refused, nothing written"""
    study_refused(t, "platform: rc100\naxes:\n  frames: {from: 1, to: 200000, count: 200000}\n")


@case("medium", "sweep_list_of_a_million")
def _(t):
    """an axis list of 10^6 values -> refused, nothing written"""
    study_refused(t, "platform: rc100\naxes:\n  frames: [" + ",".join(map(str, range(1, 1000001))) + "]\n")


@case("medium", "sweep_1e5_by_1e5")
def _(t):
    """10^5 x 10^5 points -> refused, nothing written"""
    study_refused(t, "platform: rc100\naxes:\n  k: {from: 0, to: 0.5, count: 100000}\n"
                  "  clock_mhz: {from: 25, to: 100, count: 100000}\n")


@case("medium", "sweep_count_1e12")
def _(t):
    """count: 1e12 (as an integer: YAML reads 1e12 as a string) gave a MemoryError traceback -> refused in one line"""
    study_refused(t, "platform: rc100\naxes:\n  k: {from: 0, to: 1, count: 1000000000000}\n")


# Non-regular files where a file is read: refused at once.

def fifo_refused(t, *args, runner=None):
    os.mkfifo(t.path("fifo"))
    r = (runner or t.lv)(*args, timeout=QUICK)
    expect_refused(r)


@case("medium", "fifo_config")
def _(t):
    """a FIFO as run --config blocked for ever -> refused quickly, one line, exit 2"""
    fifo_refused(t, "run", "--frames", "1", "--config", "fifo")


@case("medium", "fifo_mesh_run")
def _(t):
    """a FIFO as run --platform hd720 --mesh -> refused quickly"""
    fifo_refused(t, "run", "--platform", "hd720", "--frames", "1", "--mesh", "fifo")


@case("medium", "fifo_mesh_command")
def _(t):
    """a FIFO as mesh --mesh -> refused quickly"""
    fifo_refused(t, "mesh", "--mesh", "fifo", "--out", "m.txt")


@case("medium", "fifo_keys")
def _(t):
    """a FIFO as --keys -> refused quickly"""
    fifo_refused(t, "run", "--frames", "1", "--firmware", "host", "--keys", "fifo")


@case("medium", "fifo_calibrate_opencv")
def _(t):
    """a FIFO as calibrate --opencv -> refused quickly"""
    fifo_refused(t, "calibrate", "--opencv", "fifo")


@case("medium", "fifo_firmware")
def _(t):
    """a FIFO as --firmware -> refused quickly"""
    fifo_refused(t, "run", "--frames", "1", "--firmware", "fifo")


@case("medium", "fifo_study_file")
def _(t):
    """a FIFO as the study file of sweep -> refused quickly"""
    fifo_refused(t, t.path("fifo"), "--out", t.path("o"), runner=t.sweep)


def bounded_read_refused(t, device):
    """--firmware DEVICE: refused in one line, having read a bounded amount (not until bad_alloc
    under the harness's memory limit: its peak memory says which)."""
    r = expect_refused(t.lv("run", "--frames", "1", "--firmware", device, timeout=QUICK * 2))
    check(r.maxrss < 512 << 20, f"refused only after growing to {r.maxrss >> 20} MB: {short(r.err, 80)}")


@case("medium", "firmware_dev_zero")
def _(t):
    """--firmware /dev/zero read until bad_alloc -> refused (bounded read), one line, exit 2"""
    bounded_read_refused(t, "/dev/zero")


@case("medium", "firmware_dev_urandom")
def _(t):
    """--firmware /dev/urandom read until bad_alloc -> refused (bounded read), one line, exit 2"""
    bounded_read_refused(t, "/dev/urandom")


@case("medium", "elf_30000_symbol_tables")
def _(t):
    """an ELF with 30,000 symbol-table sections took 29.5 s before it ran -> done (refused or run) within 5 s"""
    def edit(e):  # 30,000 more .symtab headers, each over the whole file (what made the old reader slow)
        e.append_symtab_copies(30000)
        for i in range(e.u16(E_SHNUM) - 30000, e.u16(E_SHNUM)):
            e.put32(e.shdr(i) + SH_OFFSET, 0)
            e.put32(e.shdr(i) + SH_SIZE, len(e.b) // SYM.size * SYM.size)
    image = crafted(t, "many.elf", edit)
    r = t.lv("run", "--firmware", image, "--frames", "1", "--quiet", timeout=QUICK * 2)
    check(r.wall < QUICK, f"took {r.wall:.1f} s")
    check(r.rc == 0 or not one_line_error(r), f"{r.status()}: {one_line_error(r)}")


# Firmware that never boots says so.

def fw_image(t, name, words, at=None):
    return crafted(t, name, lambda e: e.put_words(e.entry if at is None else e.symbol(at)[1], words))


NOT_BOOTED = re.compile(r"\b(not|never|n't) boot", re.I)


def says_not_booted(t, image, quiet=True):
    """The output says the firmware did not boot (with --quiet too) and the stats say booted false."""
    stats = "quiet.json" if quiet else "summary.json"
    r = t.lv("run", "--firmware", image, "--frames", "2", "--stats", stats, *(["--quiet"] if quiet else []))
    check(not r.hung and r.rc >= 0, r.status())
    check(NOT_BOOTED.search(r.out + r.err), f"{r.status()}, nothing says it did not boot"
          + (" (--quiet)" if quiet else f": {short(r.out, 100)}"))
    fw = load_json(t.path(stats)).get("firmware", {})
    check("booted" in fw and fw["booted"] is False, f"stats firmware.booted is {fw.get('booted', 'absent')}")
    return r


@case("medium", "fw_loop_without_wfi")
def _(t):
    """firmware in a loop without wfi: exit 0 and "booted" although FW_STATUS.BOOTED is 0 -> says it did not boot"""
    image = fw_image(t, "loop.elf", [jal(0, 0)])
    says_not_booted(t, image, quiet=True)
    r = says_not_booted(t, image, quiet=False)
    check(not re.search(r"firmware: booted", r.out), f"the summary says booted: {short(r.out, 100)}")


@case("medium", "fw_wfi_without_interrupt")
def _(t):
    """firmware in wfi with no interrupt enabled -> says it did not boot (--quiet too), booted false"""
    says_not_booted(t, fw_image(t, "wfi.elf", [WFI, jal(0, -4)]))


@case("medium", "fw_jump_to_zero")
def _(t):
    """firmware whose lensvp_start jumps to 0 (reboots for ever) -> says it did not boot, booted false"""
    says_not_booted(t, fw_image(t, "jump0.elf", [jalr(0, 0, 0)], at="lensvp_start"))


@case("medium", "fw_illegal_instruction")
def _(t):
    """firmware starting with an illegal instruction -> says it did not boot, booted false"""
    says_not_booted(t, fw_image(t, "illegal.elf", [ILLEGAL]))


@case("medium", "fw_overwrites_ram")
def _(t):
    """firmware that zeroes all its writable RAM (data, boot block, stack), then sleeps -> says it did not boot"""
    words = [lui(T0, 1), addi(T0, T0, -0x800), lui(T1, 2),  # t0 = 0x800, t1 = 0x2000
             sw(0, T0, 0), addi(T0, T0, 4), bltu(T0, T1, -8),
             WFI, jal(0, -4)]
    says_not_booted(t, fw_image(t, "zero.elf", words))


@case("medium", "fw_trap_storm")
def _(t):
    """a trap storm (handler mret's back to an illegal instruction) made 834k warnings -> the 20 asked for and a count"""
    words = [auipc(T0, 0), addi(T0, T0, 16), csrw(CSR_MTVEC, T0), ILLEGAL, MRET]  # mtvec = the mret at +16
    image = fw_image(t, "storm.elf", words)
    p = t.spawn([t.lensvp, "run", "--firmware", image, "--frames", "2", "--max-warnings", "20"])
    r = p.wait(t.timeout)
    n = _count_lines(p.err_path) + _count_lines(p.out_path)
    check(not r.hung, f"hung, {n} lines printed so far")
    check(n < 50, f"{n} lines printed ({r.status()})")
    # The model itself made no more than asked for: nothing (or little) held back by the CLI.
    with open(p.err_path, errors="replace") as f:
        held = re.search(r"(\d+) more warning\(s\) not shown", f.read())
    check(not held or int(held.group(1)) < 50, f"the model made {held.group(1) if held else 0} warnings more than shown")


# Study values and names.

@case("medium", "study_firmware_string_false")
def _(t):
    """study options {firmware: 'false'} silently became the bare flag -> refused"""
    study_refused(t, "platform: rc100\noptions: {frames: 1, firmware: 'false'}\n")


@case("medium", "study_quality_string_no")
def _(t):
    """study options {quality: 'no'} silently became the bare flag -> refused"""
    study_refused(t, "platform: rc100\noptions: {frames: 1, quality: 'no'}\n")


@case("medium", "study_name_dotdot")
def _(t):
    """a study name with '..' (the default --out is out/sweep-NAME) -> refused, nothing written"""
    deep = t.path("a", "b")
    os.makedirs(deep)
    study = t.write("s.yaml", "name: ../../../x\nplatform: rc100\noptions: {frames: 1}\n")
    before = tree(t.dir)
    expect_refused(t.sweep(study, "--dry-run", cwd=deep))
    check(tree(t.dir) == before, f"the refused study wrote {sorted(set(tree(t.dir)) - set(before))[:3]}")


@case("medium", "study_part_name_slash")
def _(t):
    """a part name with '/' -> refused, nothing written"""
    study_refused(t, "parts:\n  - {name: a/b, platform: rc100, options: {frames: 1}}\n")


# The GDB stub waiting for a client obeys SIGINT/SIGTERM.

def gdb_wait_then_signal(t, sig, status):
    port = free_port()
    p = t.spawn([t.lensvp, "run", "--frames", "4", "--firmware", t.elf, "--gdb", str(port), "--stats", "g.json"])
    check(wait_for(lambda: "waiting for gdb" in p.stderr_so_far() or not p.running(), 10),
          "no 'waiting for gdb' line within 10 s")
    check(p.running(), f"the run ended before waiting: {short(p.stderr_so_far(), 120)}")
    p.signal(sig)
    r = p.wait(QUICK)
    check(not r.hung, f"{signal.Signals(sig).name} while waiting for gdb: still running after {QUICK:.0f} s")
    check(r.rc == status, f"{signal.Signals(sig).name}: {r.status()}, not {status}")
    check(load_json(t.path("g.json")).get("interrupted") is True, "the stats are not marked interrupted")


@case("medium", "gdb_wait_sigint")
def _(t):
    """SIGINT while the GDB stub waits for a client was ignored -> exit 130 in < 5 s, stats interrupted"""
    gdb_wait_then_signal(t, signal.SIGINT, 130)


@case("medium", "gdb_wait_sigterm")
def _(t):
    """SIGTERM while the GDB stub waits for a client was ignored -> exit 143 in < 5 s, stats interrupted"""
    gdb_wait_then_signal(t, signal.SIGTERM, 143)


@case("medium", "report_out_fifo_force")
def _(t):
    """lensvp report r --out FIFO --force replaced the FIFO with a regular file -> still a FIFO"""
    results = t.fixtures.results(t)
    fifo = t.path("r.fifo")
    os.mkfifo(fifo)
    fd = os.open(fifo, os.O_RDONLY | os.O_NONBLOCK)  # a reader, so that a writer's open does not block
    got = b""
    try:
        p = t.spawn([t.lensvp, "report", results, "--out", fifo, "--force", "--lensvp", t.lensvp])
        end = time.monotonic() + 60
        while time.monotonic() < end:
            select.select([fd], [], [], 0.1)
            try:
                data = os.read(fd, 1 << 16)  # b"": no writer (yet, or any more)
            except BlockingIOError:
                data = None
            got += data or b""
            if not data and not p.running():
                break
            if data == b"":
                time.sleep(0.02)
        r = p.wait(1)
    finally:
        os.close(fd)
    check(stat.S_ISFIFO(os.lstat(fifo).st_mode), f"--out is no longer a FIFO ({r.status()})")
    check(r.rc == 0 or not one_line_error(r), f"{r.status()}: {one_line_error(r)}")
    check(r.rc != 0 or b"<!DOCTYPE html>" in got, f"exit 0, but {len(got)} bytes and no HTML came through the FIFO")


@case("medium", "diagram_planted_temporary_links")
def _(t):
    """--diagram used fixed temporary names and followed a planted d.dot.tmp -> victim: the victim unchanged"""
    t.write("victim.txt", "victim\n")
    for name in ("d.dot.tmp", "d.svg.tmp", "d.svg.dot.tmp", "d.tmp"):
        os.symlink("victim.txt", t.path(name))
    results = [t.lv("run", "--frames", "1", "--diagram", d) for d in ("d.dot", "d.svg")]
    check(t.read("victim.txt") == b"victim\n",
          f"the victim was overwritten ({', '.join(r.status() for r in results)})")


# ==================================================================================================
# Low
# ==================================================================================================

# The GDB stub's protocol.

def csum(body):
    return b"%02x" % (sum(body) & 0xFF)


class Gdb:
    """A GDB remote-protocol client: $packet#checksum, '+' acks."""

    def __init__(self, proc, port, timeout=10):
        end = time.monotonic() + timeout
        while True:
            try:
                self.s = socket.create_connection(("127.0.0.1", port), timeout=1)
                break
            except OSError:
                check(proc.running(), f"the run ended before gdb could connect: {short(proc.stderr_so_far(), 120)}")
                check(time.monotonic() < end, f"cannot connect to the stub on port {port}")
                time.sleep(0.05)
        self.buf = b""

    def byte(self, timeout=5):
        if not self.buf:
            self.s.settimeout(timeout)
            try:
                self.buf = self.s.recv(1 << 16)
            except socket.timeout:
                raise Fail(f"no answer from the stub within {timeout} s")
            if not self.buf:
                raise Fail("the stub closed the connection")
        c, self.buf = self.buf[:1], self.buf[1:]
        return c

    def packet(self, timeout=5):
        while self.byte(timeout) != b"$":
            pass
        body = b""
        while (c := self.byte(timeout)) != b"#":
            body += c
        self.byte(timeout), self.byte(timeout)
        self.s.sendall(b"+")
        return body

    def send(self, body):
        self.s.sendall(b"$" + body + b"#" + csum(body))

    def command(self, body):
        """Sends a packet; (ack, reply)."""
        self.send(body)
        ack = self.byte()
        return ack, self.packet() if ack == b"+" else None

    def close(self):
        self.s.close()


def gdb_session(t, frames="2", *extra):
    port = free_port()
    p = t.spawn([t.lensvp, "run", "--frames", frames, "--firmware", t.elf, "--gdb", str(port), *extra])
    return p, Gdb(p, port)


@case("low", "gdb_bad_checksum")
def _(t):
    """gdb: packet checksums were never checked ($M..#00 answered OK) -> '-' and memory unchanged"""
    p, g = gdb_session(t)
    addr = b"1ff0"
    _, before = g.command(b"m" + addr + b",4")
    g.s.sendall(b"$M" + addr + b",4:" + (b"%08x" % 0xDEADBEEF) + b"#00")
    ack = g.byte()
    if ack == b"+":
        g.packet()
    _, after = g.command(b"m" + addr + b",4")
    check(ack == b"-", f"a bad checksum was answered {ack!r}")
    check(after == before, f"memory changed by a packet with a bad checksum: {before!r} -> {after!r}")
    _, ok = g.command(b"M" + addr + b",4:01020304")
    _, now = g.command(b"m" + addr + b",4")
    check(ok == b"OK" and now == b"01020304", f"harness: a valid M did not write either ({ok!r}, {now!r})")
    g.close()


@case("low", "gdb_oversize_packet")
def _(t):
    """gdb: no packet-size limit (33 MB without '#') -> an oversize packet refused, the stub still answers"""
    p, g = gdb_session(t)
    body = b"A" * (2 << 20)
    g.s.sendall(b"$" + body + b"#" + csum(body))
    ack = g.byte(10)
    if ack == b"+":
        g.packet(10)
    check(ack == b"-", f"a 2 MB packet was answered {ack!r}, not refused")
    a2, reply = g.command(b"?")
    check(a2 == b"+" and reply, f"the stub does not answer after it: {a2!r} {reply!r}")
    g.close()


@case("low", "gdb_silent_client_at_end")
def _(t):
    """gdb: at the run's end W00 waited for ever for a silent client's ack -> the run ends within ~10 s"""
    p, g = gdb_session(t)
    g.send(b"c")  # continue, then never read or ack anything again
    r = p.wait(12)
    check(not r.hung, "still waiting for the client 12 s after continue")
    g.close()


@case("low", "gdb_kill")
def _(t):
    """gdb: 'k' exited 0 with a stats file not marked interrupted -> exit 130, stats interrupted"""
    p, g = gdb_session(t, "4", "--stats", "k.json")
    g.send(b"k")
    r = p.wait(10)
    g.close()
    check(not r.hung, "gdb's kill did not end the run within 10 s")
    check(r.rc == 130, f"gdb's kill: {r.status()}, not 130")
    check(load_json(t.path("k.json")).get("interrupted") is True, "the stats are not marked interrupted")


# Unspecific messages.

@case("low", "msg_png_65535_squared")
def _(t):
    """correct on a 65535x65535 PNG header printed OpenCV's (-215:Assertion failed) -> one line, exit 2"""
    t.write("huge.png", huge_png())
    expect_refused(t.lv("correct", "huge.png", "o.png", "--k", "0.1", "--force"))


@case("low", "msg_bmp_huge_header")
def _(t):
    """run --input on a 100000x100000 BMP header printed OpenCV's assertion -> one line, exit 2"""
    t.write("huge.bmp", huge_bmp())
    expect_refused(t.lv("run", "--input", "huge.bmp", "--frames", "1", "--quiet"))


@case("low", "msg_value_with_newline")
def _(t):
    """an option value with a newline was echoed over two lines -> one line, exit 2"""
    expect_refused(t.lv("run", "--frames", "1", "--k", "0.1\n2"))


@case("low", "msg_no_build_paths")
def _(t):
    """SystemC warnings carried 'In file:' build paths -> model warnings are one line, no source path"""
    r = expect_ok(t.lv("run", "--frames", "1", "--interp", "four"))
    check("Warning" in r.err, "harness: no model warning printed (four at the pixel clock underruns)")
    check("In file:" not in r.err, f"'In file:' on stderr: {short(r.err[r.err.find('In file:'):], 100)}")


# The study scripts: one line, never a traceback.

@case("low", "sweep_on_a_directory")
def _(t):
    """sweep DIR (a directory for the study file) gave a Python traceback -> one line, exit 2"""
    os.makedirs(t.path("adir"))
    expect_refused(t.sweep(t.path("adir"), "--out", t.path("o")))


@case("low", "sweep_out_in_proc")
def _(t):
    """sweep --out /proc/x gave a Python traceback -> one line, exit 2"""
    study = t.write("s.yaml", "platform: rc100\noptions: {frames: 1}\naxes:\n  k: [0.1]\n")
    expect_refused(t.sweep(study, "--out", "/proc/lensvp-hostile-x", "--quiet"))


@case("low", "sweep_sigint")
def _(t):
    """SIGINT during a sweep gave a Python traceback -> exit 130, no traceback"""
    study = t.write("s.yaml", "platform: rc100\noptions: {frames: 2000}\naxes:\n  k: [0.1, 0.2]\n")
    p = t.spawn([t.script("sweep"), study, "--out", t.path("o"), "--quiet", "--lensvp", t.lensvp])
    time.sleep(3)
    check(p.running(), f"the sweep ended before the signal: {short(p.stderr_so_far(), 120)}")
    p.signal(signal.SIGINT, group=True)  # as Ctrl-C: the whole foreground group
    r = p.wait(15)
    check(not r.hung, "still running 15 s after SIGINT")
    check("Traceback" not in r.err + r.out, f"a traceback: {short(r.err[r.err.find('Traceback'):], 120)}")
    check(r.rc == 130, f"{r.status()}, not 130")


def report_damaged(t, name, damage):
    """report on the fixture's results with file NAME's text replaced by damage(text)."""
    results = t.fixtures.results(t)
    with open(os.path.join(results, name)) as f:
        text = damage(f.read())
    with open(os.path.join(results, name), "w") as f:
        f.write(text)
    expect_refused(t.report(results, "--out", t.path("d.html"), "--force", "--lensvp", t.lensvp, timeout=60))
    check(not os.path.exists(t.path("d.html")), "a report was written from damaged results")


@case("low", "report_empty_results_csv")
def _(t):
    """report on an empty results.csv: traceback (or silently accepted) -> one line, exit 2"""
    report_damaged(t, "results.csv", lambda text: "")


@case("low", "report_truncated_results_csv")
def _(t):
    """report on a results.csv cut inside a row -> one line, exit 2"""
    def cut(text):  # the header, a row, and the first ten cells of the next one
        lines = text.split("\n")
        return "\n".join(lines[:2]) + "\n" + ",".join(lines[2].split(",")[:10])
    report_damaged(t, "results.csv", cut)


@case("low", "report_corrupt_plan_json")
def _(t):
    """report on a damaged plan.json gave a traceback -> one line, exit 2"""
    report_damaged(t, "plan.json", lambda text: "{")


@case("low", "sweep_corrupt_study_json")
def _(t):
    """sweep into a results directory whose study file (study.json) is damaged gave a traceback -> one line, exit 2"""
    results = t.fixtures.results(t)
    with open(os.path.join(results, "study.json"), "w") as f:
        f.write("{")
    study = t.write("tiny.yaml", TINY_STUDY)
    expect_refused(t.sweep(study, "--out", results, "--quiet", "--dry-run"))


@case("low", "report_part_name_tex")
def _(t):
    """a part named '$\\frac{$' was parsed by matplotlib as TeX (traceback) -> report written, no traceback"""
    results = t.fixtures.results(t)
    path = os.path.join(results, "results.csv")
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    col = rows[0].index("part")
    for row in rows[1:]:
        if row[col] == "a":  # the fixture's two parts: a and b (a part's name labels the plots)
            row[col] = "$\\frac{$"
    with open(path, "w", newline="") as f:
        csv.writer(f).writerows(rows)
    r = t.report(results, "--out", t.path("r.html"), "--lensvp", t.lensvp, timeout=60)
    check("Traceback" not in r.err, f"a traceback: {short(r.err.strip()[-120:], 120)}")
    check(r.rc == 0 or not one_line_error(r), f"{r.status()}: {one_line_error(r)}")


@case("low", "report_html_is_a_directory")
def _(t):
    """report.html being a directory gave a traceback and left report.html.tmp -> one line, exit 2, nothing left"""
    results = t.fixtures.results(t)
    os.makedirs(os.path.join(results, "report.html"))
    before = sorted(os.listdir(results))
    expect_refused(t.report(results, "--lensvp", t.lensvp, timeout=60))
    check(sorted(os.listdir(results)) == before, f"left beside it: {sorted(set(os.listdir(results)) - set(before))}")


@case("low", "stats_and_timeline_one_dangling_link")
def _(t):
    """--stats a --timeline l where l -> a and a does not exist yet -> refused"""
    os.symlink("a.json", t.path("l.json"))
    expect_refused(t.lv("run", "--frames", "1", "--quiet", "--stats", "a.json", "--timeline", "l.json"))
    check(not os.path.exists(t.path("a.json")), "a.json written by a refused run")


# Silently accepted.

@case("low", "k_step_without_firmware")
def _(t):
    """--k-step without --firmware was silently accepted -> refused, one line"""
    expect_refused(t.lv("run", "--frames", "1", "--k-step", "0.1"))


@case("low", "cpu_mhz_without_firmware")
def _(t):
    """--cpu-mhz without --firmware was silently accepted -> refused, one line"""
    expect_refused(t.lv("run", "--frames", "1", "--cpu-mhz", "80"))


@case("low", "vcd_names_a_directory")
def _(t):
    """--vcd dir/ was silently accepted -> refused, one line"""
    os.makedirs(t.path("vdir"))
    expect_refused(t.lv("run", "--frames", "1", "--quiet", "--vcd", "vdir/"))
    check(os.listdir(t.path("vdir")) == [], f"written into vdir/: {os.listdir(t.path('vdir'))}")


@case("low", "vcd_device_without_suffix")
def _(t):
    """(found by this replay) --vcd /dev/full made a new file /dev/full.vcd and exited 0 -> refused, nothing made"""
    made = os.path.exists("/dev/full.vcd")
    r = t.lv("run", "--frames", "1", "--quiet", "--vcd", "/dev/full", "--trace-window", "0:1")
    if not made and os.path.exists("/dev/full.vcd"):
        os.remove("/dev/full.vcd")  # (the old build's)
        raise Fail(f"{r.status()}, and /dev/full.vcd was made")
    expect_refused(r)


@case("low", "stats_dash")
def _(t):
    """--stats - was silently accepted (a file named '-') -> refused, or the stats on standard output"""
    r = t.lv("run", "--frames", "1", "--quiet", "--stats", "-")
    if not one_line_error(r):
        return
    check(r.rc == 0, f"{r.status()}: {one_line_error(r)}")
    check(not os.path.exists(t.path("-")), "a file named '-' was written")
    try:
        json.loads(r.out[r.out.index("{"):])
    except ValueError:
        raise Fail("exit 0 but no stats JSON on standard output")


@case("low", "study_duplicate_keys")
def _(t):
    """a study with a key given twice (YAML keeps the last) was silently accepted -> refused"""
    study_refused(t, "platform: rc100\naxes:\n  interp: [four]\naxes:\n  k: [0.1]\n")


@case("low", "study_search_low_nan")
def _(t):
    """a search with low: .nan was silently accepted -> refused"""
    study_refused(t, "platform: rc100\noptions: {frames: 1}\nsearch:\n  clock_mhz: {low: .nan, high: 100}\n")


@case("low", "study_search_high_inf")
def _(t):
    """a search with high: .inf was silently accepted -> refused"""
    study_refused(t, "platform: rc100\noptions: {frames: 1}\nsearch:\n  clock_mhz: {low: 10, high: .inf}\n")


@case("low", "elf_entry_odd")
def _(t):
    """an ELF entry point of 0x1 was silently accepted -> refused, one line"""
    expect_refused(run_crafted(t, lambda e: e.put32(E_ENTRY, 0x1)))


@case("low", "cpu_load_at_most_1")
def _(t):
    """stats firmware.cpu_load above 1.0 (a core that never sleeps) -> at most 1"""
    image = fw_image(t, "loop.elf", [jal(0, 0)])
    r = t.lv("run", "--firmware", image, "--frames", "2", "--quiet", "--stats", "s.json")
    check(not r.hung and r.rc >= 0, r.status())
    load = load_json(t.path("s.json")).get("firmware", {}).get("cpu_load")
    check(isinstance(load, (int, float)) and 0 <= load <= 1.0, f"cpu_load {load}")


@case("low", "avi_blank_raw_video")
def _(t):
    """an AVI of raw I420 video whose frames are all zeros was silently accepted -> a warning says it is blank"""
    t.write("blank.avi", raw_avi())
    r = t.lv("run", "--input", "blank.avi", "--frames", "6", "--stats", "s.json")
    check(not r.hung and r.rc == 0, f"{r.status()}: {short(' | '.join(r.lines()), 120)}")
    if re.search(r"flat|blank|one colou?r|uniform|all (zero|black)|black", r.err, re.I):
        return
    frames = load_json(t.path("s.json")).get("input_frames", 0)
    check(frames > 0, "harness: OpenCV decoded no frame of the AVI (and no warning)")
    raise Fail(f"no warning about the blank video ({frames} input frames decoded)")


@case("low", "keys_unknown_key_40x")
def _(t):
    """a key script line '40 x' (not + or -) was silently accepted -> keys_ignored 1 or a warning names the key"""
    t.write("keys.txt", "40 x\n")
    r = t.lv("run", "--firmware", t.elf, "--frames", "4", "--keys", "keys.txt", "--stats", "s.json")
    check(not r.hung and r.rc >= 0, r.status())
    if os.path.exists(t.path("s.json")):
        if load_json(t.path("s.json")).get("firmware", {}).get("keys_ignored") == 1:
            return
    check(re.search(r"warning.*key|key.*'x'", r.err, re.I),
          f"{r.status()}, no keys_ignored 1 and no warning about the key: {short(' | '.join(r.lines()), 100)}")


@case("low", "study_relative_input")
def _(t):
    """a study's relative input: was resolved against --out, not the study file's directory -> found"""
    t.write("beside/pic.png", png(64, 48))
    study = t.write("beside/s.yaml", "name: rel\nplatform: rc100\noptions: {frames: 1, input: pic.png}\n")
    r = t.sweep(study, "--out", t.path("o"), "--quiet", timeout=120)
    check(r.rc == 0, f"{r.status()}: {short(r.out + r.err, 140)}")


@case("low", "trace_window_bounded")
def _(t):
    """a --trace-window over a long run grew the timeline without bound -> --trace-max-mb 1 keeps it <= ~1.1 MB"""
    r = t.lv("run", "--frames", "12", "--quiet", "--timeline", "big.json", "--trace-window", "f0:11",
             "--trace-max-mb", "1", "--stats", "s.json", "--max-warnings", "5", timeout=60)
    expect_ok(r, "--trace-max-mb 1")
    size = os.path.getsize(t.path("big.json"))
    check(size <= 1.1e6, f"the timeline is {size} bytes")
    load_json(t.path("big.json"))
    truncated = load_json(t.path("s.json")).get("traces", {}).get("timeline", {}).get("truncated")
    check(truncated is True or re.search(r"left out|truncat", r.err, re.I), "nothing says the timeline was truncated")


# --- the driver -----------------------------------------------------------------------------------

def run_case(c, opts, fixtures, n):
    case_dir = os.path.join(opts.work, f"{n:02d}-{c.group}-{c.id}")
    t = T(opts, case_dir, fixtures)
    try:
        c.fn(t)
        holds, detail = True, ""
    except Fail as e:
        holds, detail = False, str(e)
    except Exception as e:  # a bug of the harness, not of the build: say so
        holds, detail = False, f"harness error: {type(e).__name__}: {short(e, 120)} " \
                               f"({short(traceback.format_exc().strip().splitlines()[-3], 80)})"
    finally:
        t.cleanup()
    return holds, detail


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.strip().splitlines()[0])
    ap.add_argument("--lensvp", required=True, help="the lensvp binary under test")
    ap.add_argument("--root", required=True, help="the source tree whose scripts/ go with that binary")
    ap.add_argument("--elf", required=True, help="the real rv32 firmware image (build/sw/lensvp_fw_rv32.elf)")
    ap.add_argument("--work", help="directory for the cases (default: a new temporary one, removed at the end)")
    ap.add_argument("--only", help="run the cases whose group/id contains SUBSTR")
    ap.add_argument("--json", help="write the results as JSON to FILE")
    ap.add_argument("--timeout", type=float, default=DEFAULT_TIMEOUT,
                    help=f"seconds a command may run before it counts as hung (default {DEFAULT_TIMEOUT:.0f})")
    opts = ap.parse_args(argv)
    opts.lensvp, opts.root, opts.elf = (os.path.abspath(p) for p in (opts.lensvp, opts.root, opts.elf))
    for what, path, test in (("--lensvp", opts.lensvp, os.X_OK), ("--elf", opts.elf, os.R_OK)):
        if not os.access(path, test):
            ap.error(f"{what} '{path}' is not there")
    if not os.path.isdir(os.path.join(opts.root, "scripts")):
        ap.error(f"--root '{opts.root}' has no scripts/")
    chosen = [c for c in CASES if not opts.only or opts.only in c.name]
    if not chosen:
        ap.error(f"no case matches --only '{opts.only}'")
    with open(opts.elf, "rb") as f:
        image = f.read()  # read once: a build may be remaking the file meanwhile
    try:
        Elf(image).symbol("lensvp_boot_block")
    except (ValueError, struct.error) as e:
        ap.error(f"--elf '{opts.elf}': {e}")
    own_work = not opts.work
    opts.work = os.path.abspath(opts.work or tempfile.mkdtemp(prefix="hostile_cases."))
    os.makedirs(opts.work, exist_ok=True)
    opts.elf_copy = os.path.join(opts.work, "firmware.elf")  # the image every case starts from
    with open(opts.elf_copy, "wb") as f:
        f.write(image)
    fixtures = Fixtures(opts, os.path.join(opts.work, "fixtures"))

    results = []
    width = max((len(c.name) for c in chosen), default=10)
    started = time.monotonic()
    try:
        for n, c in enumerate(chosen, start=1):
            holds, detail = run_case(c, opts, fixtures, n)
            results.append({"group": c.group, "id": c.id, "holds": holds, "detail": detail})
            line = f"{'PASS' if holds else 'FAIL'}  {c.name:<{width}}  {c.description}"
            print(line + (f"  [{detail}]" if detail else ""), flush=True)
    finally:
        if own_work:
            shutil.rmtree(opts.work, ignore_errors=True)
    print()
    for g in GROUPS:
        rows = [r for r in results if r["group"] == g]
        if rows:
            print(f"{g}: {sum(r['holds'] for r in rows)} of {len(rows)} hold")
    print(f"total: {sum(r['holds'] for r in results)} of {len(results)} hold "
          f"({opts.lensvp}, {time.monotonic() - started:.0f} s)")
    if opts.json:
        with open(opts.json, "w") as f:
            json.dump(results, f, indent=1)
            f.write("\n")
    return 0 if all(r["holds"] for r in results) else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
