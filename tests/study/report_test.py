#!/usr/bin/python3
"""Tests of `lensvp report`'s views (scripts/study/report.py, plots.py), as a user drives them:

    report_test.py LENSVP WORKDIR

one small rc100 sweep (six designs, two frames, series: true) with a `plots:` and a `pareto:`
section; the page is self-contained (plotly.js once, nothing fetched), a named plot has its axis
titles from the parameters' names and units, a constant series is a sentence, the Pareto table
lists exactly the non-dominated designs (computed here from results.csv), the runs' series give
a view inside the runs, --png writes one PNG a plot and keeps them without --force, a bad plots:
entry is refused by lensvp sweep in one line (exit 2).
"""

import csv
import html as html_mod
import json
import os
import re
import shutil
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
# (the same argv: LENSVP WORKDIR; study_test's helpers run lensvp there)
from study_test import WORK, check, lensvp, write  # noqa: E402


STUDY = """name: views
platform: rc100
options: {frames: 2, series: true, k: 0.3}
axes:
  interp: [four, cache1, cache2]
  output_fifo: [0, 64]
plots:
  - title: Reads a pixel against the FIFO
    x: output_fifo
    y: framestore_reads_per_pixel
    series: interp
  - {title: Display rate, x: output_fifo, y: dac_fps, series: interp}
  - {x: design, y: bram_blocks.needed, kind: bar, ref: {column: bram_blocks.device, label: the XC2S200}}
  - defaults
pareto:
  objectives: {required_clock_mhz: min, bram_blocks.needed: min, output_fps: max}
"""


def non_dominated(rows, objectives):
    """Independently of plots.py: the points no other point beats in one objective while
    being at least as good in the others."""
    vec = {r["point"]: [float(r[c]) * (1 if g == "min" else -1) for c, g in objectives] for r in rows}
    out = set()
    for p, v in vec.items():
        beaten = False
        for q, w in vec.items():
            if q != p and all(a <= b for a, b in zip(w, v)) and w != v:
                beaten = True
        if not beaten:
            out.add(p)
    return out


def main():
    shutil.rmtree(WORK, ignore_errors=True)
    os.makedirs(WORK)
    study = write("views.yaml", STUDY)
    out = os.path.join(WORK, "out")
    lensvp("sweep", study, "-j", "2", "--out", out, "--quiet")
    with open(os.path.join(out, "study.json")) as f:
        st = json.load(f)
    check(st["plots"][0]["y"] == ["framestore_reads_per_pixel"] and st["plots"][3] == "defaults", st["plots"])
    check(st["pareto"]["objectives"][1] == ["bram_blocks.needed", "min"], st["pareto"])
    for r in csv.DictReader(open(os.path.join(out, "results.csv"))):
        check(os.path.isfile(os.path.join(out, "points", r["point"], "series.csv")), "series: true wrote series.csv")
    pngs = os.path.join(WORK, "png")
    lensvp("report", out, "--png", pngs)
    page = open(os.path.join(out, "report.html")).read()

    # Self-contained: no script, style or image fetched; plotly.js embedded once.
    check(not re.search(r"""<(script|link|img|iframe)[^>]*(src|href)\s*=\s*['"]?(https?:)?//""", page, re.I),
          "nothing is fetched from the network")
    check(len(re.findall(r"<script[^>]*\bsrc=", page)) == 0, "no script by reference")
    check(page.count("* plotly.js v") == 1, f"plotly.js embedded once (found {page.count('* plotly.js v')})")
    check("Plotly.newPlot" in page and page.count("draw('plot") >= 5, "the plots are drawn by the page")
    check("table.sortable" in page and "<table class='sortable" in page, "sortable tables")
    check(".tab{overflow:auto" in page, "tables scroll inside the page's width")

    # The named plot, with its axis titles from the parameters' names and units.
    check("<h2>Reads a pixel against the FIFO</h2>" in page, "the plot named in plots: is there")
    sec = page.split("<h2>Reads a pixel against the FIFO</h2>", 1)[1].split("<section", 1)[0]
    check('"output FIFO depth (pixels)"' in page, "x title from lensvp params: output FIFO depth (pixels)")
    check('"frame-store reads per output pixel (reads)"' in page, "y title from the stats' labels")
    check('"interp=cache1"' in page, "one series an interpolator")
    # A constant series is a sentence, not a chart.
    sec = page.split("<h2>Display rate</h2>", 1)[1].split("</section>", 1)[0]
    check("display frame rate is 59.94 fps at every point (6 points)" in sec and "class='plot" not in sec,
          f"the constant series as a sentence: {sec[:300]}")
    # Block RAMs drawn as fits_device says (cache2 needs the decoder's 5 too: 18 > 14).
    rows = list(csv.DictReader(open(os.path.join(out, "results.csv"))))
    for r in rows:
        if r["interp"] == "cache2":
            check(r["bram_blocks.fits_device"] == "false", "cache2 does not fit the XC2S200")
    check(re.search(r'"y":\[6,8,12,14,18,20\]', page) is not None, "bram_blocks.needed: 6 8 12 14 18 20 (with the 5)")

    # The Pareto table: exactly the non-dominated designs.
    objectives = [("required_clock_mhz", "min"), ("bram_blocks.needed", "min"), ("output_fps", "max")]
    for r in rows:
        n, t = float(r["bram_blocks.total"]), float(r["bram_blocks.paper_table1.video_decoder_vga"])
        r["bram_blocks.needed"] = str(n + t + float(r["bram_blocks.paper_table1.keyboard"]))
    want = non_dominated(rows, objectives)
    check(0 < len(want) < len(rows), f"a front that is not everything: {want}")
    m = re.search(r"<table class='sortable pareto'>(.*?)</table>", page, re.S)
    check(m, "the Pareto table")
    head = re.findall(r"<th[^>]*>(.*?)</th>", m.group(1))
    at = head.index("points")
    got = set()
    for tr in re.findall(r"<tr>(.*?)</tr>", m.group(1).split("<tbody>", 1)[1], re.S):
        cells = [html_mod.unescape(c) for c in re.findall(r"<td>(.*?)</td>", tr)]
        got |= set(cells[at].split())
    check(got == want, f"the Pareto table lists {sorted(got)}, the non-dominated are {sorted(want)}")

    # Inside the runs (series: true)
    check("<h2>Inside the runs</h2>" in page, "a section inside the runs")
    for v in ("Slack per line", "Output FIFO occupancy over the frames", "Frame-store traffic over the frames"):
        check(f'"{v}"' in page or v in page, f"the inside view '{v}'")

    # --png: one PNG a plot; kept without --force
    made = sorted(os.listdir(pngs))
    check(len(made) >= 6 and all(f.endswith(".png") for f in made), f"PNGs: {made}")
    check("reads_a_pixel_against_the_fifo.png" in made and "slack_per_line.png" in made, made)
    with open(os.path.join(pngs, made[0]), "rb") as f:
        check(f.read(8) == b"\x89PNG\r\n\x1a\n", "a PNG")
    before = os.path.getmtime(os.path.join(pngs, made[0]))
    p = lensvp("report", out, "--png", pngs, expect=2)
    check("pass --force" in p.stderr and p.stderr.count("\n") == 1 and "Traceback" not in p.stderr, p.stderr)
    check(os.path.getmtime(os.path.join(pngs, made[0])) == before, "kept without --force")
    lensvp("report", out, "--png", pngs, "--force")
    p = lensvp("report", out, "--png", os.path.join(out, "results.csv"), expect=2)
    check("is a file, not a directory" in p.stderr and p.stderr.count("\n") == 1, p.stderr)

    # A bad plots: entry is refused before anything runs: one line, exit 2.
    for bad, needle in [("plots: [{x: k, y: outptu_fps}]", "plots[0].y: unknown column 'outptu_fps'"),
                        ("plots: [{x: k, y: output_fps, kind: pie}]", "plots[0].kind: 'pie' is not one of line, bar, scatter"),
                        ("plots: [{x: k, y: output_fps}, {y: output_fps}]", "plots[1]: needs 'x'"),
                        ("plots: [{x: k, y: output_fps, log_y: yes please}]", "plots[0].log_y: expected true or false"),
                        ("pareto: {objectives: {output_fps: max}}", "pareto.objectives: 1 objectives (allowed: 2 or 3)"),
                        ("pareto: {objectives: {output_fps: up, k: min}}", "pareto.objectives.output_fps: 'up' is not min or max")]:
        path = write("bad.yaml", f"platform: rc100\noptions: {{frames: 1}}\naxes: {{k: [0.1, 0.2]}}\n{bad}\n")
        p = lensvp("sweep", path, "--out", os.path.join(WORK, "bad_out"), expect=2)
        check(needle in p.stderr and p.stderr.count("\n") == 1 and "Traceback" not in p.stderr,
              f"{bad}: {p.stderr}")
        check(not os.path.exists(os.path.join(WORK, "bad_out")), "nothing written for a bad study")
    # A frame store in DRAM: its traffic over the frames, against the device's peak.
    dd = write("dram.yaml", "name: dram\nplatform: rc100\noptions: {frames: 2, series: true, frame_store.kind: ddr}\n"
                            "axes: {interp: [cache1]}\n")
    lensvp("sweep", dd, "-j", "2", "--out", os.path.join(WORK, "dram_out"))
    lensvp("report", os.path.join(WORK, "dram_out"))
    page = open(os.path.join(WORK, "dram_out", "report.html")).read()
    check("Frame-store DRAM traffic over the frames" in page and ("the DRAM&#x27;s peak" in page or "the DRAM's peak" in page),
          "the DRAM's traffic inside the run, against its peak")
    print("report views: ok")


if __name__ == "__main__":
    main()
