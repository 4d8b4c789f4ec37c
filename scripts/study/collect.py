"""The sweep's CSV: one row a point — the part, the axes, the fixed options, the status and error, the search's
result, then every scalar stat of `lensvp run --stats` with nested keys flattened
(`bank_utilisation.0`, `bram_blocks.total`, `interpolator.scenario_histogram.3`)."""

import csv
import io
import json
import os

from whole_file import write_whole

# Per-frame series (one value an output frame) are not scalars of the run: they stay in the
# point's stats.json.
SERIES = {"output_checksums", "output_sources"}
# Every search: what it searched and found (search_value), one step beyond it toward the goal
# (search_beyond: must not hold) and one step back (search_within: must hold).  The minimum-clock
# search (the clock with goal min) has its own columns too.
GENERAL_SEARCH_COLUMNS = ["search_param", "search_goal", "search_holds", "search_value", "search_step",
                          "search_beyond", "search_within"]
CLOCK_SEARCH_COLUMNS = ["min_clock_mhz", "search_tolerance_mhz", "clock_above_mhz", "underruns_above",
                        "clock_below_mhz", "underruns_below"]
SEARCH_TAIL = ["search_confirmed", "search_runs"]
SEARCH_COLUMNS = GENERAL_SEARCH_COLUMNS + CLOCK_SEARCH_COLUMNS + SEARCH_TAIL


def flatten(value, prefix, out):
    if isinstance(value, dict):
        for k, v in value.items():
            flatten(v, f"{prefix}.{k}" if prefix else str(k), out)
    elif isinstance(value, list):
        for i, v in enumerate(value):
            flatten(v, f"{prefix}.{i}", out)
    else:
        out[prefix] = value


def flat_stats(stats):
    out = {}
    for k, v in stats.items():
        if k not in SERIES:
            flatten(v, k, out)
    return out


def cell(v):
    if v is None:
        return ""
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, float):
        return repr(v)
    return str(v)


def load_rows(out_dir):
    """Every planned point: {'point': id, 'part', axes..., 'status', 'error', search..., stats...}."""
    with open(os.path.join(out_dir, "plan.json")) as f:
        plan = json.load(f)
    rows = []
    for pid in plan["points"]:
        d = os.path.join(out_dir, "points", pid)
        with open(os.path.join(d, "params.json")) as f:
            params = json.load(f)
        row = {"point": pid, "part": params["part"], "platform": params["platform"]}
        row.update(params["options"])  # the part's fixed options and this point's axes
        result_path, err_path = os.path.join(d, "point.json"), os.path.join(d, "error.txt")
        if os.path.exists(result_path):
            with open(result_path) as f:
                result = json.load(f)
            with open(os.path.join(d, result["stats"])) as f:
                stats = json.load(f)
            row["status"], row["error"] = "ok", ""
            s = result.get("search")
            if s:
                # (a point.json of before the general search has only the clock's keys)
                row.update({"search_param": s.get("param", s.get("option")), "search_goal": s.get("goal", "min"),
                            "search_holds": s.get("holds", "underruns == 0"),
                            "search_value": s.get("value", s.get("min_clock_mhz")),
                            "search_step": s.get("step", s.get("tolerance")),
                            "search_beyond": s.get("beyond", s.get("clock_below_mhz")),
                            "search_within": s.get("within", s.get("clock_above_mhz")),
                            "search_confirmed": s["confirmed"], "search_runs": s["runs"]})
                if "min_clock_mhz" in s:
                    row.update({"min_clock_mhz": s["min_clock_mhz"], "search_tolerance_mhz": s["tolerance"],
                                "clock_above_mhz": s["clock_above_mhz"], "underruns_above": s["underruns_above"],
                                "clock_below_mhz": s["clock_below_mhz"], "underruns_below": s["underruns_below"]})
            row["_stats"] = flat_stats(stats)
        else:
            row["status"] = "failed" if os.path.exists(err_path) else "not run"
            row["error"] = open(err_path).read().strip() if os.path.exists(err_path) else ""
            row["_stats"] = {}
            searched = params.get("search")
            if searched:  # what the failed search was of
                row["search_param"] = searched.get("param", searched.get("option"))
                row["search_goal"] = searched.get("goal", "min")
                row["search_holds"] = searched.get("holds", "underruns == 0")
        rows.append(row)
    return plan, rows


def write_csv(out_dir, path):
    plan, rows = load_rows(out_dir)
    fixed = []  # the parts' fixed options, after the axes
    for r in rows:
        fixed += [k for k in r if k not in fixed and k not in plan["axes"] and not k.startswith("_") and
                  k not in ("point", "part", "platform", "status", "error") and k not in SEARCH_COLUMNS]
    columns = ["point", "part", "platform"] + plan["axes"] + fixed + ["status", "error"]
    if any("search_param" in r for r in rows):
        columns += GENERAL_SEARCH_COLUMNS
        if any("min_clock_mhz" in r for r in rows):
            columns += CLOCK_SEARCH_COLUMNS
        columns += SEARCH_TAIL
    stat_cols = []
    seen = set(columns)
    for r in rows:
        for k in r["_stats"]:
            if k not in seen:
                seen.add(k)
                stat_cols.append(k)
    columns += stat_cols
    text = io.StringIO(newline="")
    w = csv.writer(text)
    w.writerow(columns)
    for r in rows:
        w.writerow([cell(r["_stats"].get(c) if c in stat_cols else r.get(c)) for c in columns])
    write_whole(path, text.getvalue(), newline="")
    return rows
