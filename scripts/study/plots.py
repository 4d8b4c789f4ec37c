"""A study's views: the `plots:` and `pareto:` sections of a study file, checked; the plots the
report draws when a study names none (derived from its axes); labels of columns; the
non-dominated set.

parse_views(views, parts, where, lensvp) returns {'plots': [...] or None, 'pareto': ... or None}
for the study dict (study.json carries it to `lensvp report`); None: the report's defaults.
Errors are study.StudyError: one line naming the plot, the key and what is allowed.

The grammar (scripts/studies/README.md, "Plots and the Pareto view"):

    plots:
      - title: Clock needed against k        # optional (default: "<y> against <x>")
        x: k                                 # a results.csv column, or `design` (one bar a design)
        y: [min_clock_mhz, required_clock_mhz]   # a column or a list of columns
        series: interp                       # optional: one line / colour a value (alias: colour, color)
        facet: platform                      # optional: one small plot a value
        kind: line                           # line | bar | scatter (default: line on a numeric x, else bar)
        log_x: false                         # log axes
        log_y: false
        stack: false                         # bar: stack the y columns
        distinct: false                      # bar: one bar a distinct result (designs giving the same values share it)
        ref: display_rate                    # a number, a column, an alias, or {value: N | column: C, label: TEXT}
        part: [sram_25mhz]                   # optional: only these parts' points
        note: text under the plot
    pareto:
      objectives: {min_clock_mhz: min, bram_blocks.needed: min}   # 2 or 3, each min or max
      title: optional
"""

import math
import re

KINDS = ("line", "bar", "scatter")
PLOT_KEYS = {"title", "x", "y", "series", "colour", "color", "facet", "kind", "log_x", "log_y", "stack",
             "distinct", "ref", "part", "note"}
PARETO_KEYS = {"objectives", "title"}
# ref: NAME, an alias of a column
REF_ALIASES = {"display_rate": "dac_fps", "device_bram": "bram_blocks.device", "device_multipliers": "multipliers.device",
               "pixel_clock": "pixel_clock_mhz", "device": "bram_blocks.device"}
# Columns the report derives from a row (not in results.csv)
DERIVED = {"design", "three_point_fraction", "bram_blocks.needed", "bram_blocks.fixed", "output_fifo.bram_free"}
# Columns collect.py writes besides the stats
ROW_COLUMNS = {"point", "part", "platform", "status", "error", "min_clock_mhz", "search_tolerance_mhz", "clock_above_mhz",
               "underruns_above", "clock_below_mhz", "underruns_below", "search_confirmed", "search_runs",
               "search_param", "search_value", "search_goal", "search_holds", "search_step", "search_beyond",
               "search_within"}
# The first component of the stats `lensvp run --stats` / `lensvp memory --json` write (a stat
# added later is still a column: dotted names below a known root are taken as they are, and a
# plot whose column results.csv lacks becomes a sentence in the report)
STAT_ROOTS = {
    "active_mpix_per_s", "bank_bursts", "bank_conflicts", "bank_utilisation", "bram_blocks", "bram_memories", "channels",
    "clock_mhz", "counters", "dac_fps", "dropped_input_frames", "fir", "fits_device", "fits_reason", "fps",
    "frame_buffered_fps", "frame_store", "frame_store_kind", "frame_store_preset", "framestore_reads_per_pixel",
    "initiation_interval", "input_ahead", "input_fps", "input_frames", "input_wait_s", "input_waits", "interp",
    "interpolator", "k", "k_end", "latency_clocks", "latency_lines", "line_buffer_lines", "lines_needed", "mesh",
    "mesh_bits", "mesh_error_px", "multipliers", "output_fifo", "output_fps", "output_frames", "params",
    "pipeline_latency_clocks", "pixel_clock_mhz", "required_clock_mhz", "sim_frames_per_wall_s", "sim_mpix_per_s",
    "sim_mpix_per_thread_cpu_s", "sim_thread_cpu_s", "sim_time_s", "sim_wall_s", "straightness", "sustainable_fps",
    "swap", "three_point_pixels", "torn_frames", "traces", "underruns", "unit_mpix_per_s", "verdict", "version",
    "quality", "series", "frames",
    # lensvp memory
    "achieved_gbps", "axi_burst_bytes", "bytes_read", "bytes_written", "column_reads", "column_writes", "efficiency",
    "elapsed_ns", "latency", "outstanding", "pattern", "peak_gbps", "ports", "preset", "refresh_ns", "refreshes",
    "row_conflicts", "row_hit_rate", "row_hits", "row_misses", "transaction_bytes", "turnaround_ns", "wall_s"}

# Names and units of the stats (the parameters' come from `lensvp params --all --json`)
STAT_LABELS = {
    "output_fps": ("output frame rate", "fps"),
    "dac_fps": ("display frame rate", "fps"),
    "sustainable_fps": ("sustainable frame rate", "fps"),
    "min_clock_mhz": ("minimum core clock", "MHz"),
    "required_clock_mhz": ("clock the model requires", "MHz"),
    "clock_mhz": ("core clock", "MHz"),
    "pixel_clock_mhz": ("pixel clock", "MHz"),
    "search_value": ("value the search found", ""),
    "underruns": ("underrun pixels", "pixels"),
    "torn_frames": ("torn frames", "frames"),
    "framestore_reads_per_pixel": ("frame-store reads per output pixel", "reads"),
    "three_point_pixels": ("three-point pixels", "pixels"),
    "three_point_fraction": ("three-point fraction of the output pixels", ""),
    "bank_utilisation.0": ("bank 0 utilisation", "booked / elapsed cycles"),
    "bank_utilisation.1": ("bank 1 utilisation", "booked / elapsed cycles"),
    "bank_conflicts": ("bank conflicts", ""),
    "bram_blocks.total": ("block RAMs of the correction design", "blocks"),
    "bram_blocks.needed": ("block RAMs needed on the device", "blocks"),
    "bram_blocks.device": ("the device's block RAMs", "blocks"),
    "bram_blocks.fixed": ("the board's fixed blocks (decoder/VGA, keyboard)", "blocks"),
    "bram_blocks.correction": ("correction LUT", "blocks"),
    "bram_blocks.interpolation": ("interpolation cache", "blocks"),
    "bram_blocks.output_fifo": ("output FIFO", "blocks"),
    "bram_blocks.line_buffer": ("line buffer", "blocks"),
    "bram_blocks.mesh": ("mesh", "blocks"),
    "bram_blocks.fir_bank": ("FIR coefficient bank", "blocks"),
    "multipliers.total": ("multipliers", "MULT18X18"),
    "multipliers.device": ("the device's multipliers", "MULT18X18"),
    "quality.psnr_db_mean": ("mean PSNR", "dB"),
    "quality.psnr_db_worst": ("worst frame's PSNR", "dB"),
    "quality.max_abs_error_worst": ("worst absolute error", "levels"),
    "output_fifo.max_fill": ("output FIFO's most pixels", "pixels"),
    "latency_clocks": ("latency", "clocks"),
    "sim_wall_s": ("wall time of the run", "s"),
    "peak_gbps": ("peak bandwidth", "GB/s"),
    "achieved_gbps": ("achieved bandwidth", "GB/s"),
    "efficiency": ("efficiency (achieved / peak)", ""),
    "row_hit_rate": ("row hit rate", ""),
    "refresh_ns": ("time in refresh", "ns"),
    "turnaround_ns": ("bus turnaround", "ns"),
    "design": ("design", ""),
    "part": ("part", ""),
    "platform": ("platform", ""),
}
# Shorter names of parameters than their descriptions give
PARAM_NAMES = {"output_fifo.depth": "output FIFO depth", "lens.k": "k", "clock.core_mhz": "core clock",
               "interp.variant": "interpolator", "video.fps": "frame rate", "unit.multipliers": "FIR multipliers per channel",
               "run.frames": "frames", "frame_store.dram.preset": "DRAM preset", "frame_store.kind": "frame store"}
COLUMN_RE = re.compile(r"^[A-Za-z_][A-Za-z0-9_.\-]*$")


def _err(msg):
    import study  # (study imports plots)
    return study.StudyError(msg)


def param_labels(catalog_boards):
    """{name: [name, unit]} of every parameter (by its option alias and its path) from
    `lensvp params --all --json`'s boards."""
    out = {}
    for board in catalog_boards:
        for prm in board.get("params", []):
            path = prm.get("path")
            desc = str(prm.get("description") or path)
            name = PARAM_NAMES.get(path) or re.split(r": | \(|; |, ", desc, maxsplit=1)[0].strip() or path
            lab = [name, str(prm.get("unit") or "")]
            names = [path]
            if prm.get("option"):
                names.append(prm["option"][2:].replace("-", "_"))
            for n in names:
                out.setdefault(n, lab)
    return out


def _known_columns(parts, lensvp):
    known = set(ROW_COLUMNS) | DERIVED | set(STAT_LABELS) | STAT_ROOTS
    for p in parts:
        known |= set(p.get("axes", {})) | set(p.get("options", {}))
    try:
        import study
        cat = study.catalog(lensvp)
        for p in parts:
            known |= set(cat.get(p["platform"], {}))
    except Exception:  # (the study reader has asked already; a missing catalog is its error)
        pass
    return known


def _check_column(name, known, where, key):
    if not isinstance(name, str) or not COLUMN_RE.match(name):
        raise _err(f"{where}.{key}: expected a results.csv column name, not {name!r}")
    if name in known or name.split(".")[0] in known:
        return name
    raise _err(f"{where}.{key}: unknown column '{name}' (allowed: an axis or option of the study, design, a stat of "
               "lensvp run --stats such as output_fps, min_clock_mhz, required_clock_mhz, framestore_reads_per_pixel, "
               "bram_blocks.needed, multipliers.total, quality.psnr_db_mean, or a dotted stat below one)")


def _bool(spec, key, where):
    v = spec.get(key, False)
    if not isinstance(v, bool):
        raise _err(f"{where}.{key}: expected true or false, not {v!r}")
    return v


def parse_plot(spec, i, known, part_names, where):
    w = f"{where}: plots[{i}]"
    if not isinstance(spec, dict):
        raise _err(f"{w}: expected a mapping with x and y (and series, facet, kind, log_x, log_y, ref, title), "
                   f"or the word defaults, not {spec!r}")
    unknown = set(spec) - PLOT_KEYS
    if unknown:
        raise _err(f"{w}: unknown key '{sorted(unknown, key=str)[0]}' (allowed: {', '.join(sorted(PLOT_KEYS))})")
    for need in ("x", "y"):
        if need not in spec:
            raise _err(f"{w}: needs '{need}' (a results.csv column{'; y may be a list of them' if need == 'y' else ''})")
    out = {"x": _check_column(spec["x"], known, w, "x")}
    ys = spec["y"] if isinstance(spec["y"], list) else [spec["y"]]
    if not ys:
        raise _err(f"{w}.y: an empty list (give a column or a list of columns)")
    out["y"] = [_check_column(y, known, w, "y") for y in ys]
    series = [k for k in ("series", "colour", "color") if k in spec]
    if len(series) > 1:
        raise _err(f"{w}: give one of series, colour or color (they are the same)")
    out["series"] = _check_column(spec[series[0]], known, w, series[0]) if series else None
    out["facet"] = _check_column(spec["facet"], known, w, "facet") if spec.get("facet") is not None else None
    kind = spec.get("kind")
    if kind is not None and kind not in KINDS:
        raise _err(f"{w}.kind: {kind!r} is not one of {', '.join(KINDS)}")
    out["kind"] = kind
    for key in ("log_x", "log_y", "stack", "distinct"):
        out[key] = _bool(spec, key, w)
    if (out["stack"] or out["distinct"]) and kind not in (None, "bar"):
        raise _err(f"{w}: stack and distinct are for kind bar, not {kind}")
    for key in ("title", "note"):
        v = spec.get(key)
        if v is not None and not isinstance(v, (str, int, float)) or isinstance(v, bool):
            raise _err(f"{w}.{key}: expected text, not {v!r}")
        out[key] = None if v is None else str(v)
    out["ref"] = parse_ref(spec.get("ref"), known, w)
    parts = spec.get("part")
    if parts is not None:
        parts = parts if isinstance(parts, list) else [parts]
        for p in parts:
            if p not in part_names:
                raise _err(f"{w}.part: no part {p!r} (allowed: {', '.join(map(str, part_names))})")
    out["part"] = parts
    return out


def parse_ref(ref, known, w):
    if ref is None:
        return None
    label = None
    if isinstance(ref, dict):
        extra = set(ref) - {"value", "column", "label"}
        if extra or ("value" in ref) == ("column" in ref):
            raise _err(f"{w}.ref: a mapping takes one of value or column, and label "
                       f"({'unknown key ' + repr(sorted(extra, key=str)[0]) if extra else 'give exactly one of value, column'})")
        label = ref.get("label")
        if label is not None and not isinstance(label, str):
            raise _err(f"{w}.ref.label: expected text, not {label!r}")
        ref = ref.get("value", ref.get("column"))
    if isinstance(ref, bool) or not isinstance(ref, (int, float, str)):
        raise _err(f"{w}.ref: expected a number, a column, one of {', '.join(REF_ALIASES)}, or "
                   f"{{value: N | column: C, label: TEXT}}, not {ref!r}")
    if isinstance(ref, (int, float)):
        if not math.isfinite(ref):
            raise _err(f"{w}.ref: {ref!r} is not a finite number")
        return {"value": float(ref), "label": label or f"{ref:g}"}
    col = REF_ALIASES.get(ref, ref)
    _check_column(col, known, w, "ref")
    return {"column": col, "label": label}


def parse_pareto(spec, known, where):
    w = f"{where}: pareto"
    if spec is None or spec is False:
        return spec  # None: the report's default; false: none
    if not isinstance(spec, dict):
        raise _err(f"{w}: expected a mapping with objectives (e.g. {{objectives: {{min_clock_mhz: min, "
                   f"bram_blocks.needed: min}}}}), or false")
    unknown = set(spec) - PARETO_KEYS
    if unknown:
        raise _err(f"{w}: unknown key '{sorted(unknown, key=str)[0]}' (allowed: {', '.join(sorted(PARETO_KEYS))})")
    obj = spec.get("objectives")
    pairs = []
    if isinstance(obj, dict):
        pairs = list(obj.items())
    elif isinstance(obj, list):
        for j, o in enumerate(obj):
            if not isinstance(o, dict) or len(o) != 1:
                raise _err(f"{w}.objectives[{j}]: expected one COLUMN: min|max, not {o!r}")
            pairs += list(o.items())
    else:
        raise _err(f"{w}.objectives: expected a mapping of 2 or 3 COLUMN: min|max, not {obj!r}")
    if not 2 <= len(pairs) <= 3:
        raise _err(f"{w}.objectives: {len(pairs)} objectives (allowed: 2 or 3)")
    out = []
    for col, goal in pairs:
        _check_column(col, known, w, "objectives")
        if goal not in ("min", "max"):
            raise _err(f"{w}.objectives.{col}: {goal!r} is not min or max")
        if col in [c for c, _ in out]:
            raise _err(f"{w}.objectives: '{col}' given twice")
        out.append([col, goal])
    title = spec.get("title")
    if title is not None and not isinstance(title, str):
        raise _err(f"{w}.title: expected text, not {title!r}")
    return {"objectives": out, "title": title}


def parse_views(views, parts, where, lensvp=None):
    known = _known_columns(parts, lensvp)
    part_names = [p["name"] for p in parts]
    plots = views.get("plots")
    if plots is not None:
        if not isinstance(plots, list):
            raise _err(f"{where}: plots: expected a list of plots (each a mapping with x and y), not {plots!r}")
        plots = [p if p == "defaults" else parse_plot(p, i, known, part_names, where) for i, p in enumerate(plots)]
    pareto = parse_pareto(views.get("pareto"), known, where)
    return {"plots": plots, "pareto": pareto}


# --- what the report computes ----------------------------------------------------------

def num(v):
    try:
        f = float(v)
    except (TypeError, ValueError):
        return None
    return f if math.isfinite(f) else None


def non_dominated(rows, objectives):
    """The rows no other row dominates (at least as good in every objective, better in one).
    Rows without a number for every objective take no part."""
    vecs = []
    for r in rows:
        v = [num(r.get(c)) for c, _ in objectives]
        if None in v:
            continue
        vecs.append((r, [x if g == "min" else -x for x, (_, g) in zip(v, objectives)]))
    out = []
    for r, v in vecs:
        if not any(all(a <= b for a, b in zip(w, v)) and any(a < b for a, b in zip(w, v)) for _, w in vecs):
            out.append(r)
    return out, [r for r, _ in vecs]
