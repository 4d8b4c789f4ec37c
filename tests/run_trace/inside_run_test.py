#!/usr/bin/python3
"""`lensvp run`'s views inside a run (README "Inside a run"): the per-line and per-frame series,
the quality figures and the trace-event timeline, checked against the run's own stats and its
PNG frames.  Usage: inside_run_test.py LENSVP WORKDIR TEST."""

import csv
import json
import os
import shutil
import subprocess
import sys

from PIL import Image

LENSVP, WORK, TEST = sys.argv[1], sys.argv[2], sys.argv[3]
MAGENTA = (255, 0, 255)


def run(*args, ok=True):
    p = subprocess.run([LENSVP, *args], capture_output=True, text=True)
    if ok and p.returncode != 0:
        sys.exit(f"lensvp {' '.join(args)} failed ({p.returncode}): {p.stderr}")
    return p


def rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def fresh(name):
    d = os.path.join(WORK, name)
    shutil.rmtree(d, ignore_errors=True)
    os.makedirs(d)
    return d


def check(cond, what):
    if not cond:
        sys.exit("FAIL: " + what)


def grey_input(d):
    """A grey ramp: through the board it stays R=G=B, so a magenta pixel is an underrun."""
    img = Image.new("L", (640, 480))
    img.putdata([(x + y) % 256 for y in range(480) for x in range(640)])
    path = os.path.join(d, "grey.png")
    img.save(path)
    return path


def magenta_per_row(png):
    img = Image.open(png).convert("RGB")
    w, h = img.size
    px = img.load()
    return [sum(px[x, y] == MAGENTA for x in range(w)) for y in range(h)]


def slack_matches_png(label, extra):
    """Negative slack on exactly the rows the PNG shows late, with as many late pixels."""
    d = fresh("slack_" + label)
    grey = grey_input(d)
    run("run", "--platform", "rc100", "--input", grey, "--frames", "4", "--quiet", "--out", d + "/frames",
        "--series", d + "/lines.csv", "--frame-series", d + "/frames.csv", "--stats", d + "/stats.json", *extra)
    stats = json.load(open(d + "/stats.json"))
    check(stats["underruns"] > 0, f"{label}: the run below the required clock has no underruns")
    lines = rows(d + "/lines.csv")
    by = {(int(r["frame"]), int(r["line"])): r for r in lines}
    late_rows = 0
    for f in range(4):
        counts = magenta_per_row(os.path.join(d, "frames", f"frame_{f:05d}.png"))
        for y, n in enumerate(counts):
            r = by.get((f, y))
            if r is None:  # never delivered: the display paints the whole row
                check(n == 640, f"{label}: frame {f} row {y} missing from the series but {n} magenta pixels")
                continue
            slack = float(r["slack_clocks"])
            check((slack < 0) == (n > 0), f"{label}: frame {f} row {y}: slack {slack} but {n} magenta pixels")
            check(int(r["late_pixels"]) == n, f"{label}: frame {f} row {y}: {r['late_pixels']} late, PNG {n}")
            late_rows += n > 0
    check(late_rows > 0, f"{label}: no late rows to compare")
    # The frame table agrees with the line table and with the stats.
    frames = rows(d + "/frames.csv")
    check(len(frames) == 4, f"{label}: {len(frames)} frame rows")
    check(sum(int(r["underruns"]) for r in frames) == stats["underruns"], f"{label}: underruns differ from the stats")
    for r in frames:
        f = int(r["frame"])
        check(int(r["late_lines"]) == sum(1 for (g, _), x in by.items() if g == f and int(x["late_pixels"]) > 0),
              f"{label}: frame {f} late_lines")
    print(f"{label}: {late_rows} late rows, negative slack on exactly those; {stats['underruns']} underruns")


def test_slack():
    # Just below the clock a 64-pixel FIFO needs (cache1): the rows fall behind at their ends.
    d = fresh("need")
    run("run", "--platform", "rc100", "--frames", "2", "--quiet", "--output-fifo", "64", "--stats", d + "/s.json")
    need = json.load(open(d + "/s.json"))["required_clock_mhz"]
    slack_matches_png("fifo64", ["--output-fifo", "64", "--clock-mhz", f"{need * 0.995:.4f}"])
    # Lock-step four reads a pixel at the pixel clock: every row late.
    slack_matches_png("four", ["--interp", "four"])


def test_counts():
    d = fresh("counts")
    run("run", "--platform", "rc100", "--frames", "5", "--quiet", "--swap", "vsync", "--timeline", d + "/t.json",
        "--trace-window", "0:1000", "--series", d + "/lines.csv", "--frame-series", d + "/frames.csv",
        "--stats", d + "/stats.json")
    stats = json.load(open(d + "/stats.json"))
    trace = json.load(open(d + "/t.json"))
    ev = trace["traceEvents"]
    names = {e["tid"]: e["args"]["name"] for e in ev if e["ph"] == "M" and e["name"] == "thread_name"}
    for e in ev:
        check(e["tid"] in names or e["ph"] == "M", f"event on a track without a name: {e}")
        if e["ph"] == "X":
            check(e["dur"] >= 0 and e["ts"] >= 0, f"bad span {e}")

    def count(cat):
        return sum(1 for e in ev if e.get("cat") == cat)
    for b in range(2):
        check(count(f"bank{b}_burst") == stats["bank_bursts"][b],
              f"bank {b}: {count(f'bank{b}_burst')} burst events, stats {stats['bank_bursts'][b]}")
    check(count("bank0_conflict") + count("bank1_conflict") == stats["bank_conflicts"], "conflict events vs stats")
    check(count("read_burst") + count("write_burst") == sum(stats["bank_bursts"]), "initiator tracks vs bank tracks")
    check(count("vsync") == stats["output_frames"], "one vsync a frame")
    lines = rows(d + "/lines.csv")
    check(count("line") == len(lines), "one line span a series row")
    check(stats["traces"]["timeline"]["events"]["bank0_burst"] == stats["bank_bursts"][0], "stats count the events")
    # Series sums against the stats.
    check(len(lines) == 5 * 480, f"{len(lines)} line rows")
    check(sum(int(r["late_pixels"]) for r in lines) == stats["underruns"], "late pixels vs underruns")
    check(sum(int(r["three_point_pixels"]) for r in lines) == stats["three_point_pixels"], "three-point pixels")
    reads = sum(int(r[f"bank{b}_reads"]) + int(r[f"bank{b}_writes"]) for r in lines for b in range(2))
    check(0 < reads, "bank cycles in the series")
    frames = rows(d + "/frames.csv")
    check(sum(int(r["torn"]) for r in frames) == stats["torn_frames"], "torn frames")
    check([int(r["source_frame"]) for r in frames] == stats["output_sources"], "source frames")
    check(int(frames[-1]["dropped_input_frames"]) == stats["dropped_input_frames"], "dropped input frames")
    # A window: fewer events, all inside it.
    run("run", "--platform", "rc100", "--frames", "5", "--quiet", "--timeline", d + "/w.json", "--trace-window", "f2:2",
        "--series", d + "/w.csv", "--series-frames", "1:2")
    w = json.load(open(d + "/w.json"))["traceEvents"]
    check(sum(1 for e in w if e.get("cat") == "vsync") == 1, "f2:2 holds one vsync")
    check(all(e["ts"] + e.get("dur", 0) >= 2 * 1e6 / 59.94 - 1 and e["ts"] < 3 * 1e6 / 59.94 + 1
              for e in w if e["ph"] != "M"), "events outside the window")
    check({int(r["frame"]) for r in rows(d + "/w.csv")} == {1, 2}, "--series-frames 1:2")
    print(f"counts: {len(ev)} events; bursts {stats['bank_bursts']}, conflicts {stats['bank_conflicts']} as the stats")


def test_quality():
    d = fresh("quality")
    # k = 0: the mapping is the identity, so every frame that shows decoded video equals its
    # reference exactly (a wrong input frame would not: the pattern's marker moves).
    run("run", "--platform", "rc100", "--frames", "8", "--quiet", "--k", "0", "--frame-series", d + "/f.csv",
        "--stats", d + "/s.json")
    q = json.load(open(d + "/s.json"))["quality"]
    frames = rows(d + "/f.csv")
    shown = [r for r in frames if r["psnr_db"] != ""]
    check(len(shown) == q["frames_measured"] and len(shown) >= 4, f"{len(shown)} frames measured")
    check(all(int(r["source_frame"]) >= 0 for r in shown), "measured frames have a source")
    whole = [r for r in shown if r["torn"] == "0"]
    check(len(whole) >= 3 and all(int(r["max_abs_error"]) == 0 for r in whole),
          "k = 0: frames of one input frame differ from their reference")
    check(any(int(r["max_abs_error"]) > 0 for r in shown if r["torn"] == "1"), "a torn frame shows two input frames")
    # The default lens: finite PSNR, the stats' mean and worst from the frames.
    run("run", "--platform", "rc100", "--frames", "8", "--quiet", "--quality", "--frame-series", d + "/g.csv",
        "--stats", d + "/t.json")
    q = json.load(open(d + "/t.json"))["quality"]
    ps = [float(r["psnr_db"]) for r in rows(d + "/g.csv") if r["psnr_db"] != ""]
    check(abs(q["psnr_db_mean"] - sum(ps) / len(ps)) < 1e-6 and abs(q["psnr_db_worst"] - min(ps)) < 1e-6,
          "stats mean/worst vs the frame series")
    whole = sorted(float(r["psnr_db"]) for r in rows(d + "/g.csv") if r["psnr_db"] != "" and r["torn"] == "0")
    check(whole and 40 < whole[0] < 80, f"cache1 k=0.3: PSNR of untorn frames {whole}")
    print(f"quality: k=0 identical; k=0.3 mean {q['psnr_db_mean']:.2f} dB, worst {q['psnr_db_worst']:.2f} dB")


def test_hd720():
    d = fresh("hd720")
    run("run", "--platform", "hd720", "--frames", "2", "--quiet", "--series", d + "/l.csv", "--frame-series",
        d + "/f.csv", "--timeline", d + "/t.json", "--stats", d + "/s.json")
    s = json.load(open(d + "/s.json"))
    lines = rows(d + "/l.csv")
    check(len(lines) == 2 * 720, f"{len(lines)} rows")
    check(all(0 < int(r["line_buffer_rows"]) <= 31 and 0 <= int(r["fifo_fill"]) <= 512 for r in lines),
          "line-buffer rows and FIFO fill in range")
    check(max(int(r["fifo_fill"]) for r in lines) > 0, "the FIFO fills")
    # The line's range, not a sample at its last pixel: the most held over the lines is the
    # FIFO's max_fill (the sample alone never reached it: 193 of 512), and the sample lies within.
    check(all(int(r["fifo_fill_min"]) <= int(r["fifo_fill"]) <= int(r["fifo_fill_max"]) for r in lines),
          "fifo_fill within [fifo_fill_min, fifo_fill_max]")
    check(max(int(r["fifo_fill_max"]) for r in lines) == s["output_fifo"]["max_fill"] == 512,
          f"fifo_fill_max reaches max_fill: {max(int(r['fifo_fill_max']) for r in lines)}")
    check(max(int(r["fifo_fill"]) for r in lines) < 512, "the sample at the last pixel alone misses it")
    check(all(float(r["slack_clocks"]) >= 0 for r in lines) and s["underruns"] == 0, "720p50 at 105 MHz on time")
    check(s["quality"]["frames_measured"] >= 1 and s["quality"]["psnr_db_worst"] > 20, "hd720 quality")
    ev = json.load(open(d + "/t.json"))["traceEvents"]
    check(sum(1 for e in ev if e.get("cat") == "line") == 1440, "hd720 line spans")
    # 720p60 at 105 MHz: late rows, negative slack on exactly those.
    run("run", "--platform", "hd720", "--frames", "1", "--quiet", "--fps", "60", "--series", d + "/l60.csv",
        "--stats", d + "/s60.json")
    l60 = rows(d + "/l60.csv")
    s60 = json.load(open(d + "/s60.json"))
    check(all((float(r["slack_clocks"]) < 0) == (int(r["late_pixels"]) > 0) for r in l60), "slack sign vs late")
    check(sum(int(r["late_pixels"]) for r in l60) + (720 - len(l60)) * 1280 == s60["underruns"], "hd720 underruns")
    print(f"hd720: 1440 rows, FIFO max {max(int(r['fifo_fill']) for r in lines)}, PSNR {s['quality']['psnr_db_mean']:.2f}")


def test_errors():
    d = fresh("errors")
    for args, msg in [(["--series", d + "/a.csv", "--series-frames", "5:2"], "--series-frames '5:2' is not A:B"),
                      (["--timeline", d + "/a.json", "--trace-window", "x"], "--trace-window 'x' is not"),
                      (["--series-frames", "0:3"], "--series-frames bounds"),
                      (["--trace-window", "0:3"], "--trace-window bounds")]:
        p = run("run", "--platform", "rc100", "--frames", "1", *args, ok=False)
        check(p.returncode == 2 and msg in p.stderr and len(p.stderr.strip().splitlines()) == 1,
              f"{args}: exit {p.returncode}, {p.stderr!r}")
    for opt, f in [("--vcd", "/nonexistent/dir/w.vcd"), ("--timeline", "/nonexistent/dir/t.json"),
                   ("--series", "/nonexistent/dir/l.csv")]:
        p = run("run", "--platform", "rc100", "--frames", "1", opt, f, ok=False)
        # refused before anything is simulated, naming the option and what is wrong
        check(p.returncode == 2 and opt in p.stderr and "'/nonexistent' does not exist" in p.stderr
              and len(p.stderr.strip().splitlines()) == 1, f"{opt} {f}: exit {p.returncode}, {p.stderr!r}")
    open(d + "/old.csv", "w").write("keep\n")
    p = run("run", "--platform", "rc100", "--frames", "1", "--series", d + "/old.csv", ok=False)
    check(p.returncode == 2 and "--force" in p.stderr and open(d + "/old.csv").read() == "keep\n", "overwrote a file")
    run("run", "--platform", "rc100", "--frames", "1", "--quiet", "--series", d + "/old.csv", "--force")
    check(len(rows(d + "/old.csv")) == 480, "--force rewrites it")
    print("errors: one line, exit 2; no overwrite without --force")




def read_vcd(path):
    """{name: [(time_ps, value)]} of a VCD file (scalars and vectors)."""
    ids, changes, t, unit = {}, {}, 0, 1
    with open(path) as f:
        text = f.read()
    head, _, body = text.partition("$enddefinitions")
    tokens = head.split()
    for i, tok in enumerate(tokens):
        if tok == "$var":
            ids[tokens[i + 3]] = tokens[i + 4]
        if tok == "$timescale":
            scale = tokens[i + 1]
            unit = {"1ps": 1, "1ns": 1000}.get(scale if scale.endswith("s") else scale + tokens[i + 2], 1)
    for name in ids.values():
        changes[name] = []
    toks = body.split()
    i = 0
    while i < len(toks):
        tok = toks[i]
        if tok == "$comment":
            while toks[i] != "$end":
                i += 1
        elif tok.startswith("$"):
            pass
        elif tok.startswith("#"):
            t = int(tok[1:]) * unit
        elif tok[0] in "01xz" and tok[1:] in ids:
            changes[ids[tok[1:]]].append((t, int(tok[0]) if tok[0] in "01" else 0))
        elif tok[0] == "b":
            changes[ids[toks[i + 1]]].append((t, int(tok[1:], 2)))
            i += 1
        i += 1
    return changes


def vcd_end(path):
    """The file's last time stamp, ps (SystemC's at the close)."""
    with open(path) as f:
        stamps = [l for l in f if l.startswith("#")]
    return int(stamps[-1][1:]) if stamps else 0


def vcd_changes(v):
    """Value changes after the initial values (those at time 0 are the $dumpvars block)."""
    return sum(1 for ch in v.values() for t, _ in ch if t > 0)


def rises(ch):
    return sum(1 for (a, b) in zip(ch, ch[1:]) if a[1] == 0 and b[1] == 1) + (1 if ch and ch[0][1] == 1 else 0)


def test_vcd():
    d = fresh("vcd")
    run("run", "--platform", "rc100", "--frames", "3", "--quiet", "--interp", "four", "--firmware", "host",
        "--vcd", d + "/w.vcd", "--trace-window", "f0:2", "--series", d + "/l.csv", "--timeline", d + "/t.json",
        "--stats", d + "/s.json")
    s = json.load(open(d + "/s.json"))
    v = read_vcd(d + "/w.vcd")
    for name in ["hsync", "vsync", "read_bank", "write_bank", "line_ready", "underrun", "unit_line", "irq",
                 "irq_status", "cpu_running"]:
        check(name in v, f"VCD lacks {name}")
    check(rises(v["vsync"]) == 3, f"{rises(v['vsync'])} vsync pulses for 3 frames")
    check(rises(v["hsync"]) == 3 * 525, f"{rises(v['hsync'])} hsync pulses")
    lines = rows(d + "/l.csv")
    late = sum(1 for r in lines if int(r["late_pixels"]) > 0)
    check(late > 0 and rises(v["underrun"]) == late, f"underrun pulses {rises(v['underrun'])}, late lines {late}")
    t1 = 3 * 1e6 / (25.175e6 / (800 * 525))  # the window's end, µs: late lines ready after it have no pulse
    ready = sum(1 for r in lines if float(r["last_ready_us"]) < t1 - 1e-3)
    check(rises(v["line_ready"]) == ready, f"{rises(v['line_ready'])} line-ready pulses, {ready} lines ready in the window")
    check(max(x for _, x in v["unit_line"]) == 479, "the unit's line reaches 479")
    # The file ends at the window's end, each signal at its value then (nothing frozen past it),
    # and the stats count the changes the file holds.
    check(abs(vcd_end(d + "/w.vcd") - t1 * 1e6) < 2, f"the VCD ends at {vcd_end(d + '/w.vcd')} ps, not the window's end")
    check(vcd_changes(v) == s["traces"]["vcd"]["changes"],
          f"the file holds {vcd_changes(v)} changes, traces.vcd.changes says {s['traces']['vcd']['changes']}")
    check(rises(v["irq"]) >= 3, "the interrupt line rises (vsync interrupts)")
    # Changes only at line granularity: no two hsync edges closer than the sync pulse.
    times = [t for t, _ in v["hsync"]][1:]  # (after the initial value)
    check(all(b - a >= 3_800_000 - 1 for a, b in zip(times, times[1:])), "hsync edges closer than its pulse")
    # The firmware on the timeline: every bus access a transaction, handler spans.
    ev = json.load(open(d + "/t.json"))["traceEvents"]
    bus = sum(1 for e in ev if e.get("cat") == "bus_transaction")
    check(bus == s["firmware"]["bus_accesses"], f"{bus} bus transactions, stats {s['firmware']['bus_accesses']}")
    check(sum(1 for e in ev if e.get("cat") == "handler") >= 3, "interrupt handler spans")
    print(f"vcd: 3 vsync, 1575 hsync, {late} underrun pulses as the series; {bus} firmware transactions")


def test_vcd_fifo():
    """fifo_fill at every change of the output FIFO's occupancy, at most one a pixel clock."""
    d = fresh("vcd_fifo")
    run("run", "--platform", "rc100", "--frames", "2", "--quiet", "--output-fifo", "64", "--clock-mhz", "60",
        "--vcd", d + "/w.vcd", "--trace-window", "f0:0", "--stats", d + "/s.json")
    s = json.load(open(d + "/s.json"))
    v = read_vcd(d + "/w.vcd")
    fill = v["fifo_fill"]
    values = {x for _, x in fill}
    check(max(values) == s["output_fifo"]["max_fill"] == 64, f"fifo_fill reaches {max(values)}, max_fill {s['output_fifo']['max_fill']}")
    check(len(fill) - 1 > 2 * 480, f"{len(fill) - 1} fifo_fill changes over 480 lines: as if sampled once a line")
    ramp = [x for t, x in fill if 0 < t < fill[1][0] + 64 * 1e12 / 25.175e6]
    check(len(ramp) > 20, f"the first line's ramp up in {len(ramp)} steps: the fill between samples is lost")
    pixel_ps = 1e12 / 25.175e6
    times = [t for t, _ in fill][1:]
    check(all(b - a >= pixel_ps - 1 for a, b in zip(times, times[1:])), "two fifo_fill changes within a pixel clock")
    check(all(a[1] != b[1] for a, b in zip(fill, fill[1:])), "a fifo_fill change to the value it had")
    check(vcd_changes(v) == s["traces"]["vcd"]["changes"], "traces.vcd.changes is not the file's count")
    print(f"vcd_fifo: {len(fill) - 1} fifo_fill changes over one frame, {len(values)} values, up to {max(values)}")


def test_dram_series():
    """A frame store in DRAM: the line series has the bytes asked of it a line, which add up to the
    controller's own counts (reads exactly; writes but the last line's, posted after the last row)."""
    d = fresh("dram_series")
    run("run", "--platform", "rc100", "--frames", "3", "--quiet", "--set", "frame_store.kind=ddr",
        "--series", d + "/l.csv", "--stats", d + "/s.json")
    lines = rows(d + "/l.csv")
    dram = json.load(open(d + "/s.json"))["counters"]["frame_store"]["dram"]
    read = sum(int(r["dram_read_bytes"]) for r in lines)
    written = sum(int(r["dram_write_bytes"]) for r in lines)
    check(read == dram["bytes_read"], f"the series reads {read} bytes, the DRAM served {dram['bytes_read']}")
    check(0 <= dram["bytes_written"] - written <= 640 * 3, f"the series writes {written}, the DRAM {dram['bytes_written']}")
    check(max(int(r["dram_read_bytes"]) for r in lines) > 0, "no line reads the DRAM")
    run("run", "--platform", "rc100", "--frames", "1", "--quiet", "--series", d + "/sram.csv")
    check("dram_read_bytes" not in open(d + "/sram.csv").readline(), "an SRAM frame store has DRAM columns")
    print(f"dram_series: {read} bytes read, {written} written over {len(lines)} lines")


def test_energy():
    def energy(*args):
        return json.loads(run("energy", "--json", *args).stdout)
    paper = energy()
    check(paper["fir"] == {"taps": 7, "phases": 16, "window": "lanczos"}, f"defaults {paper['fir']}")
    small = energy("--taps", "3", "--phases", "4", "--window", "hann")
    big = energy("--taps", "16", "--phases", "64")
    for k in ("lines", "barrel"):
        check(small[k]["bilinear_percent"] == paper[k]["bilinear_percent"], "bilinear does not depend on the bank")
    check(small["barrel"]["fir_percent"] < paper["barrel"]["fir_percent"], "3 taps, 4 phases keep less energy")
    check(big["barrel"]["fir_percent"] > small["barrel"]["fir_percent"], "16 taps keep more than 3")
    p = run("energy", "--taps", "1", ok=False)
    check(p.returncode == 2 and "--taps" in p.stderr, f"--taps 1: {p.returncode} {p.stderr!r}")
    print(f"energy: barrel FIR {small['barrel']['fir_percent']:.2f} % (3-tap hann, 4 phases), "
          f"{paper['barrel']['fir_percent']:.2f} % (paper's), {big['barrel']['fir_percent']:.2f} % (16 taps)")


def test_sweep():
    """quality: true in a study: the quality.* columns of the CSV and the report's section."""
    d = fresh("sweep")
    with open(d + "/q.yaml", "w") as f:
        f.write("name: quality\nplatform: rc100\noptions: {frames: 6, quality: true}\naxes:\n  interp: [cache1, four]\n")
    run("sweep", d + "/q.yaml", "-j", "2", "--out", d + "/out")
    res = {r["interp"]: r for r in rows(d + "/out/results.csv")}
    check(float(res["cache1"]["quality.psnr_db_mean"]) > 30, "cache1 keeps up: a good PSNR")
    check(float(res["four"]["quality.psnr_db_mean"]) < 10, "four at the pixel clock: magenta frames")
    check(res["four"]["multipliers.total"] == "0" and res["cache1"]["fits_device"] == "true", "resources flattened")
    run("report", d + "/out")
    check("Quality of the displayed frames" in open(d + "/out/report.html").read(), "the report's quality section")
    print("sweep: quality.* columns, the report's section")


{"slack": test_slack, "counts": test_counts, "quality": test_quality, "hd720": test_hd720,
 "errors": test_errors, "vcd": test_vcd, "vcd_fifo": test_vcd_fifo, "dram_series": test_dram_series,
 "energy": test_energy,
 "sweep": test_sweep}[TEST]()
