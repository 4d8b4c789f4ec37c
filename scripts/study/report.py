"""lensvp report DIR [--out FILE] [--force] [--lensvp BINARY] [--png PNGDIR]

One self-contained HTML page of a sweep's results in DIR (results.csv, the points' JSON): the
plots the study names (`plots:`; without it, plots derived from its axes), a Pareto view of the
designs (`pareto:`), views inside the runs that recorded their line series (`series: true`), the
tables beside them and every point's key figures.  The plots are interactive (plotly.js, embedded
once in the page: hover values, zoom, series toggled from the legend) and the page opens offline
(no link out); its tables sort by a click on a column.  --png PNGDIR also writes every plot as a
PNG (matplotlib) for papers.  Default FILE: DIR/report.html.
"""

import argparse
import base64
import csv
import html
import json
import math
import os
import re
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
from whole_file import write_whole  # noqa: E402
import plots as P  # noqa: E402

KEY_COLUMNS = ["output_fps", "dac_fps", "underruns", "framestore_reads_per_pixel", "three_point_pixels",
               "bank_utilisation.0", "bank_utilisation.1", "clock_mhz", "required_clock_mhz",
               "min_clock_mhz", "search_param", "search_value", "search_confirmed",
               "bram_blocks.total", "bram_blocks.needed", "bram_blocks.device", "bram_blocks.fits_device",
               "multipliers.total", "multipliers.device", "quality.psnr_db_mean",
               # memory points (lensvp memory)
               "peak_gbps", "achieved_gbps", "efficiency", "row_hit_rate", "refresh_ns", "turnaround_ns"]
# The palette both renderers use (a series keeps its colour in every facet and in the PNG)
PALETTE = ["#4c72b0", "#dd8452", "#55a868", "#c44e52", "#8172b3", "#937860", "#da8bc3", "#8c8c8c", "#ccb974",
           "#64b5cd"]
BRAM_PARTS = ["bram_blocks.correction", "bram_blocks.interpolation", "bram_blocks.output_fifo", "bram_blocks.line_buffer",
              "bram_blocks.mesh", "bram_blocks.fir_bank", "bram_blocks.fixed"]
MAX_SERIES_POINTS = 12  # points drawn inside a run (the first ones that recorded a series)
AVG = 8  # lines the frame-store traffic is averaged over
num = P.num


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


def fmt(v):
    if isinstance(v, float):
        return f"{v:.4g}" if abs(v) < 1e6 else f"{v:.6g}"
    return str(v)


_PARAMS = {}


def param_labels(lensvp):
    """{name: [name, unit]} from `lensvp params --all --json` of the report's own binary (asked
    once a report; nothing when there is none)."""
    if lensvp in _PARAMS:
        return _PARAMS[lensvp]
    labels = {}
    if lensvp and os.access(lensvp, os.X_OK):
        try:
            p = subprocess.run([lensvp, "params", "--all", "--json"], capture_output=True, text=True, timeout=30)
            if p.returncode == 0:
                labels = P.param_labels(json.loads(p.stdout).get("boards", []))
        except (OSError, ValueError, subprocess.TimeoutExpired):
            pass
    _PARAMS[lensvp] = labels
    return labels


class Report:
    def __init__(self, out_dir, lensvp):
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
        self.header = set(header)
        self.axes = load_json(os.path.join(out_dir, "plan.json"))["axes"]
        self.study = load_json(os.path.join(out_dir, "study.json"))
        self.ok = [r for r in self.rows if r["status"] == "ok"]
        self.labels = dict(param_labels(lensvp))
        self.labels.update({k: list(v) for k, v in P.STAT_LABELS.items()})
        for r in self.rows:
            self.derive(r)
        self.header |= P.DERIVED
        self.sections = []  # (id, title, [blocks]) ; a block: ('plot', fig) | ('html', text)
        self.figures = []  # every plot drawn: (slug, fig) for --png
        self.lensvp = lensvp

    # --- names ---------------------------------------------------------------------------
    def name_unit(self, col):
        lab = self.labels.get(col)
        if lab:
            return lab[0], lab[1]
        return col, ""

    def title_of(self, col):
        n, u = self.name_unit(col)
        return f"{n} ({u})" if u else n

    def part_axes(self, part):
        for p in self.study.get("parts", []):
            if p.get("name") == part:
                return [a for a in p.get("axes", {}) if len(p["axes"][a]) > 1]
        return [a for a in self.axes]

    def label(self, r, skip=()):
        vals = [f"{a}={r[a]}" for a in self.part_axes(r["part"]) if r.get(a) not in (None, "") and a not in skip]
        if len(self.study.get("parts", [])) <= 1:  # one part: its name says nothing
            return " ".join(vals) or r["part"]
        return r["part"] + (" " + " ".join(vals) if vals else "")

    def derive(self, r):
        """The columns the report adds: design, three_point_fraction, bram_blocks.needed/fixed."""
        r["design"] = self.label(r)
        n, px = num(r.get("three_point_pixels")), num(r.get("interpolator.output_pixels"))
        r["three_point_fraction"] = repr(n / px) if n is not None and px else ""
        total = num(r.get("bram_blocks.total"))
        if total is not None:
            # What the device must hold: the design's blocks and the board's own (rc100: the
            # decoder/VGA's and keyboard's 5, counted in fits_device); fits_reason says the sum.
            m = re.search(r"(\d+) block RAMs needed", r.get("fits_reason", "") or "")
            fixed = sum(num(r.get(c)) or 0 for c in ("bram_blocks.paper_table1.video_decoder_vga",
                                                       "bram_blocks.paper_table1.keyboard"))
            needed = float(m.group(1)) if m else total + fixed
            r["bram_blocks.needed"] = fmt_int(needed)
            r["bram_blocks.fixed"] = fmt_int(needed - total)
        else:
            r["bram_blocks.needed"] = r["bram_blocks.fixed"] = ""

    # --- tables ---------------------------------------------------------------------------
    def table(self, rows, columns, cls=""):
        cols = []
        for c in columns:
            if c not in cols and any(r.get(c) not in (None, "") for r in rows):
                cols.append(c)
        head = "".join(f"<th title='{html.escape(self.title_of(c))}'>{html.escape(c)}</th>" for c in cols)
        body = []
        for r in rows:
            cells = []
            for c in cols:
                v = r.get(c, "") or ""
                n = num(v)
                text = fmt(n) if n is not None and not v.lstrip("-").isdigit() else v
                cells.append(f"<td>{html.escape(text)}</td>")
            body.append("<tr>" + "".join(cells) + "</tr>")
        return (f"<div class='tab'><table class='sortable {cls}'><thead><tr>{head}</tr></thead>"
                f"<tbody>{''.join(body)}</tbody></table></div>")

    def add(self, title, blocks):
        sid = "s%d" % len(self.sections)
        self.sections.append((sid, title, blocks))

    # --- a plot spec to a figure (or sentences) -------------------------------------------
    def build(self, spec, rows, title=None, user=False):
        """Returns (fig or None, [sentences], table html)."""
        x, ys = spec["x"], list(spec["y"]) if isinstance(spec["y"], list) else [spec["y"]]
        if spec.get("part"):
            rows = [r for r in rows if r["part"] in spec["part"]]
        ref = spec.get("ref")
        needed = [x] + ys + [c for c in (spec.get("series"), spec.get("facet")) if c] + \
                 ([ref["column"]] if ref and ref.get("column") else [])
        title = title or spec.get("title") or self.default_title(ys, x)
        absent = [y for y in ys if y not in self.header]
        ys = [y for y in ys if y in self.header]
        missing = [c for c in needed if c not in self.header and c not in absent] or ([] if ys else absent)
        if missing:
            return None, ([f"{title}: results.csv has no column '{missing[0]}' (no point wrote that stat)"]
                          if user else []), ""
        if spec.get("nonzero"):
            rows = [r for r in rows if num(r.get(spec["nonzero"]))]
        rows = [r for r in rows if r.get(x) not in (None, "") and any(num(r.get(y)) is not None for y in ys)]
        if not rows:
            return None, ([f"{title}: no point has both {x} and {', '.join(ys)}"] if user else []), ""
        numeric_x = x != "design" and all(num(r[x]) is not None for r in rows)
        kind = spec.get("kind") or ("line" if numeric_x else "bar")
        sentences = []
        if not spec.get("stack"):
            keep = []
            for y in ys:
                vals = {num(r.get(y)) for r in rows if num(r.get(y)) is not None}
                if len(vals) == 1 and len(rows) > 1:
                    n, u = self.name_unit(y)
                    v = vals.pop()
                    what = ""
                    if ref and ref.get("column"):
                        rv = sorted({num(r.get(ref["column"])) for r in rows if num(r.get(ref["column"])) is not None})
                        if len(rv) == 1:
                            lab = ref.get("label") or self.name_unit(ref["column"])[0]
                            near = abs(v - rv[0]) <= 1e-4 * max(1.0, abs(rv[0]))  # (59.9401 is at 59.94)
                            what = f"; {lab}: {fmt(rv[0])}" + (" (at it)" if near else " (above it)" if v > rv[0]
                                                                else " (below it)")
                    elif ref:
                        what = f"; {ref.get('label')}: {fmt(ref['value'])}"
                    sentences.append(f"{n} is {fmt(v)}{' ' + u if u else ''} at every point ({len(rows)} points{what})")
                else:
                    keep.append(y)
            ys = keep
            if not ys:
                return None, sentences, ""
        if spec.get("distinct"):
            rows = self.distinct(rows, ys + ([ref["column"]] if ref and ref.get("column") else []), spec.get("facet"))
        facets = []
        fcol = spec.get("facet")
        fvals = []
        for r in rows:
            v = r.get(fcol, "") if fcol else None
            if v not in fvals:
                fvals.append(v)
        series = spec.get("series")
        for fv in fvals:
            frows = [r for r in rows if fcol is None or r.get(fcol, "") == fv]
            if numeric_x and kind != "bar":
                frows = sorted(frows, key=lambda r: num(r[x]))
            traces = []
            groups = {}
            for r in frows:
                groups.setdefault(r.get(series, "") if series else None, []).append(r)
            for sv, g in groups.items():
                for yi, y in enumerate(ys):
                    pts = [(num(r[x]) if numeric_x else r[x], num(r.get(y)), r["design"]) for r in g
                           if num(r.get(y)) is not None]
                    if not pts or (spec.get("stack") and not any(p[1] for p in pts)):
                        continue  # (a stacked part that is 0 everywhere: not in the legend)
                    name = (sv if series.startswith("label_") else f"{series}={sv}") if series else ""
                    if len(ys) > 1 or not series:
                        name = (name + ": " if name else "") + self.name_unit(y)[0]
                    traces.append({"name": name, "x": [p[0] for p in pts], "y": [p[1] for p in pts],
                                   "text": [p[2] for p in pts], "kind": kind,
                                   "group": name if kind == "bar" or not series else f"{series}={sv}",
                                   "style": 0 if kind == "bar" or not series else yi})
            hlines = []
            if ref:
                if "value" in ref:
                    hlines.append((ref["value"], ref.get("label") or fmt(ref["value"])))
                else:
                    rc = ref["column"]
                    vals = [num(r.get(rc)) for r in frows if num(r.get(rc)) is not None]
                    lab = ref.get("label") or self.name_unit(rc)[0]
                    if vals and len(set(vals)) == 1:
                        hlines.append((vals[0], f"{lab}: {fmt(vals[0])}"))
                    elif vals:
                        drawn = []
                        for sv, g in groups.items():
                            pts = [(num(r[x]) if numeric_x else r[x], num(r.get(rc)), r["design"]) for r in g
                                   if num(r.get(rc)) is not None]
                            if [p[:2] for p in pts] in drawn:
                                continue  # the same line for another series
                            drawn.append([p[:2] for p in pts])
                            traces.append({"name": lab + (f" ({sv})" if series and len(groups) > 1 and len(drawn) > 1
                                                          else ""), "group": lab, "style": 2,
                                           "x": [p[0] for p in pts], "y": [p[1] for p in pts],
                                           "text": [p[2] for p in pts], "kind": "line" if kind != "bar" else "mark",
                                           "dash": True})
            ftitle = (f"{fcol}={fv}" if fcol else None)
            if fcol == "search_param":  # one facet a searched parameter: its name and unit
                ftitle = self.title_of(fv)
            facets.append({"title": ftitle, "traces": traces, "hlines": hlines})
        units = {self.name_unit(y)[1] for y in ys}
        if len(ys) == 1:
            ylabel = self.title_of(ys[0])
        elif len(units) == 1 and units != {""}:
            ylabel = units.pop()
        else:
            ylabel = ", ".join(self.title_of(y) for y in ys)
        fig = {"title": title, "xlabel": self.title_of(x) if x != "design" else "", "ylabel": ylabel,
               "log_x": spec.get("log_x", False), "log_y": spec.get("log_y", False),
               "barmode": "stack" if spec.get("stack") else "group", "facets": facets,
               "categorical": not numeric_x or kind == "bar"}
        refc = [ref["column"]] if ref and ref.get("column") else []
        if spec.get("distinct"):
            cols = ["design"] + ys + refc
        else:
            cols = (["part"] if len(self.study.get("parts", [])) > 1 else []) + \
                   [a for a in self.axes if any(r.get(a) not in (None, "") for r in rows) and a != x]
            cols = ([x] if x != "design" else []) + (cols or ["design"]) + ys + refc
        if absent and user:
            sentences.append(f"{title}: results.csv has no column '{absent[0]}' (no point wrote that stat)")
        return fig, sentences, self.table(rows, cols)

    def distinct(self, rows, cols, facet):
        """One row a distinct result: the points giving the same values share it, labelled by what
        they have in common."""
        groups = {}
        for r in rows:
            groups.setdefault((r.get(facet) if facet else None, r["platform"]) + tuple(r.get(c, "") for c in cols),
                              []).append(r)
        out = []
        for g in groups.values():
            r = dict(g[0])
            if len(g) > 1:
                parts = {x["part"] for x in g}
                common = [f"{a}={r[a]}" for a in self.axes if r.get(a) not in (None, "") and all(x.get(a) == r[a] for x in g)
                          and len({x.get(a) for x in rows}) > 1]
                head = r["part"] if len(parts) == 1 and len(self.study.get("parts", [])) > 1 else \
                    (r["platform"] if not common else "")
                r["design"] = " ".join([h for h in [head] if h] + common) + f" ({len(g)} points)"
            out.append(r)
        return out

    def default_title(self, ys, x):
        y = ys[0]
        metric = TITLES.get(y, (self.name_unit(y)[0][:1].upper() + self.name_unit(y)[0][1:],) * 2)
        if x == "design":
            return f"{metric[1]} per design"
        return f"{metric[0]} against {AXIS_TITLES.get(x, self.name_unit(x)[0])}"

    def draw(self, spec, rows, title=None, note=None, user=False, extra_html=""):
        fig, sentences, tab = self.build(spec, rows, title, user)
        if fig is None and not sentences:
            return
        t = title or spec.get("title") or (fig["title"] if fig else self.default_title(spec["y"], spec["x"]))
        blocks = []
        for s in sentences:
            blocks.append(("html", f"<p class='constant'>{html.escape(s)}.</p>"))
        if fig:
            blocks.append(("plot", fig))
            self.figures.append((slug(t), fig))
        blocks.append(("html", tab + extra_html))
        if note or spec.get("note"):
            blocks.append(("html", f"<p class='note'>{html.escape(note or spec.get('note'))}</p>"))
        self.add(t, blocks)

    # --- the defaults derived from the axes -------------------------------------------------
    def default_plots(self):
        """The plots a study without `plots:` gets: a numeric axis (k, clock_mhz, ...) gives lines
        of the key figures against it, one a value of the other axes; a part without one gives one
        bar a design; block RAMs and multipliers one bar a distinct design, against the device."""
        specs = []
        by_x = {}
        for p in self.study.get("parts", []) or [{"name": r["part"], "axes": {}} for r in self.ok[:1]]:
            num_axes = [a for a, vs in p.get("axes", {}).items() if len(vs) > 1 and
                        all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in vs)]
            num_axes.sort(key=lambda a: (a not in PREFERRED_X, PREFERRED_X.index(a) if a in PREFERRED_X else 0))
            by_x.setdefault(num_axes[0] if num_axes else "design", []).append(p["name"])
        memory = [r for r in self.ok if r.get("platform") == "memory"]
        if memory and {"pattern", "preset"} <= set(self.axes):
            specs.append(({"x": "pattern", "y": ["efficiency"], "series": "preset", "kind": "bar"},
                          "Efficiency per pattern", MEMORY_NOTE, self.memory_table(memory)))
            specs.append(({"x": "pattern", "y": ["achieved_gbps"], "series": "preset", "kind": "bar"},
                          "Achieved bandwidth per pattern", None, ""))
        for x, parts in by_x.items():
            rows = [r for r in self.ok if r["part"] in parts]
            others = [a for a in self.axes if a != x and len({r.get(a) for r in rows if r.get(a) not in (None, "")}) > 1]
            series = None
            if x != "design":
                if len(others) == 1:
                    series = others[0]
                elif len(others) > 1 or len(parts) > 1:
                    series = "label_" + x  # the design without the x axis
                    for r in rows:
                        r[series] = self.label(r, skip=(x,))
                    self.header.add(series)
                    self.labels[series] = ["design", ""]
            base = {"x": x, "part": parts, "series": series}
            search = any(num(r.get("min_clock_mhz")) is not None for r in rows)
            for ys, ref, note in DEFAULT_METRICS:
                if ys[0] == "min_clock_mhz" and not search:
                    ys, note = ["required_clock_mhz"], "The clock the model needs to keep up (required_clock_mhz)."
                spec = dict(base, y=ys, ref=ref)
                if x == "design":
                    spec["kind"] = "bar"
                specs.append((spec, None, note, ""))
        searched = [r for r in self.ok if r.get("search_param") not in (None, "", "clock_mhz", "clock.core_mhz")
                    and num(r.get("search_value")) is not None]
        if searched:
            params = list(dict.fromkeys(r["search_param"] for r in searched))
            if len(params) == 1:
                n, u = self.name_unit(params[0])
                goal = searched[0].get("search_goal", "min")
                self.labels["search_value"] = [f"{'smallest' if goal == 'min' else 'largest'} {n} found", u]
            specs.append(({"x": "design", "y": ["search_value"], "kind": "bar", "part": None,
                           "facet": "search_param" if len(params) > 1 else None},
                          "What the searches found", "Each point's search: the value found holds (search_holds), "
                          "one step beyond it (search_beyond) does not; search_confirmed says both were run.",
                          ""))
        for ys, ref, title, note in DISTINCT_METRICS:
            spec = {"x": "design", "y": ys, "kind": "bar", "stack": ys == BRAM_PARTS, "distinct": True,
                    "nonzero": ref["column"],
                    "facet": "platform" if len({r["platform"] for r in self.ok}) > 1 else None, "ref": ref}
            specs.append((spec, title, note, ""))
        return specs

    def memory_table(self, rows):
        patterns, presets = [], []
        for r in rows:
            if r["pattern"] not in patterns:
                patterns.append(r["pattern"])
            if r["preset"] not in presets:
                presets.append(r["preset"])
        by = {(r["preset"], r["pattern"]): r for r in rows}
        head = "".join(f"<th>{html.escape(p)}</th>" for p in patterns)
        body = []
        for preset in presets:
            peak = next((num(by[(preset, p)].get("peak_gbps")) for p in patterns if (preset, p) in by), None)
            cells = []
            for p in patterns:
                r = by.get((preset, p))
                ok = r and num(r.get("efficiency")) is not None and num(r.get("achieved_gbps")) is not None
                cells.append(f"<td>{100 * num(r['efficiency']):.1f} % ({num(r['achieved_gbps']):.2f} GB/s)</td>"
                             if ok else "<td></td>")
            body.append(f"<tr><th>{html.escape(preset)}</th><td>{fmt(peak) if peak is not None else ''}</td>"
                        f"{''.join(cells)}</tr>")
        return (f"<div class='tab'><table class='sortable'><thead><tr><th>preset</th><th>peak GB/s</th>{head}</tr>"
                f"</thead><tbody>{''.join(body)}</tbody></table></div>")

    # --- the Pareto view ------------------------------------------------------------------
    def pareto(self):
        spec = self.study.get("pareto")
        if spec is False:
            return
        if spec:
            self.pareto_view(spec["objectives"], self.ok, spec.get("title") or "Pareto view", user=True)
            return
        # Default: per platform, over the figures that vary of minimum clock, block RAMs,
        # multipliers, PSNR (designs of different boards are not alternatives to each other).
        for platform in dict.fromkeys(r["platform"] for r in self.ok):
            rows = [r for r in self.ok if r["platform"] == platform]
            objs = []
            gen = {(r.get("search_param"), r.get("search_goal")) for r in rows if num(r.get("search_value")) is not None
                   and r.get("search_param") not in ("clock_mhz", "clock.core_mhz")}
            if len(gen) == 1:
                param, goal = gen.pop()
                if len({num(r.get("search_value")) for r in rows if num(r.get("search_value")) is not None}) > 1:
                    objs.append(["search_value", goal if goal in ("min", "max") else "min"])
            for col, goal in DEFAULT_OBJECTIVES:
                vals = {num(r.get(col)) for r in rows if num(r.get(col)) is not None}
                if len(vals) > 1 and not (col == "required_clock_mhz" and any(c == "min_clock_mhz" for c, _ in objs)):
                    objs.append([col, goal])
            if len(objs) >= 2:
                self.pareto_view(objs[:3], rows, "Pareto view" + (f": {platform}" if len(
                    {r["platform"] for r in self.ok}) > 1 else ""))

    def pareto_view(self, objectives, rows, title, user=False):
        front, considered = P.non_dominated(rows, objectives)
        if not considered:
            if user:
                self.add(title, [("html", "<p class='constant'>No point has a number for every objective ("
                                  + html.escape(", ".join(c for c, _ in objectives)) + ").</p>")])
            return
        ids = {r["point"] for r in front}
        pairs = [(0, 1)] if len(objectives) == 2 else [(0, 1), (0, 2), (1, 2)]
        facets = []
        for i, j in pairs:
            (cx, _), (cy, _) = objectives[i], objectives[j]
            traces = []
            for name, sel in (("dominated", [r for r in considered if r["point"] not in ids]),
                              ("non-dominated", [r for r in considered if r["point"] in ids])):
                if sel:
                    traces.append({"name": name, "x": [num(r[cx]) for r in sel], "y": [num(r[cy]) for r in sel],
                                   "text": [r["design"] for r in sel], "kind": "scatter",
                                   "marker": 13 if name == "non-dominated" else 8,
                                   "color": "#c44e52" if name == "non-dominated" else "#9aa6b2"})
            facets.append({"title": None, "traces": traces, "hlines": [], "xlabel": self.title_of(cx),
                           "ylabel": self.title_of(cy)})
        fig = {"title": title, "xlabel": facets[0]["xlabel"], "ylabel": facets[0]["ylabel"], "log_x": False,
               "log_y": False, "barmode": "group", "facets": facets, "categorical": False}
        self.figures.append((slug(title), fig))
        goals = "; ".join(f"{self.title_of(c)}: {'lowest' if g == 'min' else 'highest'}" for c, g in objectives)
        # One row a distinct set of objectives (the designs that tie share it, every point named)
        cols = [c for c, _ in objectives]
        front_rows = []
        for g in self.tied(front, cols):
            r = dict(self.distinct(g, cols, None)[0]) if len(g) > 1 else dict(g[0])
            r["points"] = " ".join(x["point"] for x in g)
            front_rows.append(r)
        front_rows.sort(key=lambda r: num(r[cols[0]]) * (1 if objectives[0][1] == "min" else -1))
        note = (f"{len(front)} of {len(considered)} points are non-dominated (red: no other design is at least as "
                f"good in every objective and better in one), {len(front_rows)} distinct results. Objectives: {goals}.")
        if len(considered) < len(rows):
            note += f" {len(rows) - len(considered)} points without every objective take no part."
        self.add(title, [("plot", fig),
                         ("html", "<div class='tab'><h3>The non-dominated designs</h3>" +
                          self.table(front_rows, ["design"] + cols + ["points"], cls="pareto") + "</div>"),
                         ("html", f"<p class='note'>{html.escape(note)}</p>")])

    @staticmethod
    def tied(rows, cols):
        groups = {}
        for r in rows:
            groups.setdefault(tuple(num(r.get(c)) for c in cols), []).append(r)
        return list(groups.values())

    # --- inside the runs ------------------------------------------------------------------
    def inside_runs(self):
        have = [r for r in self.ok if os.path.isfile(os.path.join(self.dir, "points", r["point"], "series.csv"))]
        if not have:
            return
        shown = have[:MAX_SERIES_POINTS]
        data = []
        for r in shown:
            path = os.path.join(self.dir, "points", r["point"], "series.csv")
            with open(path, newline="") as f:
                rd = csv.DictReader(f)
                cols = {}
                for line in rd:
                    if None in line:
                        fail(f"'{path}' has a row with more cells than its header (a damaged series file)")
                    for k, v in line.items():
                        cols.setdefault(k, []).append(num(v))
            if cols.get("deadline_us"):
                data.append((r, cols))
        if not data:
            return
        more = (f" (the first {len(shown)} of the {len(have)} points that recorded one)" if len(have) > len(shown)
                else "")
        intro = ("<p class='note'>From each point's line series (<code>series: true</code>: "
                 f"<code>points/ID/series.csv</code>, <code>lensvp run --series</code>){html.escape(more)}; "
                 "one small plot a point, time in ms of simulated time.</p>")

        def facet(r, traces, hlines=(), vlines=()):
            return {"title": r["design"], "traces": traces, "hlines": list(hlines), "vlines": list(vlines)}

        def ms(cols):
            return [t / 1000 if t is not None else None for t in cols["deadline_us"]]

        # Slack per line
        facets = []
        for r, cols in data:
            s = [v for v in cols.get("slack_clocks", []) if v is not None]
            if not s:
                continue
            lo, hi = min(s), max(s)
            nb = 40
            const = ""
            if hi - lo < 1e-3 * max(1.0, abs(hi)):  # the same slack every line: one bar
                w = max(0.5, 0.05 * abs(hi))
                xs, counts = [(lo + hi) / 2], [len(s)]
                const = f" (every line: {fmt(xs[0])})"
            else:
                w = (hi - lo) / nb
                counts = [0] * nb
                for v in s:
                    counts[min(nb - 1, int((v - lo) / w))] += 1
                xs = [lo + (i + 0.5) * w for i in range(nb)]
            keep = [(x, c) for x, c in zip(xs, counts) if c]
            facets.append(facet(r, [{"name": "lines", "x": [k[0] for k in keep], "y": [k[1] for k in keep],
                                     "kind": "hist", "width": w, "color": PALETTE[0],
                                     "text": [f"{c} lines" for _, c in keep]}],
                                vlines=[(0.0, "late below 0")] if lo < 0 else []))
            facets[-1]["title"] += const
        blocks = [("html", intro)]

        def add_run_view(name, title, xlabel, ylabel, facets, barmode="group"):
            """One figure of the runs' series, a facet a point, under its sub-heading (--png: NAME.png)."""
            blocks.append(("html", f"<h3 class='sub'>{html.escape(title)}</h3>"))
            fig = {"title": title, "xlabel": xlabel, "ylabel": ylabel, "wide": True, "log_x": False, "log_y": False,
                   "barmode": barmode, "facets": facets, "categorical": False}
            blocks.append(("plot", fig))
            self.figures.append((name, fig))

        if facets:
            add_run_view("slack_per_line", "Slack per line", "slack (clocks)", "lines", facets, "overlay")
            blocks.append(("html", "<p class='note'>Each line's smallest slack (display time less ready time over "
                                   "its pixels, in clocks of the core clock): below 0 (red) the line has late pixels."
                                   "</p>"))
        # FIFO occupancy: the fewest and most pixels each line held
        facets = []
        for r, cols in data:
            lo, hi = cols.get("fifo_fill_min"), cols.get("fifo_fill_max")
            if not lo or not hi:
                continue
            depth = num(r.get("output_fifo.depth"))
            facets.append(facet(r, [{"name": "FIFO fill, fewest to most per line", "x": ms(cols), "y": lo, "y2": hi,
                                     "kind": "band", "color": PALETTE[2]}],
                                hlines=[(depth, f"depth {fmt(depth)}")] if depth else []))
        if facets:
            add_run_view("fifo_occupancy", "Output FIFO occupancy over the frames", "simulated time (ms)",
                         "pixels in the FIFO", facets)
        else:
            blocks.append(("html", "<p class='constant'>No point with a series has an output FIFO "
                                   "(fifo_fill_min/fifo_fill_max are recorded with one).</p>"))
        # Frame-store traffic: cycles booked on each bank a line over the core cycles of the line
        facets, idle = [], []
        for r, cols in data:
            clock = num(r.get("clock_mhz")) or num(r.get("params.clock.core_mhz"))
            t = cols["deadline_us"]
            if not clock or len(t) < 2:
                continue
            traces = []
            for bank in (0, 1):
                rd, wr = cols.get(f"bank{bank}_reads"), cols.get(f"bank{bank}_writes")
                if not rd or not wr:
                    continue
                # over the last AVG lines (the writer books a burst every other line: line by line
                # the plot would be a solid block between 0 and its peak)
                ys, cyc = [], [(a or 0) + (b or 0) for a, b in zip(rd, wr)]
                for i in range(len(t)):
                    j = max(0, i - AVG)
                    span = (t[i] - t[j]) if i > j and t[i] is not None and t[j] is not None else None
                    ys.append(sum(cyc[j + 1:i + 1]) / (clock * span) if span and span > 0 else None)
                traces.append({"name": f"bank {bank}", "x": ms(cols), "y": ys, "kind": "line",
                               "color": PALETTE[bank]})
            if traces and any(any(v for v in tr["y"] if v) for tr in traces):
                facets.append(facet(r, traces, hlines=[(1.0, "one port's limit")]))
            elif traces:
                idle.append(r["design"])
        if facets:
            add_run_view("framestore_traffic", "Frame-store traffic over the frames", "simulated time (ms)",
                         "booked / clock cycles", facets)
            blocks.append(("html", "<p class='note'>Each bank's SRAM cycles booked (reads and writes) over "
                                   f"the clock cycles of the same time, averaged over {AVG} lines; above 1 the "
                                   "single port is oversubscribed.</p>"))
        # DRAM traffic (a frame store in DRAM): bytes asked a line, as GB/s over the same time
        facets = []
        for r, cols in data:
            t = cols["deadline_us"]
            rd, wr = cols.get("dram_read_bytes"), cols.get("dram_write_bytes")
            if not rd or not wr or len(t) < 2:
                continue
            traces = []
            for name, col, colour in (("reads", rd, PALETTE[0]), ("writes", wr, PALETTE[1])):
                ys = []
                for i in range(len(t)):
                    j = max(0, i - AVG)
                    span = (t[i] - t[j]) if i > j and t[i] is not None and t[j] is not None else None
                    ys.append(sum(v or 0 for v in col[j + 1:i + 1]) / span / 1000 if span and span > 0 else None)
                traces.append({"name": name, "x": ms(cols), "y": ys, "kind": "line", "color": colour})
            peak = num(r.get("counters.frame_store.dram.peak_gbps"))
            facets.append(facet(r, traces, hlines=[(peak, "the DRAM's peak")] if peak else []))
        if facets:
            add_run_view("dram_traffic", "Frame-store DRAM traffic over the frames", "simulated time (ms)", "GB/s",
                         facets)
            blocks.append(("html", "<p class='note'>Bytes the frame store asked of its DRAM (the reader's pixel "
                                   f"reads, the decoder's write bursts) over the same time, averaged over {AVG} "
                                   "lines, against the device's peak.</p>"))
            idle = []
        if idle:
            blocks.append(("html", "<p class='constant'>" + html.escape(", ".join(idle)) +
                           ": no SRAM bank cycles in the series (a DRAM frame store: its traffic is in the "
                           "stats, counters.frame_store.dram.*).</p>"))
        self.add("Inside the runs", blocks)

    # --- the before/after images ------------------------------------------------------------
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
        self.add("One frame before and after correction", [(
            "html", f"<div class='pair'><figure><img src='{imgs[0]}' alt='before'><figcaption>before: the built-in "
                    f"test pattern</figcaption></figure><figure><img src='{imgs[1]}' alt='after'><figcaption>after: "
                    f"corrected with k = {k:g}, {html.escape(interp)} (bit-accurate core, <code>lensvp correct</code>)"
                    "</figcaption></figure></div>")])

    # --- the page -------------------------------------------------------------------------
    def build_all(self):
        plots = self.study.get("plots")
        if plots is None:
            plots = ["defaults"]
        for p in plots:
            if p == "defaults":
                for spec, title, note, extra in self.default_plots():
                    self.draw(spec, self.ok, title, note, extra_html=extra)
            else:
                self.draw(p, self.ok, user=True)
        self.pareto()
        self.inside_runs()
        self.images(self.lensvp)

    def write(self, path, png_dir=None):
        self.build_all()
        if png_dir:
            write_pngs(self.figures, png_dir)
        failed = [r for r in self.rows if r["status"] != "ok"]
        title = f"lensvp study: {self.study['name']}"
        parts = [f"<h1>{html.escape(title)}</h1>"]
        if self.study.get("description"):
            parts.append(f"<p>{html.escape(self.study['description'])}</p>")
        parts.append(f"<p>{len(self.rows)} points, {len(self.ok)} done, {len(failed)} failed. "
                     f"Study file: <code>{html.escape(self.study.get('study_file', ''))}</code>; "
                     f"results: <code>{html.escape(os.path.join(self.dir, 'results.csv'))}</code>. "
                     "Plots: hover for values, drag to zoom (double-click: back), click a legend entry to hide or "
                     "show it; tables sort by a click on a column.</p>")
        toc = "".join(f"<a href='#{sid}'>{html.escape(t)}</a>" for sid, t, _ in self.sections)
        parts.append(f"<nav>{toc}</nav>")
        if failed:
            parts.append("<section><h2>Failed points</h2>" +
                         self.table(failed, ["point", "part"] + self.axes + ["status", "error"]) + "</section>")
        scripts = []
        n = 0
        for sid, t, blocks in self.sections:
            parts.append(f"<section id='{sid}'><h2>{html.escape(t)}</h2><div class='row'>")
            for kind, b in blocks:
                if kind == "plot":
                    data, layout, height = plotly_figure(b)
                    pid = f"plot{n}"
                    n += 1
                    wide = " wide" if b.get("wide") or len(b["facets"]) >= 3 else ""
                    parts.append(f"<div class='plot{wide}' id='{pid}' style='height:{height}px'></div>")
                    scripts.append(f"draw('{pid}',{json.dumps(data, separators=(',', ':'))},"
                                   f"{json.dumps(layout, separators=(',', ':'))});")
                else:
                    parts.append(b)
            parts.append("</div></section>")
        for part in dict.fromkeys(r["part"] for r in self.ok):
            rows = [r for r in self.ok if r["part"] == part]
            parts.append(f"<section><h2>All points: {html.escape(part)}</h2>"
                         + self.table(rows, ["point"] + self.axes + KEY_COLUMNS) + "</section>")
        page = ("<!DOCTYPE html><html><head><meta charset='utf-8'><title>" + html.escape(title) + "</title>"
                f"<style>{CSS}</style>" + plotly_js() + "</head><body>" + "\n".join(parts) +
                f"<script>{PAGE_JS}\n" + "\n".join(scripts) +
                "\ndocument.body.setAttribute('data-page-height',document.documentElement.scrollHeight);"
                "</script></body></html>\n")
        write_whole(path, page)


def fmt_int(v):
    return str(int(v)) if float(v).is_integer() else repr(v)


def compact(vs):
    """Numbers as JSON writes them shortest: 6, not 6.0."""
    return [int(v) if isinstance(v, float) and v.is_integer() and abs(v) < 1e15 else v for v in vs]


def wrap(v, sep):
    """A design's label on lines of its own: the part, then each axis."""
    return sep.join(re.split(r" (?![^(]*\))", v)) if isinstance(v, str) else v  # "(3 points)" stays whole


def slug(t):
    return re.sub(r"[^a-z0-9]+", "_", t.lower()).strip("_") or "plot"


# (the first y names the plot: against an axis, per design)
TITLES = {"min_clock_mhz": ("Clock needed", "Minimum clock"), "required_clock_mhz": ("Clock needed", "Clock needed"),
          "output_fps": ("Output fps", "Output frame rate"),
          "framestore_reads_per_pixel": ("Frame-store reads per pixel", "Frame-store reads per pixel"),
          "three_point_fraction": ("Three-point fraction", "Three-point fraction"),
          "bank_utilisation.0": ("Bank utilisation", "Bank utilisation"),
          "quality.psnr_db_mean": ("Quality of the displayed frames", "Quality of the displayed frames"),
          "underruns": ("Underrun pixels", "Underrun pixels")}
AXIS_TITLES = {"clock_mhz": "the clock", "k": "k", "fps": "the frame rate", "output_fifo": "the FIFO depth",
               "output_fifo.depth": "the FIFO depth", "multipliers": "the multipliers"}
PREFERRED_X = ["k", "clock_mhz", "output_fifo", "output_fifo.depth", "fps"]
DEFAULT_METRICS = [
    (["min_clock_mhz", "required_clock_mhz"], {"column": "pixel_clock_mhz", "label": "pixel clock"},
     "Searched: the lowest clock without underruns (confirmed above and below); the model's required_clock_mhz beside "
     "it."),
    (["output_fps"], {"column": "dac_fps", "label": "display rate"},
     "Frames displayed without underrun; a design holds the display when it reaches the display rate."),
    (["framestore_reads_per_pixel"], None, "four reads all four neighbours; the caches read about one a pixel."),
    (["three_point_fraction"], None, "Pixels the one-row cache estimates from three neighbours (planar)."),
    (["bank_utilisation.0", "bank_utilisation.1"], {"value": 1.0, "label": "one port's limit"},
     "Booked SRAM cycles over elapsed core cycles; above 1 a bank's single port is oversubscribed."),
    (["quality.psnr_db_mean", "quality.psnr_db_worst"], None,
     "Each displayed frame against cv::remap on the exact mapping (quality: true); torn frames lower the worst."),
]
DISTINCT_METRICS = [
    (BRAM_PARTS, {"column": "bram_blocks.device", "label": "the device's"}, "Block RAMs per design against the device",
     "Stacked: the design's blocks and the board's own (rc100: the decoder/VGA's and keyboard's 5, counted in "
     "fits_device); a design fits when its bar stays below the device's line. rc100: Spartan-II 4-Kbit blocks; "
     "hd720: Virtex-II 18-Kbit blocks. One bar a distinct design (the points that share it say so)."),
    (["multipliers.total"], {"column": "multipliers.device", "label": "the device's"},
     "Multipliers per design against the device", "hd720: the FIR units' MULT18X18s (taps x channels)."),
]
DEFAULT_OBJECTIVES = [("min_clock_mhz", "min"), ("required_clock_mhz", "min"), ("bram_blocks.needed", "min"),
                      ("multipliers.total", "min"), ("quality.psnr_db_mean", "max")]
MEMORY_NOTE = ("Efficiency is the bytes moved over the time they took, against the preset's peak (data rate x "
               "width): refresh, row misses, turnaround and bank limits take the rest (models/dram/README.md).")

CSS = ("body{font-family:sans-serif;margin:1.2em 1.5em;color:#222;max-width:1360px}"
       "h2{margin:.6em 0 .3em}h3{font-size:14px;margin:.4em 0}h3.sub{flex-basis:100%;font-size:16px;margin:.8em 0 0}"
       ".tab{overflow:auto;max-width:100%;max-height:440px}"
       "table{border-collapse:collapse;font-size:12px;margin:.3em 0}"
       "td,th{border:1px solid #ccc;padding:2px 6px;text-align:right;white-space:nowrap}"
       "th{background:#eee;position:sticky;top:0;cursor:pointer}th.asc:after{content:' \\25b2'}"
       "th.desc:after{content:' \\25bc'}"
       ".row{display:flex;flex-wrap:wrap;gap:.5em 1.5em;align-items:flex-start}"
       ".row>.tab{flex:1 1 380px;min-width:0}"
       ".plot{width:860px;max-width:100%}.plot.wide{width:100%}.constant{font-size:15px;margin:.3em 0;flex-basis:100%}"
       ".note{font-size:12px;color:#555;max-width:60em;flex-basis:100%}.pair{display:flex;gap:1em}"
       ".pair img{width:400px}figure{margin:0}figcaption{font-size:12px}"
       "nav{font-size:12px;line-height:1.8}nav a{margin-right:1.2em;white-space:nowrap}"
       "section{border-top:1px solid #ddd;margin-top:1em}")
PAGE_JS = r"""
function draw(id,data,layout){Plotly.newPlot(id,data,layout,{responsive:true,displaylogo:false});}
document.querySelectorAll('table.sortable').forEach(function(t){
  t.querySelectorAll('thead th').forEach(function(th,i){th.addEventListener('click',function(){
    var b=t.tBodies[0],rows=Array.prototype.slice.call(b.rows),d=th.classList.contains('asc')?-1:1;
    t.querySelectorAll('thead th').forEach(function(h){h.classList.remove('asc','desc');});
    th.classList.add(d>0?'asc':'desc');
    rows.sort(function(x,y){var a=x.cells[i]?x.cells[i].textContent:'',c=y.cells[i]?y.cells[i].textContent:'';
      var na=parseFloat(a),nc=parseFloat(c);
      if(!isNaN(na)&&!isNaN(nc)&&String(na)!=='NaN')return d*(na-nc);return d*a.localeCompare(c);});
    rows.forEach(function(r){b.appendChild(r);});});});});
"""


def plotly_js():
    """plotly.js (Debian's python3-plotly carries it), once in the page: the file opens offline."""
    try:
        from plotly.offline import get_plotlyjs
    except ImportError:
        fail(f"{sys.executable} has no plotly: install Debian's python3-plotly (scripts/deps does)")
    return "<script>" + get_plotlyjs().replace("</script", "<\\/script") + "</script>"


def colours(fig):
    """{trace name: colour}: one colour a series value (its y columns differ by the line's style)."""
    groups, out = [], {}
    for f in fig["facets"]:
        for t in f["traces"]:
            g = t.get("group", t["name"])
            if g not in groups:
                groups.append(g)
            out.setdefault(t["name"], PALETTE[groups.index(g) % len(PALETTE)])
    return out


DASHES = ["solid", "dot", "dash", "dashdot"]
SYMBOLS = ["circle", "diamond-open", "square-open", "x"]
MPL_DASHES = ["-", ":", "--", "-."]
MPL_MARKERS = ["o", "D", "s", "x"]


def grid(nf):
    ncol = 1 if nf == 1 else (2 if nf in (2, 4) else 3)
    return ncol, (nf + ncol - 1) // ncol


def plotly_figure(fig):
    """(data, layout, height px) of a figure for Plotly.newPlot."""
    col = colours(fig)
    facets = fig["facets"]
    ncol, nrow = grid(len(facets))
    data, shapes, notes = [], [], []
    seen = set()
    layout = {"barmode": fig["barmode"], "hovermode": "closest", "margin": {"l": 70, "r": 20, "t": 30, "b": 50},
              "legend": {"orientation": "h", "x": 0, "yanchor": "top",
                         "y": -0.35 if fig["categorical"] else (-0.12 if len(facets) > 1 else -0.15)},
              "font": {"size": 12}}
    gx, gy = 0.07, (0.16 if nrow > 1 else 0)
    many_x = max((len(t["x"]) for f in facets for t in f["traces"]), default=0)
    for i, f in enumerate(facets):
        ax = "" if i == 0 else str(i + 1)
        c, r = i % ncol, i // ncol
        x0 = c / ncol + (gx / 2 if c else 0)
        x1 = (c + 1) / ncol - (gx / 2 if c < ncol - 1 else 0)
        y1 = 1 - r / nrow - (gy / 2 if r else 0)
        y0 = 1 - (r + 1) / nrow + (gy / 2 if r < nrow - 1 else 0)
        # several columns: the x title once under them all (an annotation), unless a facet has its own
        xa = {"domain": [x0, x1], "anchor": "y" + ax, "automargin": True,
              "title": {"text": f.get("xlabel", fig["xlabel"]) if ncol == 1 or "xlabel" in f else ""}}
        ya = {"domain": [y0, y1], "anchor": "x" + ax, "automargin": True,
              "title": {"text": f.get("ylabel", fig["ylabel"]) if c == 0 or f.get("ylabel") else ""}}
        if fig["log_x"]:
            xa["type"] = "log"
        if fig["log_y"]:
            ya["type"] = "log"
        if fig["categorical"]:
            xa["type"] = "category"
            xa["tickangle"] = -35 if many_x > 6 else 0
        layout["xaxis" + ax], layout["yaxis" + ax] = xa, ya
        if f.get("title"):
            notes.append({"text": f"<b>{html.escape(f['title'])}</b>", "xref": "paper", "yref": "paper",
                          "x": (x0 + x1) / 2, "y": y1, "yanchor": "bottom", "showarrow": False,
                          "font": {"size": 12}})
        for t in f["traces"]:
            c_ = t.get("color") or col[t["name"]]
            xs = [wrap(v, "<br>") for v in t["x"]] if fig["categorical"] and many_x <= 6 else t["x"]
            tr = {"name": t["name"], "x": compact(xs), "y": compact(t["y"]), "xaxis": "x" + ax, "yaxis": "y" + ax,
                  "legendgroup": t["name"], "showlegend": t["name"] not in seen}
            if t.get("text"):
                tr["customdata"] = t["text"]
                tr["hovertemplate"] = "%{customdata}<br>%{x}: %{y}<extra>" + html.escape(t["name"]) + "</extra>"
            k = t["kind"]
            if k in ("bar", "hist"):
                tr.update(type="bar", marker={"color": c_})
                if k == "hist":
                    tr.update(width=t["width"], opacity=0.85)
            elif k == "band":
                data.append({"x": t["x"], "y": t["y"], "xaxis": "x" + ax, "yaxis": "y" + ax, "type": "scattergl",
                             "mode": "lines", "line": {"width": 0.5, "color": c_}, "legendgroup": t["name"],
                             "showlegend": False, "name": t["name"] + " (fewest)", "hoverinfo": "x+y+name"})
                tr.update(y=t["y2"], type="scatter", mode="lines", fill="tonexty", line={"width": 0.5, "color": c_},
                          name=t["name"])
            elif k == "mark":
                tr.update(type="scatter", mode="markers", marker={"symbol": "line-ew-open", "size": 26,
                                                                  "line": {"width": 3, "color": c_}})
            else:
                mode = "markers" if k == "scatter" else ("lines" if len(t["x"]) > 60 else "lines+markers")
                st = t.get("style", 0) % len(DASHES)
                tr.update(type="scattergl" if len(t["x"]) > 1000 else "scatter", mode=mode,
                          marker={"color": c_, "size": t.get("marker", 7 + 2 * (st > 0)), "symbol": SYMBOLS[st]},
                          line={"color": c_, "dash": "dash" if t.get("dash") else DASHES[st]})
            seen.add(t["name"])
            data.append(tr)
        for y, lab in f.get("hlines", []):
            shapes.append({"type": "line", "xref": f"x{ax} domain", "yref": "y" + ax, "x0": 0, "x1": 1, "y0": y,
                           "y1": y, "line": {"color": "#c44e52", "width": 1.5, "dash": "dot"}})
            notes.append({"text": html.escape(lab), "xref": f"x{ax} domain", "yref": "y" + ax, "x": 1, "y": y,
                          "xanchor": "right", "yanchor": "bottom", "showarrow": False, "bgcolor": "rgba(255,255,255,.85)",
                          "font": {"size": 11, "color": "#c44e52"}})
        for x, lab in f.get("vlines", []):
            shapes.append({"type": "line", "yref": f"y{ax} domain", "xref": "x" + ax, "y0": 0, "y1": 1, "x0": x,
                           "x1": x, "line": {"color": "#c44e52", "width": 1.5, "dash": "dot"}})
    if ncol > 1 and not any("xlabel" in f for f in facets) and fig["xlabel"]:
        notes.append({"text": html.escape(fig["xlabel"]), "xref": "paper", "yref": "paper", "x": 0.5, "y": 0,
                      "yanchor": "top", "yshift": -28, "showarrow": False, "font": {"size": 13}})
    layout["shapes"], layout["annotations"] = shapes, notes
    height = 110 + 300 * nrow + (90 if fig["categorical"] and many_x > 10 else 40 if fig["categorical"] else 0)
    nleg = len(seen)
    if nleg > 1:
        height += 22 * math.ceil(nleg / 4)
    layout["showlegend"] = nleg > 1
    return data, layout, height


def write_pngs(figures, out_dir):
    """One PNG a plot, matplotlib from the same figures (plotly's static export needs kaleido,
    which Debian lacks)."""
    try:
        import matplotlib
        matplotlib.use("Agg")
        matplotlib.rcParams["text.parse_math"] = False  # a part named "$\\frac{$" is text, not TeX
        import matplotlib.pyplot as plt
    except ImportError:
        fail(f"{sys.executable} has no matplotlib: install Debian's python3-matplotlib (scripts/deps does)")
    names, used = [], set()
    for s, _ in figures:
        n, k = s, 2
        while n in used:
            n, k = f"{s}_{k}", k + 1
        used.add(n)
        names.append(n + ".png")
    for (_, fig), name in zip(figures, names):
        col = colours(fig)
        facets = fig["facets"]
        ncol, nrow = grid(len(facets))
        mp, axs = plt.subplots(nrow, ncol, figsize=(5.6 * ncol + (1.4 if ncol == 1 else 0), 3.6 * nrow + 0.8),
                               squeeze=False)
        for i, f in enumerate(facets):
            ax = axs[i // ncol][i % ncol]
            cats = []
            if fig["categorical"]:
                for t in f["traces"]:
                    for x in t["x"]:
                        if x not in cats:
                            cats.append(x)
            bars = [t for t in f["traces"] if t["kind"] == "bar"]
            bottoms = {}
            for t in f["traces"]:
                c_ = t.get("color") or col[t["name"]]
                xs = [cats.index(x) for x in t["x"]] if fig["categorical"] else t["x"]
                k = t["kind"]
                if k == "bar":
                    if fig["barmode"] == "stack":
                        b = [bottoms.get(x, 0) for x in xs]
                        ax.bar(xs, t["y"], 0.7, bottom=b, color=c_, label=t["name"])
                        for x, y in zip(xs, t["y"]):
                            bottoms[x] = bottoms.get(x, 0) + (y or 0)
                    else:
                        j, w = bars.index(t), 0.8 / len(bars)
                        ax.bar([x + (j - (len(bars) - 1) / 2) * w for x in xs], t["y"], w, color=c_, label=t["name"])
                elif k == "hist":
                    ax.bar(xs, t["y"], t["width"], color=c_, label=t["name"])
                elif k == "band":
                    ax.fill_between(xs, t["y"], t["y2"], color=c_, alpha=0.5, lw=0, label=t["name"])
                elif k == "mark":
                    ax.plot(xs, t["y"], "_", ms=22, mew=3, color=c_, label=t["name"])
                elif k == "scatter":
                    ax.scatter(xs, t["y"], s=(t.get("marker", 7) ** 2) * 0.8, color=c_, label=t["name"], zorder=3)
                else:
                    st = t.get("style", 0) % len(MPL_DASHES)
                    ax.plot(xs, t["y"], marker=None if len(xs) > 60 else MPL_MARKERS[st], ms=4, lw=1.2, color=c_,
                            label=t["name"], ls="--" if t.get("dash") else MPL_DASHES[st],
                            mfc="none" if st else c_)
            for y, lab in f.get("hlines", []):
                ax.axhline(y, color="#c44e52", ls=":", lw=1.3)
                ax.annotate(lab, (1, y), xycoords=("axes fraction", "data"), ha="right", va="bottom", fontsize=7,
                            color="#c44e52")
            for x, _ in f.get("vlines", []):
                ax.axvline(x, color="#c44e52", ls=":", lw=1.3)
            if fig["categorical"]:
                ax.set_xticks(range(len(cats)))
                ax.set_xticklabels([wrap(c, "\n") if len(cats) <= 10 else str(c) for c in cats],
                                   rotation=35 if len(cats) > 10 else 0, ha="right" if len(cats) > 10 else "center",
                                   fontsize=7)
            if fig["log_x"]:
                ax.set_xscale("log")
            if fig["log_y"]:
                ax.set_yscale("log")
            ax.set_xlabel(f.get("xlabel", fig["xlabel"]), fontsize=8)
            ax.set_ylabel(f.get("ylabel", fig["ylabel"]), fontsize=8)
            ax.tick_params(labelsize=7)
            if f.get("title"):
                ax.set_title(f["title"], fontsize=8)
            ax.grid(alpha=0.3)
        for j in range(len(facets), nrow * ncol):
            axs[j // ncol][j % ncol].axis("off")
        handles, labels = {}, []
        for row in axs:
            for ax in row:
                for h, l in zip(*ax.get_legend_handles_labels()):
                    if l not in handles:
                        handles[l] = h
                        labels.append(l)
        if ncol > 1 and not any("xlabel" in f for f in facets):
            for row in axs:
                for ax in row:
                    ax.set_xlabel("")
            mp.supxlabel(fig["xlabel"], fontsize=8, y=0.035 if len(labels) > 1 else 0.01)
        if len(labels) > 1:
            mp.legend([handles[l] for l in labels], labels, loc="lower center", ncol=min(4, len(labels)), fontsize=7,
                      frameon=False, bbox_to_anchor=(0.5, 0))
        mp.suptitle(fig["title"], fontsize=10)
        mp.tight_layout(rect=(0, 0.04 + 0.03 * math.ceil(len(labels) / 4) if len(labels) > 1 else 0, 1, 0.97))
        mp.savefig(os.path.join(out_dir, name), dpi=150)
        plt.close(mp)
    return names


def check_png_dir(d, force, n_hint=None):
    if os.path.exists(d) and not os.path.isdir(d):
        fail(f"--png '{d}' is a file, not a directory")
    if os.path.isdir(d) and not force:
        old = [f for f in os.listdir(d) if f.endswith(".png")]
        if old:
            fail(f"--png '{d}' already holds PNGs ({old[0]}, ...); pass --force to overwrite them")
    try:
        os.makedirs(d, exist_ok=True)
    except OSError as e:
        fail(f"--png '{d}': cannot make the directory ({e.strerror or e})")
    if not os.access(d, os.W_OK):
        fail(f"--png '{d}': not writable")


def main(argv):
    ap = argparse.ArgumentParser(prog="lensvp report", description="HTML report of a sweep's results")
    ap.add_argument("dir", help="a sweep's output directory (holds results.csv)")
    ap.add_argument("--out", help="HTML file to write (default: DIR/report.html)")
    ap.add_argument("--force", action="store_true",
                    help="overwrite --out when it is not the sweep's own report, and the PNGs in --png")
    ap.add_argument("--lensvp", default=os.environ.get("LENSVP", ""),
                    help="lensvp binary for the parameters' names and the before/after images")
    ap.add_argument("--png", metavar="PNGDIR", help="also write every plot as a PNG into PNGDIR (matplotlib)")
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
    if a.png:
        check_png_dir(a.png, a.force)
    # The binary for the parameters' names and the before/after images: --lensvp ($LENSVP),
    # else this tree's build/lensvp — never the path a results directory names (opening a
    # colleague's results must not run a program of their choosing).
    lensvp = a.lensvp or os.path.join(os.path.dirname(os.path.dirname(HERE)), "build", "lensvp")
    r = Report(os.path.abspath(a.dir), lensvp)
    try:
        r.write(out, a.png)
    except OSError as e:
        fail(f"cannot write '{e.filename or out}': {e.strerror or e}")
    print(out)


if __name__ == "__main__":
    try:
        main(sys.argv[1:])
    except KeyboardInterrupt:
        print("lensvp report: interrupted (SIGINT)", file=sys.stderr)
        sys.exit(130)
    except OSError as e:
        fail(f"'{e.filename}': {e.strerror or e}" if e.filename else str(e))
    except (ValueError, KeyError, TypeError, csv.Error) as e:  # a damaged plan.json, study.json or stats file
        fail(f"a damaged file in the results directory ({type(e).__name__}: {' '.join(str(e).split())})")
