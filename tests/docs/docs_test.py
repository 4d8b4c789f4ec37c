#!/usr/bin/env python3
"""The reference documents hold to the program and the header they describe.

  docs_test.py cli_reference LENSVP CLI_README
      every option `lensvp CMD --help` prints is in CMD's sections of the reference, and every
      option the reference's tables list for CMD is one `lensvp CMD --help` prints;
  docs_test.py register_map HEADER README...
      each README's register table (offset, name, access, named bits) is sw/include/lensvp_regs.h;
  docs_test.py param_table LENSVP BOARD README [--write]
      the README's parameter table (between the <!-- params BOARD --> markers) is, row for row,
      what `lensvp params --platform BOARD --json` declares (--write: rewrites it so);
  docs_test.py sample_summary LENSVP README
      every sample summary the README shows ("The summary of a default run (`build/lensvp run
      ...`)" and the indented lines after it) is what that command prints today, figure for
      figure, but for the first line's wall-clock speed (the simulator's, not the board's).
Exits 1 naming every difference.
"""
import json
import os
import re
import shlex
import subprocess
import sys

COMMANDS = ["lut", "correct", "run", "params", "calibrate", "mesh", "energy", "memory", "sweep", "report"]
OPTION = re.compile(r"(?<![\w-])(--[a-z][a-z0-9-]*)")


def help_options(lensvp, cmd, extra=()):
    args = [lensvp] + ([cmd] if cmd else []) + list(extra) + ["--help"]
    out = subprocess.run(args, capture_output=True, text=True, check=True).stdout
    # CLI11 ("  --k FLOAT  ...") and argparse ("  -j JOBS, --jobs JOBS  ..."): option lines only.
    opts = set()
    for line in out.splitlines():
        m = re.match(r"\s+((?:-\w[ ,][^-]*)?--[a-z].*)", line)
        if m:
            head = re.split(r"\s{2,}", m.group(1).strip())[0]
            opts.update(OPTION.findall(head))
    return opts - {"--help"}


def sections(text, cmd):
    """The reference's sections about `lensvp CMD` (headings '## `lensvp CMD ...')."""
    parts = re.split(r"(?m)^## ", text)
    if cmd is None:
        return "".join(p for p in parts if p.startswith("`lensvp --"))
    return "".join(p for p in parts if re.match(r"`lensvp %s\b" % cmd, p) or re.search(r"and `lensvp %s\b" % cmd, p.split("\n")[0]))


def table_options(section):
    """Options named in the first column of the section's tables."""
    opts = set()
    for line in section.splitlines():
        if line.startswith("| `--"):
            opts.update(OPTION.findall(line.split(" | ")[0]))
    return opts


def cli_reference(lensvp, readme):
    text = open(readme, encoding="utf-8").read()
    errors = []
    for cmd in [None] + COMMANDS:
        name = cmd or "(top level)"
        sec = sections(text, cmd)
        if not sec:
            errors.append(f"{readme}: no section for lensvp {name}")
            continue
        have = help_options(lensvp, cmd)
        if cmd == "run":  # every board's own options
            for board in boards(lensvp):
                have |= help_options(lensvp, cmd, ["--platform", board])
        documented = set(OPTION.findall(sec))
        for o in sorted(have - documented):
            errors.append(f"lensvp {name} --help lists {o}, which {readme} does not document there")
        for o in sorted(table_options(sec) - have):
            errors.append(f"{readme} lists {o} for lensvp {name}, which lensvp {name} --help does not accept")
    return errors


def boards(lensvp):
    out = subprocess.run([lensvp, "params", "--all", "--json"], capture_output=True, text=True, check=True).stdout
    return [b["platform"] for b in json.loads(out)["boards"]]


def cell(v):
    if v is None or v == "":
        return '""' if v == "" else ""
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, float) and v.is_integer():
        return str(int(v))
    return str(v).replace("|", "\\|")


def param_rows(lensvp, board):
    out = subprocess.run([lensvp, "params", "--platform", board, "--json"], capture_output=True, text=True,
                         check=True).stdout
    rows = ["| parameter | option | unit | allowed | default | what it is |", "|---|---|---|---|---|---|"]
    for p in json.loads(out)["params"]:
        option = f"`{p['option']}`" if p["option"] else ""
        rows.append(f"| `{p['path']}` | {option} | {p['unit']} | {cell(p['allowed'])} | `{cell(p['default'])}` | "
                    f"{cell(p['description'])} |")
    return rows


def param_table(lensvp, board, readme, write=False):
    text = open(readme, encoding="utf-8").read()
    begin, end = f"<!-- params {board} -->", f"<!-- /params {board} -->"
    if begin not in text or end not in text:
        return [f"{readme}: no parameter table for {board} (between {begin} and {end})"]
    a, b = text.index(begin) + len(begin), text.index(end)
    want = param_rows(lensvp, board)
    if write:
        with open(readme, "w", encoding="utf-8") as f:
            f.write(text[:a] + "\n" + "\n".join(want) + "\n" + text[b:])
        return []
    have = [l for l in text[a:b].strip().splitlines()]
    errors = []
    for i in range(max(len(have), len(want))):
        h = have[i] if i < len(have) else "(no row)"
        w = want[i] if i < len(want) else "(no row)"
        if h != w:
            errors.append(f"{readme}: {board} parameter table row {i + 1}:\n  has    {h}\n  params {w}")
    if errors:
        errors.append(f"(rewrite it: {sys.argv[0]} param_table LENSVP {board} {readme} --write)")
    return errors


def register_map(header, readmes):
    h = open(header, encoding="utf-8").read()
    regs = {}
    for name, off, acc in re.findall(r"#define LENSVP_REG_(\w+)\s+UINT32_C\((0x[0-9A-Fa-f]+)\)\s*/\*\s*(RW1C|RO|RW)\b", h):
        regs[name] = (int(off, 16), acc)
    defines = {n: int(v, 16) for n, v in re.findall(r"#define (LENSVP_\w+)\s+UINT32_C\((0x[0-9A-Fa-f]+)\)", h)}
    # the prefix a register's named bits have in the header
    prefix = {"CTRL": "CTRL", "STATUS": "STATUS", "LUT_CTRL": "LUT_CTRL", "IRQ_STATUS": "IRQ", "IRQ_MASK": "IRQ",
              "KEY": "KEY", "FW_STATUS": "FW_STATUS"}
    errors = []
    for readme in readmes:
        text = open(readme, encoding="utf-8").read()
        rows = re.findall(r"(?m)^\| (0x[0-9A-Fa-f]{2}) \| (\w+) \| ([^|]+) \| ([^|]*) \|", text)
        seen = {}
        for off, name, acc, fields in rows:
            seen[name] = (int(off, 16), acc.split(",")[0].strip())
            if name not in regs:
                errors.append(f"{readme}: register {name} is not in {header}")
                continue
            if seen[name] != regs[name]:
                errors.append(f"{readme}: {name} at {off} {acc.strip()}, the header says {regs[name][0]:#04x} {regs[name][1]}")
            for bit, field in re.findall(r"\[(\d+)\] ([A-Z][A-Z0-9_]+)", fields):
                d = f"LENSVP_{prefix.get(name, name)}_{field}"
                if d in defines and defines[d] != 1 << int(bit):
                    errors.append(f"{readme}: {name}[{bit}] {field}, but {d} is {defines[d]:#x}")
                elif d not in defines and name in prefix:
                    errors.append(f"{readme}: {name}[{bit}] {field} has no {d} in the header")
        for name in sorted(set(regs) - set(seen)):
            errors.append(f"{readme}: register {name} of the header is missing")
    return errors


SAMPLE = re.compile(r"The summary of a default run \(`build/lensvp (run [^`]*)`\)")
WALL = re.compile(r"\([0-9.]+ s wall, [0-9.]+ frames/s, [0-9.]+ Mpix/s\)")


def sample_summary(lensvp, readme):
    """The README's sample summaries against what their commands print now."""
    errors, lines = [], open(readme).read().splitlines()
    samples = [(i, m.group(1)) for i, line in enumerate(lines) for m in [SAMPLE.search(line)] if m]
    if not samples:
        return [f"{readme}: no sample summary ('The summary of a default run (`build/lensvp run ...`)')"]
    for at, command in samples:
        shown = []
        for line in lines[at + 1:]:
            if line.startswith("    "):
                shown.append(line[4:])
            elif shown:
                break
        mask = lambda text: WALL.sub("(WALL)", text.rstrip())
        p = subprocess.run([lensvp, *shlex.split(command)], capture_output=True, text=True, timeout=300,
                           cwd=os.path.dirname(os.path.abspath(readme)))
        printed = [mask(l) for l in p.stdout.splitlines()]
        if p.returncode != 0:
            errors.append(f"{readme}:{at + 1}: `lensvp {command}` exited {p.returncode}: {p.stderr.strip()}")
            continue
        for n, line in enumerate(shown):
            if n >= len(printed) or mask(line) != printed[n]:
                errors.append(f"{readme}:{at + 2 + n}: the sample says\n    {line}\n  `lensvp {command}` prints\n    "
                              + (printed[n] if n < len(printed) else "(nothing)"))
        if len(printed) > len(shown):
            errors.append(f"{readme}:{at + 1}: `lensvp {command}` prints {len(printed) - len(shown)} more line(s): "
                          f"{printed[len(shown):]}")
    return errors


def main():
    mode = sys.argv[1]
    if mode == "cli_reference":
        errors = cli_reference(*sys.argv[2:4])
    elif mode == "param_table":
        errors = param_table(*sys.argv[2:5], write="--write" in sys.argv[5:])
    elif mode == "sample_summary":
        errors = sample_summary(*sys.argv[2:4])
    else:
        errors = register_map(sys.argv[2], sys.argv[3:])
    for e in errors:
        print(e)
    print(f"{mode}: {len(errors)} difference(s)")
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main())
