#!/usr/bin/python3
"""Do the results of `lensvp sweep scripts/studies/papers.yaml` still say what the papers say?

    scripts/studies/check_papers.py DIR      (DIR: the sweep's --out, default out/sweep-papers)

Prints every claim with PASS or FAIL and the figures behind it; exit 1 if any fails.  The
claims are the papers' core ones, not today's exact figures: the four-read interpolator cannot
keep up on the single-port SRAM at the 25.175 MHz pixel clock, the one-row cache holds 59.94 fps
at about one frame-store read a pixel, the two-row cache reads no more than one a pixel, the
720p resampler at 105 MHz holds 720p50 and not 720p60, the searched clocks agree with the
model's required_clock_mhz, and the block-RAM tables match the papers'.
"""

import csv
import os
import sys

results = []


def claim(ok, text, detail):
    results.append(bool(ok))
    print(f"{'PASS' if ok else 'FAIL'}  {text}  [{detail}]")


def f(r, key):
    v = r.get(key, "")
    return float(v) if v not in ("", None) else float("nan")


def main(argv):
    out = argv[0] if argv else os.path.join("out", "sweep-papers")
    path = os.path.join(out, "results.csv")
    if not os.path.exists(path):
        print(f"check_papers: no {path} (run lensvp sweep scripts/studies/papers.yaml first)", file=sys.stderr)
        return 2
    with open(path, newline="") as fh:
        rows = list(csv.DictReader(fh))

    def row(part, **axes):
        for r in rows:
            if r["part"] == part and all(r.get(k) == str(v) for k, v in axes.items()):
                if r["status"] != "ok":
                    claim(False, f"{part} {axes} ran", r["error"])
                    return None
                return r
        claim(False, f"{part} {axes} is in the results", "missing")
        return None

    four, c1, c2 = (row("sram_25mhz", interp=i) for i in ("four", "cache1", "cache2"))
    if four:
        claim(f(four, "underruns") > 0 and f(four, "output_fps") < 0.5 * f(four, "dac_fps"),
              "2003: four reads a pixel cannot keep up on the single-port SRAM at 25.175 MHz",
              f"underruns {four['underruns']}, output {f(four, 'output_fps'):.2f} fps of {f(four, 'dac_fps'):.2f}, "
              f"{f(four, 'framestore_reads_per_pixel'):.2f} reads/pixel")
    if c1:
        claim(f(c1, "underruns") == 0 and abs(f(c1, "output_fps") - 59.94) < 0.1,
              "2004: the one-row cache holds 59.94 fps at the pixel clock",
              f"underruns {c1['underruns']}, output {f(c1, 'output_fps'):.2f} fps")
        claim(f(c1, "framestore_reads_per_pixel") <= 1.01,
              "2004: the one-row cache reads the frame store about once a pixel",
              f"{f(c1, 'framestore_reads_per_pixel'):.3f} reads/pixel, {c1['three_point_pixels']} three-point pixels")
        # The model's cache holds 24-bit RGB + the y-offset bit a column, so it takes more
        # blocks than the paper's; the LUT is the paper's one block.
        claim(f(c1, "bram_blocks.correction") == f(c1, "bram_blocks.paper_table1.correction")
              and c1.get("bram_blocks.fits_device") == "true",
              "2004 Table 1: the correction LUT takes the paper's one block RAM, and the one-row cache design fits the Spartan-II",
              f"correction {c1['bram_blocks.correction']} (paper {c1['bram_blocks.paper_table1.correction']}), "
              f"interpolation {c1['bram_blocks.interpolation']} (paper {c1['bram_blocks.paper_table1.interpolation']}, grey), "
              f"device {c1['bram_blocks.device']}")
    if c2 and four:
        claim(f(c2, "framestore_reads_per_pixel") <= 1.01 and f(c2, "three_point_pixels") == 0,
              "the two-row cache reads at most once a pixel and never estimates a pixel",
              f"{f(c2, 'framestore_reads_per_pixel'):.3f} reads/pixel, three-point {c2['three_point_pixels']}")

    m4, m1 = row("rc100_min_clock", interp="four"), row("rc100_min_clock", interp="cache1")
    if m4 and m1:
        claim(f(m4, "min_clock_mhz") > 25.2 and f(m1, "min_clock_mhz") < f(m4, "min_clock_mhz"),
              "the four-read design needs a faster clock than the pixel clock; the cache does not",
              f"four {m4['min_clock_mhz']} MHz, cache1 {m1['min_clock_mhz']} MHz (whole pixel clocks)")
    for r in (m4, m1):
        if r:
            claim(f(r, "underruns_above") == 0 and (r["clock_below_mhz"] == "" or f(r, "underruns_below") > 0
                                                    or r.get("underruns_below") == ""),
                  f"rc100 {r['interp']}: the searched minimum is confirmed just above and below",
                  f"{r['clock_above_mhz']} MHz: {r['underruns_above']} underruns; "
                  f"{r['clock_below_mhz'] or '-'} MHz: {r['underruns_below'] or 'refused/none'}")
            claim(f(r, "required_clock_mhz") <= f(r, "min_clock_mhz") + 1e-6
                  and f(r, "required_clock_mhz") > f(r, "min_clock_mhz") - f(r, "search_tolerance_mhz") - 1e-6,
                  f"rc100 {r['interp']}: required_clock_mhz lies within the search's step below the searched clock",
                  f"required {f(r, 'required_clock_mhz'):.3f}, searched {r['min_clock_mhz']} (step {r['search_tolerance_mhz']})")

    h50, h60 = row("hd720", fps=50), row("hd720", fps=60)
    if h50:
        claim(f(h50, "underruns") == 0 and abs(f(h50, "output_fps") - 50) < 0.1,
              "2010: the fine resampler at 105 MHz holds 720p50",
              f"underruns {h50['underruns']}, output {f(h50, 'output_fps'):.2f} fps")
        claim(f(h50, "bram_blocks.paper_configuration.total") == 20,
              "2010 Table 2: the paper's 256x1024 grey unit takes 20 block RAMs",
              f"{h50['bram_blocks.paper_configuration.total']} blocks; this 720p RGB unit {h50['bram_blocks.total']} "
              f"of the device's {h50['bram_blocks.device']}")
    if h60:
        claim(f(h60, "underruns") > 0 and f(h60, "output_fps") < 60,
              "2010: ... and not 720p60", f"underruns {h60['underruns']}, output {f(h60, 'output_fps'):.2f} fps")
    s50, s60 = row("hd720_min_clock", fps=50), row("hd720_min_clock", fps=60)
    if s50 and s60:
        claim(f(s50, "min_clock_mhz") <= 105 < f(s60, "min_clock_mhz"),
              "the searched minimum clocks: 720p50 within 105 MHz, 720p60 beyond it",
              f"720p50 {s50['min_clock_mhz']} MHz, 720p60 {s60['min_clock_mhz']} MHz")
        for r in (s50, s60):
            tol = f(r, "search_tolerance_mhz")
            claim(abs(f(r, "min_clock_mhz") - f(r, "required_clock_mhz")) <= tol and f(r, "underruns_above") == 0
                  and f(r, "underruns_below") > 0,
                  f"720p{r['fps']}: the searched clock agrees with required_clock_mhz within {tol:g} MHz, confirmed",
                  f"searched {r['min_clock_mhz']}, required {f(r, 'required_clock_mhz'):.3f}; "
                  f"{r['clock_above_mhz']}: {r['underruns_above']} underruns, {r['clock_below_mhz']}: {r['underruns_below']}")
    bad = results.count(False)
    print(f"{len(results) - bad} of {len(results)} claims hold")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
