"""lensvp report DIR [--out FILE] [--force] [--lensvp BINARY]

One self-contained HTML page (plots embedded as PNG, data: URIs; no scripts, no links out) of a
sweep's results in DIR (results.csv, the points' JSON): for whatever axes the study has, the
clock needed against k per interpolator, output fps against the clock, frame-store reads a
pixel, the three-point fraction, bank utilisation, block RAMs per design against the device,
the tables beside them, and one frame before and after correction.  Default FILE: DIR/report.html.
"""

import argparse
import base64
import csv
import html
import io
import json
import os
import subprocess
import sys
import tempfile

try:
    import matplotlib

    matplotlib.use("Agg")
    matplotlib.rcParams["text.parse_math"] = False  # a part named "$\\frac{$" is text, not TeX
    import matplotlib.pyplot as plt  # noqa: E402
except ImportError:
    print(f"lensvp report: {sys.executable} has no matplotlib: install Debian's python3-matplotlib (scripts/deps does)",
          file=sys.stderr)
    sys.exit(2)

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
from whole_file import write_whole  # noqa: E402

KEY_COLUMNS = ["output_fps", "dac_fps", "underruns", "framestore_reads_per_pixel", "three_point_pixels",
               "bank_utilisation.0", "bank_utilisation.1", "clock_mhz", "required_clock_mhz",
               "min_clock_mhz", "clock_above_mhz", "underruns_above", "clock_below_mhz", "underruns_below",
               "bram_blocks.total", "bram_blocks.device", "bram_blocks.fits_device",
               # memory points (lensvp memory)
               "peak_gbps", "achieved_gbps", "efficiency", "row_hit_rate", "refresh_ns", "turnaround_ns"]


def fail(msg):
    print(f"lensvp report: {msg}", file=sys.stderr)
    sys.exit(2)


def load_json(path):
    """A results directory's JSON file; a damaged one is one line naming it."""
    try:
        with open(path) as f:
            return json.load(f)
    except ValueError as e:
        fail(f"'{path}' is not valid JSON ({' '.join(str(e).split())}): a damaged results directory")


def num(v):
    try:
        return float(v)
    except (TypeError, ValueError):
        return None


def png(fig):
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=90, bbox_inches="tight")
    plt.close(fig)
    return "data:image/png;base64," + base64.b64encode(buf.getvalue()).decode()


class Report:
    def __init__(self, out_dir):
        self.dir = out_dir
        with open(os.path.join(out_dir, "results.csv"), newline="") as f:
            reader = csv.DictReader(f)
            self.rows = list(reader)
            header = reader.fieldnames or []
        if not {"point", "part", "status"} <= set(header):
            fail(f"'{out_dir}/results.csv' is empty or not a sweep's results (no point, part, status columns): "
                 "run lensvp sweep again")
        for n, r in enumerate(self.rows, start=2):
            if None in r or None in r.values():
                fail(f"'{out_dir}/results.csv' line {n} has {'more' if None in r else 'fewer'} cells than the header "
                     "(a cut or damaged file): run lensvp sweep again")
        self.axes = load_json(os.path.join(out_dir, "plan.json"))["axes"]
        self.study = load_json(os.path.join(out_dir, "study.json"))
        self.ok = [r for r in self.rows if r["status"] == "ok"]
        self.sections = []

    def label(self, r, skip=()):
        vals = [f"{a}={r[a]}" for a in self.axes if r.get(a) not in (None, "") and a not in skip]
        if len(self.study.get("parts", [])) <= 1:  # one part: its name says nothing
            return " ".join(vals) or r["part"]
        return r["part"] + (" " + " ".join(vals) if vals else "")

    def parts(self):
        seen = []
        for r in self.ok:
            if r["part"] not in seen:
                seen.append(r["part"])
        return seen

    def varying(self, rows, axis):
        return len({r.get(axis) for r in rows if r.get(axis) not in (None, "")}) > 1

    def groups(self, rows, by_axes):
        """Rows grouped by every axis not in by_axes (one line in a plot each)."""
        out = {}
        for r in rows:
            key = self.label(r, skip=by_axes)
            out.setdefault(key, []).append(r)
        return out

    def table(self, rows, columns):
        cols = [c for c in columns if any(r.get(c) not in (None, "") for r in rows)]
        head = "".join(f"<th>{html.escape(c)}</th>" for c in cols)
        body = []
        for r in rows:
            cells = []
            for c in cols:
                v = r.get(c, "")
                n = num(v)
                text = (f"{n:.4g}" if n is not None and not v.isdigit() else v) if v else ""
                cells.append(f"<td>{html.escape(text)}</td>")
            body.append("<tr>" + "".join(cells) + "</tr>")
        return f"<table><tr>{head}</tr>{''.join(body)}</table>"

    def add(self, title, img, table_html, note=""):
        self.sections.append((title, img, table_html, note))

    # --- the plots -------------------------------------------------------------------
    def clock_vs_k(self):
        rows = [r for r in self.ok if num(r.get("k")) is not None and (num(r.get("min_clock_mhz")) or num(r.get("required_clock_mhz")))]
        if not rows or "k" not in self.axes or not self.varying(rows, "k"):
            return
        rows = [r for r in rows if r.get("k") not in (None, "")]
        fig, ax = plt.subplots(figsize=(7, 4))
        for name, g in self.groups(rows, ["k"]).items():
            g = sorted(g, key=lambda r: num(r["k"]))
            ks = [num(r["k"]) for r in g]
            line = ax.plot(ks, [num(r.get("required_clock_mhz")) for r in g], label=f"{name}: required_clock_mhz")[0]
            mins = [num(r.get("min_clock_mhz")) for r in g]
            if any(m is not None for m in mins):
                ax.plot(ks, mins, "o", color=line.get_color(), label=f"{name}: searched min clock")
        ax.axhline(25.175, color="grey", ls=":", lw=1)
        ax.set_xlabel("k")
        ax.set_ylabel("core clock, MHz")
        ax.set_title("Clock needed against k")
        ax.legend(fontsize=7)
        self.add("Clock needed against k, per interpolator", png(fig),
                 self.table(rows, ["part"] + self.axes + ["required_clock_mhz", "min_clock_mhz", "underruns_above", "underruns_below"]),
                 "Line: the model's required_clock_mhz; dots: the searched lowest clock without underruns "
                 "(bisection; confirmed above and below). Dotted: the 25.175 MHz VGA pixel clock.")

    def marked_bars(self, rows, value, value_label, mark, mark_label, mark_style, xlabel, title):
        # One bar a design, with a mark on each (what it needs, or what the display asks).
        fig, ax = plt.subplots(figsize=(7, 0.5 + 0.45 * len(rows)))
        names = [self.label(r) for r in rows]
        ax.barh(names, [num(r[value]) for r in rows], color="#4c72b0", label=value_label)
        ax.plot([num(r.get(mark)) for r in rows], names, mark_style, ms=17, mew=2, label=mark_label)
        ax.invert_yaxis()
        ax.set_xlabel(xlabel)
        ax.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.28), ncol=2, frameon=False)
        ax.set_title(title)
        return fig

    def min_clock(self):
        rows = [r for r in self.ok if num(r.get("min_clock_mhz")) is not None]
        if not rows or ("k" in self.axes and self.varying(rows, "k")):
            return
        fig = self.marked_bars(rows, "min_clock_mhz", "searched min clock", "required_clock_mhz", "required_clock_mhz",
                               "k|", "MHz", "Lowest core clock without underruns")
        self.add("Minimum clock per design", png(fig),
                 self.table(rows, ["part"] + self.axes + ["min_clock_mhz", "search_tolerance_mhz", "clock_above_mhz", "underruns_above",
                                                           "clock_below_mhz", "underruns_below", "required_clock_mhz"]))

    def fps_vs_clock(self):
        rows = [r for r in self.ok if num(r.get("output_fps")) is not None]
        if not rows or "clock_mhz" not in self.axes or not self.varying(rows, "clock_mhz"):
            return
        rows = [r for r in rows if r.get("clock_mhz") not in (None, "")]
        fig, ax = plt.subplots(figsize=(7, 4))
        for name, g in self.groups(rows, ["clock_mhz"]).items():
            g = sorted(g, key=lambda r: num(r["clock_mhz"]))
            ax.plot([num(r["clock_mhz"]) for r in g], [num(r["output_fps"]) for r in g], "o-", label=name)
        ax.set_xlabel("core clock, MHz")
        ax.set_ylabel("output fps (frames without underrun)")
        ax.set_title("Output frame rate against the clock")
        ax.legend(fontsize=7)
        self.add("Output fps against the clock", png(fig),
                 self.table(rows, ["part"] + self.axes + ["output_fps", "dac_fps", "underruns", "required_clock_mhz"]))

    def bars(self, title, column, ylabel, rows=None, transform=None, note="", extra_cols=()):
        rows = [r for r in (rows if rows is not None else self.ok) if num(r.get(column)) is not None]
        if not rows:
            return
        vals = [transform(r) if transform else num(r[column]) for r in rows]
        fig, ax = plt.subplots(figsize=(7, 0.5 + 0.4 * len(rows)))
        names = [self.label(r) for r in rows]
        ax.barh(names, vals, color="#55a868")
        ax.invert_yaxis()
        ax.set_xlabel(ylabel)
        ax.set_title(title)
        self.add(title, png(fig), self.table(rows, ["part"] + self.axes + [column] + list(extra_cols)), note)

    def memory(self):
        """A memory study (lensvp memory points): efficiency (achieved / peak) per pattern, one bar
        a preset, and the preset x pattern table of efficiency and GB/s."""
        rows = [r for r in self.ok if r.get("platform") == "memory" and num(r.get("efficiency")) is not None]
        if not rows:
            return
        patterns, presets = [], []
        for r in rows:
            if r["pattern"] not in patterns:
                patterns.append(r["pattern"])
            if r["preset"] not in presets:
                presets.append(r["preset"])
        by = {(r["preset"], r["pattern"]): r for r in rows}
        fig, ax = plt.subplots(figsize=(max(6, 1.2 * len(patterns) + 2), 4))
        width = 0.8 / max(1, len(presets))
        for i, preset in enumerate(presets):
            xs = [j + (i - (len(presets) - 1) / 2) * width for j in range(len(patterns))]
            ys = [100 * num(by[(preset, p)]["efficiency"]) if (preset, p) in by else 0 for p in patterns]
            ax.bar(xs, ys, width, label=preset)
        ax.set_xticks(range(len(patterns)))
        ax.set_xticklabels(patterns, rotation=20)
        ax.set_ylabel("efficiency (achieved / peak), %")
        ax.set_ylim(0, 100)
        ax.legend(fontsize=8)
        ax.set_title("DRAM efficiency per access pattern")
        head = "".join(f"<th>{html.escape(p)}</th>" for p in patterns)
        body = []
        for preset in presets:
            peak = next((num(by[(preset, p)].get("peak_gbps")) for p in patterns if (preset, p) in by), None)
            cells = []
            for p in patterns:
                r = by.get((preset, p))
                cells.append(f"<td>{100 * num(r['efficiency']):.1f} % ({num(r['achieved_gbps']):.2f} GB/s)</td>"
                             if r else "<td></td>")
            body.append(f"<tr><th>{html.escape(preset)}</th><td>{peak:.2f}</td>{''.join(cells)}</tr>")
        tab = f"<table><tr><th>preset</th><th>peak GB/s</th>{head}</tr>{''.join(body)}</table>"
        self.add("Efficiency per pattern", png(fig), tab,
                 "Efficiency is the bytes moved over the time they took, against the preset's peak (data rate x "
                 "width): refresh, row misses, turnaround and bank limits take the rest (models/dram/README.md).")

    def fps(self):
        rows = [r for r in self.ok if num(r.get("output_fps")) is not None]
        if not rows or ("clock_mhz" in self.axes and self.varying(rows, "clock_mhz")):
            return
        fig = self.marked_bars(rows, "output_fps", "output fps (no underrun)", "dac_fps", "display rate", "r|",
                               "frames per second", "Frames displayed without underrun")
        self.add("Output frame rate per design", png(fig),
                 self.table(rows, ["part"] + self.axes + ["clock_mhz", "output_fps", "dac_fps", "underruns", "required_clock_mhz"]),
                 "Red: the display's frame rate; a design holds it when its bar reaches the mark.")

    def reads_and_three_point(self):
        rows = [r for r in self.ok if num(r.get("framestore_reads_per_pixel")) is not None]
        if not rows:
            return
        if "k" in self.axes and self.varying(rows, "k"):
            rows = [r for r in rows if r.get("k") not in (None, "")]
            for col, title, yl in (("framestore_reads_per_pixel", "Frame-store reads per pixel", "reads / output pixel"),
                                   ("three_point", "Three-point fraction", "three-point pixels / output pixels")):
                fig, ax = plt.subplots(figsize=(7, 4))
                for name, g in self.groups(rows, ["k"]).items():
                    g = sorted(g, key=lambda r: num(r["k"]))
                    ys = [num(r["framestore_reads_per_pixel"]) if col != "three_point" else three_point(r) for r in g]
                    ax.plot([num(r["k"]) for r in g], ys, "o-", label=name)
                ax.set_xlabel("k")
                ax.set_ylabel(yl)
                ax.set_title(title)
                ax.legend(fontsize=7)
                self.add(title + " against k", png(fig),
                         self.table(rows, ["part"] + self.axes + ["framestore_reads_per_pixel", "three_point_pixels", "interpolator.output_pixels"]))
        else:
            self.bars("Frame-store reads per pixel", "framestore_reads_per_pixel", "reads / output pixel", rows,
                      note="four reads all four neighbours; the caches read about one a pixel.")
            self.bars("Three-point fraction", "three_point_pixels", "three-point pixels / output pixels", rows,
                      transform=three_point, extra_cols=["interpolator.output_pixels"],
                      note="Pixels the one-row cache estimates from three neighbours (planar).")

    def quality(self):
        self.bars("Quality of the displayed frames", "quality.psnr_db_mean", "mean PSNR against the float reference, dB",
                  extra_cols=["quality.psnr_db_worst", "quality.max_abs_error_worst", "quality.frames_measured"],
                  note="Each displayed frame against cv::remap on the exact mapping of the input frame it shows "
                       "(lensvp run --quality: quality: true in the study's options); torn frames lower the worst.")

    def banks(self):
        rows = [r for r in self.ok if num(r.get("bank_utilisation.0")) is not None]
        if not rows:
            return
        fig, ax = plt.subplots(figsize=(7, 0.5 + 0.45 * len(rows)))
        names = [self.label(r) for r in rows]
        y = range(len(rows))
        ax.barh([i - 0.2 for i in y], [num(r["bank_utilisation.0"]) for r in rows], height=0.4, label="bank 0")
        ax.barh([i + 0.2 for i in y], [num(r.get("bank_utilisation.1")) or 0 for r in rows], height=0.4, label="bank 1")
        ax.set_yticks(list(y))
        ax.set_yticklabels(names)
        ax.axvline(1.0, color="red", lw=1)
        ax.invert_yaxis()
        ax.set_xlabel("booked SRAM cycles / elapsed core cycles")
        ax.legend(fontsize=7)
        ax.set_title("Frame-store bank utilisation")
        self.add("Bank utilisation", png(fig),
                 self.table(rows, ["part"] + self.axes + ["bank_utilisation.0", "bank_utilisation.1", "bank_conflicts"]),
                 "Above 1 (red) a bank's single port is oversubscribed.")

    def bram(self):
        rows = [r for r in self.ok if num(r.get("bram_blocks.total")) is not None]
        if not rows:
            return
        # One bar a distinct design (block RAMs do not depend on clock or frame rate).
        seen, uniq = set(), []
        for r in rows:
            key = (r["platform"], r.get("interp"), r.get("bram_blocks.total"), r.get("bram_blocks.device"))
            if key not in seen:
                seen.add(key)
                uniq.append(r)
        fig, ax = plt.subplots(figsize=(7, 0.6 + 0.45 * len(uniq)))
        names = [f"{r['platform']}" + (f" {r['interp']}" if r.get("interp") else "") for r in uniq]
        ax.barh(names, [num(r["bram_blocks.total"]) for r in uniq], color="#8172b2", label="the design's block RAMs")
        ax.plot([num(r["bram_blocks.device"]) for r in uniq], names, "r|", ms=18, mew=2, label="the device's")
        ax.invert_yaxis()
        ax.set_xscale("log")
        ax.set_xlabel("18-Kbit / 4-Kbit block RAMs (log)")
        ax.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.28), ncol=2, frameon=False)
        ax.set_title("Block RAMs per design against the device")
        cols = ["platform", "interp", "bram_blocks.correction", "bram_blocks.interpolation", "bram_blocks.line_buffer",
                "bram_blocks.mesh", "bram_blocks.fir_bank", "bram_blocks.total", "bram_blocks.device", "bram_blocks.fits_device",
                "bram_blocks.paper_table1.total", "bram_blocks.paper_configuration.total"]
        self.add("Block RAMs", png(fig), self.table(uniq, cols),
                 "rc100: Spartan-II 4-Kbit blocks (the paper's decoder/VGA and keyboard blocks counted in fits_device); "
                 "hd720: Virtex-II 18-Kbit blocks. paper_*: the papers' own tables, costed the same way.")

    def images(self, lensvp):
        rc = [r for r in self.ok if r["platform"] == "rc100"]
        if not rc or not lensvp or not os.access(lensvp, os.X_OK):
            return
        r = rc[0]
        k = num(r.get("k")) or 0.3
        interp = r.get("interp") or "cache1"
        with tempfile.TemporaryDirectory() as tmp:
            before, after = os.path.join(tmp, "before.png"), os.path.join(tmp, "after.png")
            for out, kk in ((before, 0.0), (after, k)):
                proc = subprocess.run([lensvp, "correct", "@pattern", out, "--k", repr(kk), "--interp", interp, "--json"],
                                      stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
                if proc.returncode != 0:
                    return
            imgs = []
            for p in (before, after):
                with open(p, "rb") as f:
                    imgs.append("data:image/png;base64," + base64.b64encode(f.read()).decode())
        self.sections.append(("One frame before and after correction",
                              None, f"<div class='pair'><figure><img src='{imgs[0]}'><figcaption>before: the built-in test pattern"
                              f"</figcaption></figure><figure><img src='{imgs[1]}'><figcaption>after: corrected with k = {k:g}, "
                              f"{html.escape(interp)} (bit-accurate core, <code>lensvp correct</code>)</figcaption></figure></div>", ""))

    def write(self, path, lensvp):
        self.memory()
        self.min_clock()
        self.clock_vs_k()
        self.fps_vs_clock()
        self.fps()
        self.reads_and_three_point()
        self.quality()
        self.banks()
        self.bram()
        self.images(lensvp)
        failed = [r for r in self.rows if r["status"] != "ok"]
        title = f"lensvp study: {self.study['name']}"
        parts = []
        parts.append(f"<h1>{html.escape(title)}</h1>")
        if self.study.get("description"):
            parts.append(f"<p>{html.escape(self.study['description'])}</p>")
        parts.append(f"<p>{len(self.rows)} points, {len(self.ok)} done, {len(failed)} failed. "
                     f"Study file: <code>{html.escape(self.study.get('study_file', ''))}</code>; "
                     f"results: <code>{html.escape(os.path.join(self.dir, 'results.csv'))}</code>.</p>")
        if failed:
            parts.append("<h2>Failed points</h2>" + self.table(failed, ["point", "part"] + self.axes + ["status", "error"]))
        for title, img, tab, note in self.sections:
            parts.append(f"<section><h2>{html.escape(title)}</h2><div class='row'>")
            if img:
                parts.append(f"<img class='plot' src='{img}' alt='{html.escape(title)}'>")
            parts.append(f"<div class='tab'>{tab}")
            if note:
                parts.append(f"<p class='note'>{html.escape(note)}</p>")
            parts.append("</div></div></section>")
        for part in self.parts():
            rows = [r for r in self.ok if r["part"] == part]
            parts.append(f"<section><h2>All points: {html.escape(part)}</h2>"
                         + self.table(rows, ["point"] + self.axes + KEY_COLUMNS) + "</section>")
        page = ("<!DOCTYPE html><html><head><meta charset='utf-8'><title>" + html.escape(title) + "</title><style>"
                "body{font-family:sans-serif;margin:1.5em;color:#222}"
                "table{border-collapse:collapse;font-size:12px;margin:.3em 0}"
                "td,th{border:1px solid #ccc;padding:2px 6px;text-align:right}th{background:#eee}"
                ".row{display:flex;flex-wrap:wrap;gap:1.5em;align-items:flex-start}.plot{max-width:640px}"
                ".note{font-size:12px;color:#555;max-width:40em}.pair{display:flex;gap:1em}"
                ".pair img{width:400px}figure{margin:0}figcaption{font-size:12px}"
                "section{border-top:1px solid #ddd;margin-top:1em}</style></head><body>"
                + "\n".join(parts) + "</body></html>\n")
        write_whole(path, page)


def three_point(r):
    n, px = num(r.get("three_point_pixels")), num(r.get("interpolator.output_pixels"))
    return n / px if n is not None and px else None


def main(argv):
    ap = argparse.ArgumentParser(prog="lensvp report", description="HTML report of a sweep's results")
    ap.add_argument("dir", help="a sweep's output directory (holds results.csv)")
    ap.add_argument("--out", help="HTML file to write (default: DIR/report.html)")
    ap.add_argument("--force", action="store_true", help="overwrite --out when it is not the sweep's own report")
    ap.add_argument("--lensvp", default=os.environ.get("LENSVP", ""), help="lensvp binary for the before/after images")
    try:
        a = ap.parse_args(argv)
    except SystemExit as e:
        sys.exit(0 if e.code == 0 else 2)
    for need in ("results.csv", "plan.json", "study.json"):
        if not os.path.exists(os.path.join(a.dir, need)):
            fail(f"'{a.dir}' is not a sweep's output directory (no {need}; run lensvp sweep first)")
    out = a.out or os.path.join(a.dir, "report.html")
    if a.out and os.path.exists(out) and not a.force:
        fail(f"'{out}' exists; pass --force to overwrite it")
    r = Report(os.path.abspath(a.dir))
    # The binary for the before/after images: --lensvp ($LENSVP), else this tree's build/lensvp —
    # never the path a results directory names (opening a colleague's results must not run
    # a program of their choosing).
    lensvp = a.lensvp or os.path.join(os.path.dirname(os.path.dirname(HERE)), "build", "lensvp")
    try:
        r.write(out, lensvp)
    except OSError as e:
        fail(f"cannot write '{out}': {e.strerror or e}")
    print(out)


if __name__ == "__main__":
    try:
        main(sys.argv[1:])
    except KeyboardInterrupt:
        print("lensvp report: interrupted (SIGINT)", file=sys.stderr)
        sys.exit(130)
    except OSError as e:
        fail(f"'{e.filename}': {e.strerror or e}" if e.filename else str(e))
    except (ValueError, KeyError, csv.Error) as e:  # a damaged plan.json, study.json or stats file
        fail(f"a damaged file in the results directory ({type(e).__name__}: {' '.join(str(e).split())})")
