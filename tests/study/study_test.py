#!/usr/bin/python3
"""Tests of `lensvp sweep` / `lensvp report` (scripts/study/), as a user drives them.

    study_test.py LENSVP WORKDIR TEST     TEST: errors | sweep | search | cluster | papers | report | param_axes | memory
                                               | rc100_on_dram | param_search | notebook

Each TEST is its own ctest entry (tests/CMakeLists.txt).  Small sweeps: a few rc100 frames a point.
"""

import csv
import json
import os
import re
import shutil
import subprocess
import threading
import stat
import sys

SRC = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(SRC, "scripts", "study"))
import study as study_mod  # noqa: E402

LENSVP, WORK = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])


def fail(msg):
    print(f"FAIL: {msg}", file=sys.stderr)
    sys.exit(1)


def check(cond, msg):
    if not cond:
        fail(msg)


def lensvp(*args, expect=0):
    p = subprocess.run([LENSVP, *args], cwd=WORK, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    if expect is not None and p.returncode != expect:
        fail(f"lensvp {' '.join(args)}: exit {p.returncode}, expected {expect}\n{p.stdout}\n{p.stderr}")
    return p


def write(name, text):
    path = os.path.join(WORK, name)
    with open(path, "w") as f:
        f.write(text)
    return path


def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def test_errors():
    cases = [
        ("platform: rc100\naxes:\n  intrep: [four]\n", "unknown run option 'intrep' for platform rc100 (allowed: frames, clock_mhz, input,"),
        ("platform: rc100\naxes:\n  k: {from: 0.3, to: 0.1, step: 0.1}\n", "axes.k: range 'to' (0.1) is below 'from' (0.3)"),
        ("platform: rc100\naxes:\n  k: {from: 0, to: 0.5, step: 0}\n", "axes.k: range 'step' must be a number > 0"),
        ("platform: rc100\naxes:\n  k: {from: 0, to: 0.5}\n", "a range needs exactly one of 'step' or 'count'"),
        ("platform: rc200\n", "platform must be one of rc100, hd720, memory, not 'rc200'"),
        ("platform: memory\naxes:\n  interp: [four]\n", "unknown run option 'interp' for platform memory (allowed: preset, pattern,"),
        ("platform: memory\nsearch: {clock_mhz: {}}\n", "a memory study has no search"),
        ("platform: rc100\naxes:\n  fps: [50, 60]\n", "unknown run option 'fps' for platform rc100"),
        ("platform: rc100\noptions: {stats: x.json}\n", "unknown run option 'stats'"),
        ("platform: rc100\nsearch:\n  k: {}\n", "cannot search 'k' (allowed: clock_mhz)"),
        ("platform: rc100\naxes: {clock_mhz: [25]}\nsearch:\n  clock_mhz: {}\n", "cannot also be an axis"),
        ("platform: rc100\nsearch:\n  clock_mhz: {low: 50, high: 20}\n", "'high' (20) must be above 'low' (50)"),
        ("platform: rc100\nwat: 1\n", "unknown key 'wat'"),
        ("platform: rc100\naxes:\n  interp: [four\n", "not valid YAML"),
        # Names become directories: no path in them.
        ("name: ../../../../x\nplatform: rc100\n", "name '../../../../x' must not be empty or hold '/'"),
        ("parts:\n  - {name: a/b, platform: rc100}\n", "parts[0].name: name 'a/b' must not be empty or hold '/'"),
        # A flag takes true or false (firmware also host or FILE.elf), not a string that looks like one.
        ("platform: rc100\noptions: {firmware: 'false'}\n", "firmware is a flag: 'false' is not one of true or false, host or a FILE.elf"),
        ("platform: rc100\noptions: {quality: 'no'}\n", "quality is a flag: 'no' is not one of true or false"),
        ("platform: rc100\naxes:\n  quality: [1]\n", "quality is a flag: 1 is not one of true or false"),
        # Sizes are counted before anything is written.
        ("platform: rc100\naxes:\n  k: {from: 0, to: 1, count: 200000}\n", "range 'count' 200000 gives more than 100000 values"),
        ("platform: rc100\naxes:\n  k: {from: 0, to: 0.5, count: 101}\n  frames: {from: 1, to: 101, step: 1}\n",
         "10201 points, more than the 10000 allowed"),
        # Issue #28: a key given twice is refused (YAML keeps the last silently); a search bound
        # must be a finite number.
        ("platform: rc100\naxes:\n  interp: [four]\naxes:\n  k: [0.1]\n", "duplicate key 'axes' (first on line 2)"),
        ("platform: rc100\nsearch:\n  clock_mhz: {low: .nan, high: 100}\n", "'low' must be a finite number > 0 (got nan)"),
        ("platform: rc100\nsearch:\n  clock_mhz: {low: 10, high: .inf}\n", "'high' must be a finite number > 0 (got inf)"),
        # Issue #27: the general search, {param, goal, holds, range}, over any numeric parameter.
        ("platform: hd720\nsearch: {param: nope, range: [0, 1]}\n",
         "search.param: unknown parameter 'nope' for platform hd720 (numeric ones: frames, clock_mhz,"),
        ("platform: rc100\nsearch: {param: interp, range: [0, 1]}\n",
         "cannot search 'interp' (a choice of four | cache1 | cache2, not a number; numeric ones: frames, clock_mhz,"),
        ("platform: hd720\nsearch: {param: unit.multipliers, range: [1, 7]}\n",
         "cannot search 'unit.multipliers' (text, not a number; numeric ones:"),
        ("platform: hd720\nsearch: {param: fps, range: [50, 60]}\n", "cannot search 'fps' (a choice of 50 | 60"),
        ("platform: hd720\nsearch: {param: output_fifo.depth, goal: smallest, range: [0, 1024]}\n",
         "search.goal: min (the smallest value that holds) or max (the largest), not 'smallest'"),
        ("platform: hd720\nsearch: {param: output_fifo.depth, range: [1024]}\n", "search.range: two finite numbers [LO, HI], not [1024]"),
        ("platform: hd720\nsearch: {param: output_fifo.depth}\n", "search.range: two finite numbers [LO, HI], not None"),
        ("platform: hd720\nsearch: {param: output_fifo.depth, range: [0, .nan]}\n", "search.range: two finite numbers"),
        ("platform: hd720\nsearch: {param: output_fifo.depth, range: [512, 0]}\n", "search.range: LO (512) must be below HI (0)"),
        ("platform: hd720\nsearch: {param: output_fifo.depth, range: [-1, 1024]}\n",
         "search.range: [-1, 1024] is outside what 'output_fifo.depth' allows (0..1048576)"),
        ("platform: hd720\nsearch: {param: clock_mhz, range: [50, 2000]}\n", "is outside what 'clock_mhz' allows (1..1000)"),
        ("platform: hd720\nsearch: {param: output_fifo.depth, range: [0.5, 10]}\n", "'output_fifo.depth' is a whole number"),
        ("platform: hd720\nsearch: {param: output_fifo.depth, range: [0, 9], tolerance: 1}\n", "search it on a grid"),
        ("platform: hd720\nsearch: {param: output_fifo.depth, range: [0, 9], grid: 1.5}\n", "search.grid: a finite number > 0 and whole"),
        ("platform: hd720\nsearch:\n  param: output_fifo.depth\n  range: [0, 1024]\n  holds: underruns ==\n",
         "search.holds: 'holds: underruns ==' does not parse (SyntaxError"),
        ("platform: hd720\nsearch:\n  param: output_fifo.depth\n  range: [0, 1024]\n  holds: __import__('os').system('x') == 0\n",
         "search.holds: 'holds: __import__('os').system('x') == 0': Call is not allowed"),
        ("platform: hd720\nsearch:\n  param: output_fifo.depth\n  range: [0, 1024]\n  holds: underruns + 1\n",
         "is a value, not a condition"),
        ("platform: hd720\naxes: {output_fifo: [64]}\nsearch: {param: output_fifo.depth, range: [0, 1024]}\n",
         "'output_fifo.depth' is searched, so it cannot also be an axis or a fixed option ('output_fifo')"),
        ("platform: hd720\noptions: {clock.core_mhz: 100}\nsearch: {param: clock_mhz, range: [50, 200]}\n",
         "'clock_mhz' is searched, so it cannot also be an axis or a fixed option ('clock.core_mhz')"),
        ("platform: hd720\nsearch: {param: output_fifo.depth, rnage: [0, 1]}\n", "search: unknown key 'rnage' (allowed: param, goal,"),
        ("platform: hd720\nsearch: {param: output_fifo.depth, range: [0, 9], format: '{}'}\n",
         "only a text parameter takes a format"),
        ("platform: hd720\nsearch: {param: unit.multipliers, range: [1, 7], format: '{0.__class__}'}\n",
         "search.format: a text with one '{}' for the searched number"),
        ("platform: memory\nsearch: {param: dram.tRFC, range: [1, 9]}\n", "a memory study has no search"),
    ]
    for i, (text, needle) in enumerate(cases):
        path = write(f"bad{i}.yaml", text)
        p = lensvp("sweep", path, "--out", os.path.join(WORK, f"o{i}"), expect=2)
        lines = p.stderr.strip().splitlines()
        check(len(lines) == 1, f"one line for {text!r}: {p.stderr}")
        check(needle in lines[0] and path in lines[0], f"error for {text!r} should say {needle!r} and the file: {lines[0]}")
        check(not os.path.exists(os.path.join(WORK, f"o{i}")), f"a refused study wrote nothing: {text!r}")
    # --max-points allows a larger study (counted, then expanded).
    big = write("big.yaml", "platform: rc100\naxes:\n  k: {from: 0, to: 0.5, count: 101}\n  frames: {from: 1, to: 101, step: 1}\n")
    st = study_mod.load(big, LENSVP)
    check(len(study_mod.points(st, max_points=20000)) == 10201, "--max-points allows more")
    # --firmware's value passes through: host or an image.
    check(study_mod.run_args("rc100", {"firmware": "host"}) == ["run", "--platform", "rc100", "--firmware", "host"],
          "firmware: host")
    check(study_mod.run_args("rc100", {"firmware": False}) == ["run", "--platform", "rc100"], "firmware: false")
    p = lensvp("sweep", big, "--max-points", "0", expect=2)
    check("--max-points must be at least 1, not 0" in p.stderr, p.stderr)
    p = lensvp("sweep", os.path.join(WORK, "missing.yaml"), expect=2)
    check("no such study file" in p.stderr, p.stderr)
    # A relative file in a study is the study file's neighbour, not the output directory's.
    os.makedirs(os.path.join(WORK, "beside"), exist_ok=True)
    beside = os.path.join(WORK, "beside", "s.yaml")
    with open(beside, "w") as f:
        f.write("platform: rc100\noptions: {frames: 1, firmware: true, keys: k.txt, input: '@pattern'}\n")
    st = study_mod.load(beside, LENSVP)
    opts = st["parts"][0]["options"]
    check(opts["keys"] == os.path.join(WORK, "beside", "k.txt"), f"keys resolved beside the study: {opts['keys']}")
    check(opts["input"] == "@pattern" and opts["firmware"] is True, f"built-ins and flags kept: {opts}")
    p = lensvp("report", os.path.join(WORK, "nowhere"), expect=2)
    check("not a sweep's output directory" in p.stderr, p.stderr)
    # The options a point runs with, as `lensvp run` takes them; output_fifo passes through.
    args = study_mod.run_args("rc100", {"output_fifo": 640, "clock_mhz": 30.0, "interp": "cache2", "firmware": True})
    check(args == ["run", "--platform", "rc100", "--clock-mhz", "30.0", "--firmware", "--interp", "cache2",
                   "--output-fifo", "640"], f"run_args: {args}")
    check(study_mod.expand_range({"from": 0, "to": 0.5, "step": 0.1}, "x") == [0.0, 0.1, 0.2, 0.3, 0.4, 0.5], "range")
    check(study_mod.expand_range({"from": 2, "to": 16, "count": 3}, "x") == [2.0, 9.0, 16.0], "count range")
    print("errors: ok")


SMALL = """name: small
platform: rc100
options: {frames: 3}
axes:
  interp: [four, cache1, cache2]
  k: [0.1, 0.3]
"""


PARAM_AXES = """name: param_axes
platform: rc100
options: {frames: 2, clock.core_mhz: 26}
axes:
  output_fifo.depth: [64, 640]
"""


def test_param_axes():
    """Any parameter of the board is an axis or a fixed option, by its path (`lensvp params`)."""
    study = write("param_axes.yaml", PARAM_AXES)
    out = os.path.join(WORK, "out_params")
    p = lensvp("sweep", study, "-j", "2", "--out", out, "--quiet")
    check("2 of 2 points done" in p.stdout, p.stdout)
    rows = read_csv(os.path.join(out, "results.csv"))
    cols = list(rows[0])
    check(cols[:7] == ["point", "part", "platform", "output_fifo.depth", "clock.core_mhz", "frames", "status"],
          f"columns {cols[:7]}")
    for r in rows:
        check(r["status"] == "ok", f"point failed: {r['error']}")
        check(r["clock.core_mhz"] == "26", f"fixed option column: {r['clock.core_mhz']}")
        check(int(r["output_fifo.depth"]) == int(r["params.output_fifo.depth"]),
              "the axis is the run's parameter")
        check(float(r["params.clock.core_mhz"]) == 26.0 and float(r["clock_mhz"]) == 26.0, "fixed parameter ran")
    # A path the board does not have is refused with the names it has.
    bad = write("bad_param.yaml", "platform: hd720\naxes:\n  interp.variant: [four]\n")
    p = lensvp("sweep", bad, "--out", os.path.join(WORK, "o_bad"), expect=2)
    check("unknown run option 'interp.variant' for platform hd720" in p.stderr and "unit.taps" in p.stderr, p.stderr)
    print("param_axes: ok")


def test_sweep():
    study = write("small.yaml", SMALL)
    out = os.path.join(WORK, "out")
    p = lensvp("sweep", study, "-j", "2", "--out", out, "--quiet")
    check("6 of 6 points done (6 run now, 0 skipped" in p.stdout, p.stdout)
    rows = read_csv(os.path.join(out, "results.csv"))
    check(len(rows) == 6, f"{len(rows)} rows")
    cols = list(rows[0])
    check(cols[:8] == ["point", "part", "platform", "interp", "k", "frames", "status", "error"], f"columns {cols[:8]}")
    for key in ("output_fps", "underruns", "bank_utilisation.0", "bank_utilisation.1", "bram_blocks.total",
                "interpolator.scenario_histogram.3", "required_clock_mhz", "straightness.found"):
        check(key in cols, f"CSV has {key}: {cols}")
    check(not any(c.startswith("output_checksums") for c in cols), "per-frame series stay in the JSON")
    by = {(r["interp"], r["k"]): r for r in rows}
    check(set(by) == {(i, k) for i in ("four", "cache1", "cache2") for k in ("0.1", "0.3")}, f"points {set(by)}")
    check(all(r["status"] == "ok" for r in rows), "all ok")
    check(int(by[("four", "0.3")]["underruns"]) > 0 and int(by[("cache1", "0.3")]["underruns"]) == 0,
          "four underruns at 25.175 MHz, cache1 does not")
    # The CSV is what the per-point JSON says.
    r = by[("cache2", "0.1")]
    with open(os.path.join(out, "points", r["point"], "stats.json")) as f:
        stats = json.load(f)
    check(stats["interp"] == "cache2" and abs(stats["k"] - 0.1) < 1e-12, "point's stats are its own")
    check(float(r["framestore_reads_per_pixel"]) == stats["framestore_reads_per_pixel"], "CSV = JSON")
    check(float(r["bank_utilisation.1"]) == stats["bank_utilisation"][1], "flattened list")
    check(len(stats["output_checksums"]) == 3, "per-point JSON has the series")

    # A re-run skips every point; a changed binary runs them all again.
    mtimes = {r["point"]: os.path.getmtime(os.path.join(out, "points", r["point"], "stats.json")) for r in rows}
    p = lensvp("sweep", study, "-j", "2", "--out", out, "--quiet")
    check("(0 run now, 6 skipped" in p.stdout, p.stdout)
    check(all(os.path.getmtime(os.path.join(out, "points", k, "stats.json")) == v for k, v in mtimes.items()),
          "skipped points are not rewritten")
    other = os.path.join(WORK, "bin")
    os.makedirs(other, exist_ok=True)
    shutil.copy(LENSVP, os.path.join(other, "lensvp"))
    for beside in ("lensvp-main", "liblensvp_media.so"):  # what the launcher runs, what that loads
        if os.path.exists(os.path.join(os.path.dirname(LENSVP), beside)):
            shutil.copy(os.path.join(os.path.dirname(LENSVP), beside), other)
    with open(os.path.join(other, "lensvp-main"), "ab") as f:
        f.write(b"\0rebuilt")  # another build of the simulator (an ELF file runs with bytes appended)
    p = lensvp("sweep", study, "-j", "2", "--out", out, "--quiet", "--lensvp", os.path.join(other, "lensvp"))
    check("(6 run now, 0 skipped" in p.stdout, p.stdout)
    # One more axis value: only the new points run.
    write("small.yaml", SMALL.replace("k: [0.1, 0.3]", "k: [0.1, 0.3, 0.2]"))
    p = lensvp("sweep", study, "-j", "2", "--out", out, "--quiet", "--lensvp", os.path.join(other, "lensvp"))
    check("9 of 9 points done (3 run now, 6 skipped" in p.stdout, p.stdout)

    # Failing points: reported with their error; the others finish; exit 1.
    bad = write("bad.yaml", "name: bad\nplatform: rc100\noptions: {frames: 2}\naxes:\n  k: [0.2, 1.5]\n  swap: [immediate, sideways]\n")
    badout = os.path.join(WORK, "badout")
    p = lensvp("sweep", bad, "-j", "2", "--out", badout, "--quiet", expect=1)
    check("1 of 4 points done" in p.stdout and "3 failed" in p.stdout, p.stdout)
    check("FAILED" in p.stdout and "k=1.5" in p.stdout and "exit 2: lensvp run:" in p.stdout, p.stdout)
    rows = read_csv(os.path.join(badout, "results.csv"))
    ok = [r for r in rows if r["status"] == "ok"]
    check(len(ok) == 1 and ok[0]["k"] == "0.2" and ok[0]["swap"] == "immediate" and ok[0]["output_fps"], "the good point finished")
    k15 = [r for r in rows if r["k"] == "1.5" and r["swap"] == "immediate"][0]
    check(k15["status"] == "failed" and "exit 2" in k15["error"] and "k" in k15["error"], f"error recorded: {k15}")
    sw = [r for r in rows if r["swap"] == "sideways" and r["k"] == "0.2"][0]
    check("sideways" in sw["error"], f"the refusal says why: {sw['error']}")

    # Another study's directory is not overwritten without --force.
    p = lensvp("sweep", study, "--out", badout, expect=2)
    check("holds the results of study 'bad', not 'small'" in p.stderr and "--force" in p.stderr, p.stderr)
    os.makedirs(os.path.join(WORK, "mine"), exist_ok=True)
    write("mine/notes.txt", "mine")
    p = lensvp("sweep", study, "--out", os.path.join(WORK, "mine"), expect=2)
    check("is not a sweep's output" in p.stderr, p.stderr)
    p = lensvp("sweep", study, "--out", badout, "--force", "--quiet", "-j", "2")
    check("9 of 9 points done" in p.stdout, p.stdout)
    print("sweep: ok")


def test_search():
    # hd720 accepts any clock: a bisection to 0.25 MHz, confirmed just above and below, and the
    # model's required_clock_mhz within that tolerance.  rc100 on the grid of whole pixel clocks.
    study = write("search.yaml", """name: search
parts:
  - name: hd
    platform: hd720
    options: {frames: 3}
    axes: {fps: [60]}
    search: {clock_mhz: {low: 60, high: 160, tolerance: 0.25}}
  - name: rc
    platform: rc100
    options: {frames: 4}
    axes: {interp: [four, cache1]}
    search: {clock_mhz: {grid: 25.175, low: 25.175, high: 201.4}}
  - name: refused
    platform: rc100
    options: {frames: 3, interp: cache1, output_fifo: 256}
    axes: {k: [0.3]}
    search: {clock_mhz: {low: 0.5, high: 30, tolerance: 1.0}}
""")
    out = os.path.join(WORK, "out")
    lensvp("sweep", study, "-j", "2", "--out", out, "--quiet")
    # (the parts' fixed options are columns too: "refused" has interp cache1 as a fixed option)
    rows = {r["part"] + (r["interp"] if r["part"] == "rc" else ""): r for r in read_csv(os.path.join(out, "results.csv"))}
    hd = rows["hd"]
    m, req, tol = float(hd["min_clock_mhz"]), float(hd["required_clock_mhz"]), float(hd["search_tolerance_mhz"])
    check(tol == 0.25 and abs(m - req) <= tol, f"hd720 720p60: searched {m} vs required_clock_mhz {req} (tolerance {tol})")
    check(int(hd["underruns_above"]) == 0 and int(hd["underruns_below"]) > 0, f"confirming runs: {hd}")
    check(float(hd["clock_above_mhz"]) > m > float(hd["clock_below_mhz"]) >= m - tol, "confirming clocks just above and below")
    check(hd["search_confirmed"] == "true" and float(hd["clock_mhz"]) == m, "the row's stats are the run at the minimum")
    with open(os.path.join(out, "points", hd["point"], "point.json")) as f:
        probes = json.load(f)["search"]["probes"]
    check(len(probes) == int(hd["search_runs"]) and len(probes) >= 9, f"{len(probes)} runs of the bisection")
    four, c1 = rows["rcfour"], rows["rccache1"]
    n = float(four["min_clock_mhz"]) / 25.175
    check(abs(n - round(n)) < 1e-6 and round(n) >= 2, f"four: a whole number of pixel clocks above 1: {n}")
    check(float(four["required_clock_mhz"]) <= float(four["min_clock_mhz"]) and
          float(four["required_clock_mhz"]) > float(four["min_clock_mhz"]) - 25.175, "four: required within one step")
    check(int(four["underruns_below"]) > 0 and int(four["underruns_above"]) == 0, "four: confirmed")
    check(float(c1["min_clock_mhz"]) == 25.175, f"cache1 keeps up at the pixel clock: {c1['min_clock_mhz']}")
    # A clock the board refuses (exit 2: here below --clock-mhz's range) is "not valid", not a failure
    # (through an output FIFO, so that the clocks between are not refused as well).
    ref = rows["refused"]
    with open(os.path.join(out, "points", ref["point"], "point.json")) as f:
        probes = json.load(f)["search"]["probes"]
    check(any(p["exit"] == 2 and p["clock_mhz"] == 0.5 and "clock-mhz" in p["error"] for p in probes), f"refused probe: {probes}")
    check(ref["status"] == "ok" and abs(float(ref["min_clock_mhz"]) - float(ref["required_clock_mhz"])) <= 1.0,
          f"search through a refusal: {ref['min_clock_mhz']} vs {ref['required_clock_mhz']}")
    # A search the runs around its answer do not confirm fails loudly: rc100 without an output FIFO
    # holds only at whole pixel clocks, so a bisection with a tolerance "finds" its upper bound.
    study = write("unbracketed.yaml", """name: unbracketed
platform: rc100
options: {frames: 3, interp: cache1}
axes: {k: [0.3]}
search: {clock_mhz: {low: 20, high: 201.4, tolerance: 1.0}}
""")
    out = os.path.join(WORK, "out_unbracketed")
    p = lensvp("sweep", study, "--out", out, "--quiet", expect=1)
    check("0 of 1 points done" in p.stdout and "1 failed" in p.stdout, p.stdout)
    [row] = read_csv(os.path.join(out, "results.csv"))
    check(row["status"] == "failed" and "did not bracket a minimum clock: 201.4 MHz has no underruns" in row["error"]
          and "202.4 MHz, is refused" in row["error"] and "grid: 25.175" in row["error"], f"the reason: {row}")
    check(not row.get("min_clock_mhz"), f"no minimum reported: {row}")
    print("search: ok")


def test_param_search():
    """The general search (issue #27): the shipped smallest_hd720.yaml finds the model's smallest
    720p50 FIFO at 105 MHz (378 pixels) and the fewest multipliers; goal max, a boolean stat, the
    clock by the general form and by the old one; a search that never brackets, and a holds over a
    stat the run does not have, fail loudly."""
    out = os.path.join(WORK, "smallest")
    p = lensvp("sweep", os.path.join(SRC, "scripts/studies/smallest_hd720.yaml"), "-j", "2", "--out", out, "--quiet")
    check("3 of 3 points done" in p.stdout and "0 failed" in p.stdout, p.stdout)
    rows = read_csv(os.path.join(out, "results.csv"))
    by = {r["part"]: r for r in rows}
    cols = list(rows[0])
    check(cols.index("search_param") < cols.index("search_value") < cols.index("search_confirmed"), f"columns {cols[:20]}")
    check("min_clock_mhz" not in cols, "no clock columns without a clock search")
    fifo = by["smallest_fifo"]
    check(fifo["status"] == "ok" and fifo["search_param"] == "output_fifo.depth" and fifo["search_goal"] == "min"
          and fifo["search_holds"] == "underruns == 0", f"the FIFO search: {fifo}")
    check(fifo["search_value"] == "378", f"the smallest 720p50 FIFO at 105 MHz is the model's 378, not {fifo['search_value']}")
    check(fifo["search_beyond"] == "377" and fifo["search_within"] == "379" and fifo["search_confirmed"] == "true",
          f"confirmed by 377 (underruns) and 379 (none): {fifo}")
    check(fifo["params.output_fifo.depth"] == "378" and fifo["underruns"] == "0", "the row's stats are the run at 378")
    with open(os.path.join(out, "points", fifo["point"], "point.json")) as f:
        res = json.load(f)["search"]
    probes = {pr["value"]: pr for pr in res["probes"]}
    check(probes[377]["holds"] is False and probes[377]["underruns"] > 0 and probes[379]["holds"] is True,
          f"the probes either side: {res['probes']}")
    check(len(res["probes"]) == int(fifo["search_runs"]) <= 14, f"a bisection of [0, 1024]: {len(res['probes'])} runs")
    both, horiz = by["fewest_multipliers"], by["fewest_horizontal"]
    check(both["search_value"] == "7" and both["multipliers.total"] == "42" and both["search_beyond"] == "6",
          f"N in both units: 7 a channel, 42 in all: {both['search_value']} {both['multipliers.total']}")
    check(horiz["search_value"] == "4" and horiz["params.unit.multipliers"] == "7,4" and horiz["multipliers.total"] == "33"
          and horiz["search_confirmed"] == "true", f"7 vertical, 4 horizontal: 33 in all: {horiz}")

    # goal max over a boolean stat; the clock by the general form and by the old one.
    study = write("general.yaml", """name: general
parts:
  - name: most_that_fit
    platform: hd720
    options: {frames: 1}
    search: {param: unit.multipliers, format: '{}', goal: max, holds: multipliers.fits_device, range: [1, 7]}
  - name: clock_general
    platform: hd720
    options: {frames: 2}
    search: {param: clock_mhz, range: [60, 160], tolerance: 0.5}
  - name: clock_old
    platform: rc100
    options: {frames: 2, interp: cache1}
    search: {clock_mhz: {grid: 25.175, low: 25.175, high: 100.7}}
""")
    out = os.path.join(WORK, "general")
    p = lensvp("sweep", study, "-j", "2", "--out", out, "--quiet")
    check("3 of 3 points done" in p.stdout, p.stdout)
    by = {r["part"]: r for r in read_csv(os.path.join(out, "results.csv"))}
    most = by["most_that_fit"]
    check(most["search_goal"] == "max" and most["search_value"] == "6" and most["multipliers.total"] == "36"
          and most["search_beyond"] == "7" and most["search_within"] == "5", f"the most that fit the 40: {most}")
    cg, co = by["clock_general"], by["clock_old"]
    m = float(cg["min_clock_mhz"])
    check(cg["search_param"] == "clock_mhz" and float(cg["search_value"]) == m and cg["search_tolerance_mhz"] == "0.5"
          and abs(m - float(cg["required_clock_mhz"])) <= 0.5 and cg["search_confirmed"] == "true",
          f"the general form of the clock search keeps min_clock_mhz: {m} vs required {cg['required_clock_mhz']}")
    check(float(cg["clock_above_mhz"]) == float(cg["search_within"]) and float(cg["clock_below_mhz"]) == float(cg["search_beyond"])
          and int(cg["underruns_below"]) > 0 and int(cg["underruns_above"]) == 0, f"confirming clocks: {cg}")
    check(co["search_param"] == "clock_mhz" and co["min_clock_mhz"] == "25.175" and co["search_value"] == "25.175"
          and co["search_goal"] == "min" and co["search_step"] == "25.175", f"the old form: {co}")

    # Never brackets: 720p60 at 105 MHz underruns at any FIFO depth (platform/hd720/README.md).
    study = write("never.yaml", """name: never
platform: hd720
options: {frames: 2, fps: 60}
search: {param: output_fifo.depth, range: [0, 4096]}
""")
    out = os.path.join(WORK, "never")
    p = lensvp("sweep", study, "--out", out, "--quiet", expect=1)
    check("0 of 1 points done" in p.stdout and "1 failed" in p.stdout and "never brackets" in p.stdout, p.stdout)
    [row] = read_csv(os.path.join(out, "results.csv"))
    check(row["status"] == "failed" and row["search_param"] == "output_fifo.depth" and not row["search_value"], f"{row}")
    check("the search never brackets the smallest output_fifo.depth for which 'underruns == 0': output_fifo.depth = 4096, "
          "the range's high end, does not hold (underruns = " in row["error"] and "widen 'range'" in row["error"],
          f"the reason: {row['error']}")
    # Holds at the goal end on a grid, and one step past it too: not bracketed either.
    study = write("at_end.yaml", """name: at_end
parts:
  - name: at_end
    platform: hd720
    options: {frames: 1}
    search: {param: output_fifo.depth, range: [400, 1024]}
  - name: no_such_stat
    platform: hd720
    options: {frames: 1}
    search: {param: output_fifo.depth, range: [0, 1024], holds: underrun == 0}
""")
    out = os.path.join(WORK, "at_end")
    p = lensvp("sweep", study, "-j", "2", "--out", out, "--quiet", expect=1)
    check("0 of 2 points done" in p.stdout and "2 failed" in p.stdout, p.stdout)
    by = {r["part"]: r for r in read_csv(os.path.join(out, "results.csv"))}
    check("one grid step (1) below output_fifo.depth = 400, 399, holds too" in by["at_end"]["error"]
          and "widen 'range' past it" in by["at_end"]["error"], by["at_end"]["error"])
    check("holds 'underrun == 0' at output_fifo.depth = 1024: the run has no stat 'underrun' (did you mean underruns"
          in by["no_such_stat"]["error"], by["no_such_stat"]["error"])
    print("param_search: ok")


def test_notebook():
    """scripts/study/lensvp_study.py: a sweep's results as a pandas DataFrame, and one point run
    from Python."""
    import lensvp_study as ls
    study = write("nb.yaml", "name: nb\nplatform: hd720\noptions: {frames: 1}\naxes:\n  output_fifo.depth: [377, 378]\n")
    out = os.path.join(WORK, "nb")
    lensvp("sweep", study, "-j", "2", "--out", out, "--quiet")
    os.environ["LENSVP"] = LENSVP
    df = ls.load(out)
    check(len(df) == 2 and list(df.columns[:4]) == ["point", "part", "platform", "output_fifo.depth"], f"{df.columns[:6]}")
    for col in ("output_fifo.depth", "underruns", "output_fps", "bram_blocks.total"):
        check(df[col].dtype.kind in "if", f"{col} is numeric: {df[col].dtype}")
    check(df["bram_blocks.fits_device"].dtype.kind in "bO" and set(df["bram_blocks.fits_device"]) == {False},
          f"booleans: {df['bram_blocks.fits_device'].dtype}")
    by = df.set_index("output_fifo.depth")
    check(by.loc[377, "underruns"] > 0 and by.loc[378, "underruns"] == 0, f"377 underruns, 378 does not: {by['underruns']}")
    stats = ls.run_point("hd720", {"output_fifo.depth": 377}, frames=1, lensvp=LENSVP)
    check(stats["underruns"] == by.loc[377, "underruns"] and stats["params"]["output_fifo.depth"] == 377,
          f"run_point = the sweep's point: {stats['underruns']}")
    f = ls.run_point(platform="hd720", output_fifo__depth=378, frames=1, flat=True)
    check(f["underruns"] == 0 and f["params.output_fifo.depth"] == 378, "keyword names, flattened stats")
    for call, needle in [(lambda: ls.load(os.path.join(WORK, "nowhere")), "no such directory"),
                         (lambda: ls.load(WORK), "not a sweep's output directory"),
                         (lambda: ls.run_point("hd720", {"output_fifo.dpth": 1}), "unknown run option 'output_fifo.dpth'"),
                         (lambda: ls.run_point("rc300"), "unknown platform 'rc300'"),
                         (lambda: ls.run_point("hd720", frames=1, k=5), "exit 2: lensvp run:")]:
        try:
            call()
            fail(f"no error for {needle}")
        except (ls.StudyError, ls.PointFailed) as e:
            check(needle in str(e) and "\n" not in str(e), f"{needle!r} in {e}")
    print("notebook: ok")


def test_cluster():
    # The cluster path: the same workflow with the Slurm profile, as far as a dry run.
    study = write("small.yaml", SMALL)
    out = os.path.join(WORK, "out")
    p = lensvp("sweep", study, "--out", out, "--dry-run", "--profile", os.path.join(SRC, "scripts/study/profiles/slurm"))
    text = p.stdout + p.stderr
    check(text.count("rule point:") == 6, f"6 point jobs listed: {text}")
    check("rule csv:" in text and "localrule csv:" in text or "rule csv:" in text, "the CSV job")
    check(not os.path.exists(os.path.join(out, "results.csv")), "a dry run runs nothing")
    with open(os.path.join(SRC, "scripts/study/profiles/slurm/config.yaml")) as f:
        check("slurm: true" in f.read(), "the profile uses the Slurm executor")
    print("cluster: ok")


def test_papers():
    out = os.path.join(WORK, "papers")
    p = lensvp("sweep", os.path.join(SRC, "scripts/studies/papers.yaml"), "-j", "2", "--out", out, "--quiet")
    check("10 of 10 points done" in p.stdout, p.stdout)
    c = subprocess.run(["/usr/bin/python3", os.path.join(SRC, "scripts/studies/check_papers.py"), out],
                       stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    print(c.stdout)
    check(c.returncode == 0, "the results say what the papers say")
    check("FAIL" not in c.stdout and c.stdout.count("PASS") >= 12, "every claim checked")
    p = lensvp("report", out)
    html = open(os.path.join(out, "report.html")).read()
    check(html.count("<div class='plot") >= 5 and html.count("* plotly.js v") == 1, "plots drawn, plotly.js embedded once")
    for title in ("Minimum clock per design", "Output frame rate per design", "Frame-store reads per pixel",
                  "Three-point fraction", "Bank utilisation", "Block RAMs", "One frame before and after correction"):
        check(title in html, f"report has '{title}'")
    # (plotly.js holds URLs in its own text: what matters is that the page fetches nothing)
    check(not re.search(r"<(script|link|img|iframe)[^>]*(src|href)\s*=\s*['\"]?(https?:)?//", html, re.I),
          "self-contained: nothing fetched")
    print("papers: ok")


def test_memory():
    """platform: memory: each point a `lensvp memory` run; the report's efficiency per pattern.
    And the shipped preset x pattern study still loads with every preset and pattern."""
    study = write("mem.yaml", "platform: memory\noptions: {bytes: 1M}\n"
                  "axes:\n  preset: [ddr3-1600-x16, ddr4-2400-x64]\n  pattern: [seq-read, random-read]\n"
                  "  dram.policy: [open]\n")
    out = os.path.join(WORK, "out_mem")
    p = lensvp("sweep", study, "-j", "2", "--out", out, "--quiet")
    check("4 of 4 points done" in p.stdout, p.stdout)
    rows = read_csv(os.path.join(out, "results.csv"))
    by = {(r["preset"], r["pattern"]): r for r in rows}
    for r in rows:
        check(r["status"] == "ok", f"point failed: {r['error']}")
        check(r["bytes"] == "1M" and int(r["bytes_read"]) == 1 << 20, f"1 MB read: {r['bytes_read']}")
        check(r["params.dram.policy"] == "open", "a DRAM parameter as an axis reaches the run")
        check(0 < float(r["efficiency"]) <= 1, f"efficiency {r['efficiency']}")
    # Sequential reads near the refresh ceiling; random 64-byte reads far below it on DDR4.
    check(float(by[("ddr4-2400-x64", "seq-read")]["efficiency"]) > 0.9, "ddr4 seq-read")
    check(float(by[("ddr4-2400-x64", "random-read")]["efficiency"]) < 0.6, "ddr4 random-read")
    check(float(by[("ddr3-1600-x16", "seq-read")]["peak_gbps"]) == 3.2, "ddr3-1600 x16 peak 3.2 GB/s")
    lensvp("report", out)
    page = open(os.path.join(out, "report.html")).read()
    check("Efficiency per pattern" in page and "ddr3-1600-x16" in page and "random-read" in page, "memory section")
    shipped = study_mod.load(os.path.join(SRC, "scripts", "studies", "dram_patterns.yaml"), LENSVP)
    axes = shipped["parts"][0]["axes"]
    check(shipped["parts"][0]["platform"] == "memory", "dram_patterns is a memory study")
    check(len(axes["preset"]) == 4 and len(axes["pattern"]) == 7, f"every preset and pattern: {axes}")
    print("memory: ok")


def test_rc100_on_dram():
    """The RC100 with its frame store in a DRAM (frame_store.kind ddr) swept by its parameters:
    scan-locked reads meet a refresh every line and underrun; a 64-pixel FIFO holds 59.94 fps.
    And the shipped rc100_on_dram.yaml loads with every preset and both display paths."""
    study = write("dram_rc100.yaml", "platform: rc100\noptions: {frames: 3, frame_store.kind: ddr}\n"
                  "axes:\n  frame_store.dram.preset: [ddr4-2400-x64]\n  output_fifo.depth: [0, 64]\n")
    out = os.path.join(WORK, "out_dram_rc100")
    p = lensvp("sweep", study, "-j", "2", "--out", out, "--quiet")
    check("2 of 2 points done" in p.stdout, p.stdout)
    by = {r["output_fifo.depth"]: r for r in read_csv(os.path.join(out, "results.csv"))}
    for r in by.values():
        check(r["status"] == "ok" and r["frame_store_kind"] == "ddr", f"a DRAM point: {r['status']} {r['error']}")
        check(r["counters.frame_store.dram.preset"] == "ddr4-2400-x64", "the preset reaches the run")
        check(float(r["counters.frame_store.dram.ports.1.gbps"]) > 0.05, "the interpolator's reads are counted")
    check(int(by["0"]["underruns"]) > 0 and int(by["0"]["counters.frame_store.dram.late_lines"]) > 0,
          "lock-step on DRAM underruns")
    check(int(by["64"]["underruns"]) == 0 and float(by["64"]["output_fps"]) > 59.9, "a FIFO holds 59.94 fps")
    shipped = study_mod.load(os.path.join(SRC, "scripts", "studies", "rc100_on_dram.yaml"), LENSVP)
    ddr = [part for part in shipped["parts"] if part["options"].get("frame_store.kind") == "ddr"]
    check(len(ddr) == 2 and all(len(part["axes"]["frame_store.dram.preset"]) == 4 for part in ddr),
          "every preset, with the row caches and with four")
    print("rc100_on_dram: ok")


def test_report():
    # clock against k and fps against clock, from a small sweep with those axes.
    study = write("rep.yaml", """name: rep
parts:
  - name: byk
    platform: rc100
    options: {frames: 2}
    axes: {interp: [cache1, cache2], k: [0.1, 0.4]}
  - name: byclock
    platform: rc100
    options: {frames: 3, interp: four}
    axes: {clock_mhz: [25.175, 50.35, 100.7]}
""")
    out = os.path.join(WORK, "out")
    lensvp("sweep", study, "-j", "2", "--out", out, "--quiet")
    lensvp("report", out, "--out", os.path.join(WORK, "r.html"))
    p = lensvp("report", out, "--out", os.path.join(WORK, "r.html"), expect=2)
    check("exists; pass --force" in p.stderr, p.stderr)
    html = open(os.path.join(WORK, "r.html")).read()
    for title in ("Clock needed against k", "Output fps against the clock", "Frame-store reads per pixel against k",
                  "Three-point fraction against k"):
        check(title in html, f"report has '{title}'")
    # A results directory names the binary that made it; the report never runs that one.
    marker = os.path.join(WORK, "ran")
    planted = write("planted.sh", f"#!/bin/sh\ntouch {marker}\n")
    os.chmod(planted, 0o755)
    with open(os.path.join(out, "study.json")) as f:
        st = json.load(f)
    st["lensvp"] = planted
    with open(os.path.join(out, "study.json"), "w") as f:
        json.dump(st, f)
    env = {k: v for k, v in os.environ.items() if k != "LENSVP"}
    subprocess.run(["/usr/bin/python3", os.path.join(SRC, "scripts", "study", "report.py"), out, "--out",
                    os.path.join(WORK, "r2.html")], env=env, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, check=True)
    check(not os.path.exists(marker), "report ran the program a results directory named")
    # --out FIFO --force: written into the FIFO (a reader takes it), never replaced by a file.
    fifo = os.path.join(WORK, "report.fifo")
    os.mkfifo(fifo)
    got = []
    reader = threading.Thread(target=lambda: got.append(open(fifo).read()))
    reader.start()
    lensvp("report", out, "--out", fifo, "--force")
    reader.join(30)
    check(stat.S_ISFIFO(os.stat(fifo).st_mode), "the FIFO is still a FIFO")
    check(got and "<!DOCTYPE html>" in got[0], "the report went through the FIFO")
    # --out a directory: one line, exit 2, no temporary left beside it.
    os.makedirs(os.path.join(WORK, "rdir", "report.html"))
    p = lensvp("report", out, "--out", os.path.join(WORK, "rdir", "report.html"), "--force", expect=2)
    check("is a directory" in p.stderr and p.stderr.count("\n") == 1, p.stderr)
    check(os.listdir(os.path.join(WORK, "rdir")) == ["report.html"], "nothing left beside it")
    # A damaged results directory: one line, exit 2, no traceback.
    damaged = os.path.join(WORK, "damaged")
    shutil.copytree(out, damaged)
    with open(os.path.join(out, "results.csv")) as f:
        whole = f.read()
    for name, text, needle in [("results.csv", "", "is empty or not a sweep's results"),
                               # cut inside a row: its first ten cells only
                               ("results.csv", "\n".join(whole.split("\n")[:2]) + "\n" +
                                ",".join(whole.split("\n")[2].split(",")[:10]), "cells than the header"),
                               ("plan.json", "{", "plan.json' is not valid JSON")]:
        with open(os.path.join(damaged, name), "w") as f:
            f.write(text)
        p = lensvp("report", damaged, "--out", os.path.join(WORK, "d.html"), "--force", expect=2)
        check(needle in p.stderr and p.stderr.count("\n") == 1 and "Traceback" not in p.stderr, p.stderr)
        shutil.copy(os.path.join(out, name), os.path.join(damaged, name))
    p = lensvp("sweep", study, "--out", "/proc/lensvp-x", expect=2)
    check("/proc/lensvp-x" in p.stderr and "Traceback" not in p.stderr, p.stderr)
    print("report: ok")


if __name__ == "__main__":
    shutil.rmtree(WORK, ignore_errors=True)
    os.makedirs(WORK)
    {"errors": test_errors, "sweep": test_sweep, "search": test_search, "cluster": test_cluster,
     "papers": test_papers, "report": test_report, "param_axes": test_param_axes, "memory": test_memory,
     "rc100_on_dram": test_rc100_on_dram, "param_search": test_param_search, "notebook": test_notebook}[sys.argv[3]]()
