"""One design point: one `lensvp run` process, or, with a search, the runs of a bisection.

run_point(params.json, point.json) is what the workflow's `point` rule does.  On success it
writes the point's stats (`stats.json`, as `lensvp run --stats` writes them) and `point.json`
(its parameters, the command, the search's result).  A point that fails (lensvp refuses it,
crashes, or the search finds no answer) writes `error.txt` with the reason and raises
PointFailed, so the workflow reports it and the other points go on.
"""

import json
import math
import os
import subprocess

import collect
import holds as holds_mod
import study as study_mod
from whole_file import write_whole


class PointFailed(Exception):
    pass


def _series_path(probe_path):
    """A search probe's series file beside its stats: clock_25.175000.json -> series_25.175000.csv."""
    d, base = os.path.split(probe_path)
    return os.path.join(d, "series_" + base.split("_", 1)[1][:-len(".json")] + ".csv")


def _error_line(proc):
    lines = [l.strip() for l in (proc.stderr or "").splitlines() if l.strip()]
    # lensvp's own one-line error ("lensvp run: ...") if there is one, else the last line.
    mine = [l for l in lines if l.startswith("lensvp")]
    what = mine[-1] if mine else (lines[-1] if lines else "")
    status = f"exit {proc.returncode}" if proc.returncode >= 0 else f"killed by signal {-proc.returncode}"
    return f"{status}: {what}" if what else status


# A point's process: glibc's malloc asks for transparent huge pages for its large blocks
# (SystemC's 3 MB scratch heap, the frame buffers), ~1,000 fewer page faults a run.
POINT_ENV = dict(os.environ, GLIBC_TUNABLES=":".join(t for t in (os.environ.get("GLIBC_TUNABLES"), "glibc.malloc.hugetlb=1") if t))


def run_lensvp(lensvp, platform, options, stats_path):
    """Runs one simulation; returns (exit status, stats or None, error line or None, argv).  A
    memory point is `lensvp memory ... --json`: its figures are the point's stats."""
    memory = platform == study_mod.MEMORY
    args = [lensvp] + study_mod.run_args(platform, options)
    args += ["--json"] if memory else ["--quiet", "--force", "--stats", stats_path]
    if options.get("series") is True:  # beside the stats: series.csv (a search's probes: series_<value>.csv)
        series = os.path.join(os.path.dirname(stats_path), study_mod.SERIES_FILE) \
            if os.path.basename(stats_path) == "stats.json" else _series_path(stats_path)
        args += ["--series", series]
    if os.path.exists(stats_path):
        os.remove(stats_path)
    proc = subprocess.run(args, stdout=subprocess.PIPE if memory else subprocess.DEVNULL, stderr=subprocess.PIPE,
                          text=True, env=POINT_ENV)
    if proc.returncode != 0:
        return proc.returncode, None, _error_line(proc), args
    if memory:
        write_whole(stats_path, proc.stdout)
    with open(stats_path) as f:
        return 0, json.load(f), None, args


CLOCK_PATHS = ("clock_mhz", "clock.core_mhz")


def normalise(s):
    """One form for both searches: the old `{clock_mhz: {low, high, tolerance|grid}}` (study.py
    keeps its dict, so its points keep their IDs) is the general search of the clock with goal
    min, holds `underruns == 0`, and confirming runs at any clock above 0."""
    if "param" in s:
        g = dict(s)
        g["legacy"] = False
        lim = s.get("limits") or [None, None]
        g["allowed"] = lambda v: (lim[0] is None or v >= lim[0] - 1e-9) and (lim[1] is None or v <= lim[1] + 1e-9)
        g["positive"] = False
    else:
        g = {"param": s["option"], "path": "clock.core_mhz", "kind": "real", "goal": "min", "holds": holds_mod.DEFAULT,
             "low": s["low"], "high": s["high"], "tolerance": s["tolerance"], "legacy": True,
             "allowed": lambda v: v > 0, "positive": True}
        if "grid" in s:
            g["grid"] = s["grid"]
    g["clock"] = g["path"] in CLOCK_PATHS or g["param"] in CLOCK_PATHS
    g["tree"] = holds_mod.parse(g["holds"])
    return g


class _Prober:
    """valid(value): the run with the searched parameter at that value finished and the search's
    `holds` is true of its stats (default: zero underruns).  A refused value (exit 2: e.g. a clock
    the board cannot take without an output FIFO) is not valid; a crash, or a `holds` that names a
    stat the run does not have, fails the point."""

    def __init__(self, lensvp, point, workdir, spec):
        self.lensvp, self.point, self.workdir, self.s = lensvp, point, workdir, spec
        self.probes, self.runs = [], {}

    def name(self, v):
        return f"{self.s['param']} = {v}" + (" MHz" if self.s["clock"] else "")

    def run(self, value):
        value = value if isinstance(value, int) else round(value, 6)
        if value in self.runs:
            return self.runs[value]
        s = self.s
        setting = s["format"].replace("{}", study_mod.format_value(value)) if s.get("format") else value
        opts = dict(self.point["options"], **{s["param"]: setting})
        label = str(value) if isinstance(value, int) else f"{value:.6f}"
        path = os.path.join(self.workdir, f"{'clock' if s['clock'] else 'value'}_{label}.json")
        rc, stats, err, args = run_lensvp(self.lensvp, self.point["platform"], opts, path)
        if rc not in (0, 2):
            raise PointFailed(f"at {value} MHz: {err}" if s["legacy"] else f"at {self.name(value)}: {err}")
        flat = collect.flat_stats(stats) if stats else {}
        holds = None
        if rc == 0:
            try:
                holds = holds_mod.evaluate(s["tree"], flat)
            except holds_mod.HoldsError as e:
                raise PointFailed(f"holds '{s['holds']}' at {self.name(value)}: {e}")
        underruns = stats.get("underruns") if stats else None
        probe = {"value": value, "exit": rc, "holds": holds, "underruns": underruns, "error": err}
        if s["clock"]:
            probe["clock_mhz"] = value
        if s.get("format"):
            probe["setting"] = setting
        self.probes.append(probe)
        r = {"value": value, "clock": value, "valid": rc == 0 and holds is True, "stats": stats, "underruns": underruns,
             "error": err, "args": args, "path": path, "shown": holds_mod.show(s["tree"], flat)}
        self.runs[value] = r
        return r


def _what_fails(run):
    return f"is refused ({run['error']})" if run["error"] else f"has {run['underruns']} underruns"


def _why_not(run):
    return f"is refused ({run['error']})" if run["error"] else f"does not hold ({run['shown']})"


def search(lensvp, point, workdir):
    """The point's search: the smallest (goal min) or largest (goal max) value of one parameter
    for which `holds` is true, by bisection (to a tolerance) or on a grid, then confirmed with a
    run one step beyond it toward the goal (must not hold) and one step back (must hold).  Holding
    must be monotone: true at the range's far end (HI for min) and, for a tolerance search, false
    at its goal end (LO for min); a grid search may answer with its goal end when the grid step
    beyond it does not hold (or is outside what the parameter allows).  A search that never
    brackets, or whose answer the runs around it do not confirm, raises PointFailed with the
    reason.  Returns (the run at the answer, the result for point.json)."""
    s = normalise(point["search"])
    os.makedirs(workdir, exist_ok=True)
    p = _Prober(lensvp, point, workdir, s)
    toward = -1 if s["goal"] == "min" else 1  # the direction of the goal
    lo, hi = s["low"], s["high"]
    legacy, unit = s["legacy"], " MHz" if s["clock"] else ""
    what = ("a minimum clock" if legacy else
            f"the {'smallest' if s['goal'] == 'min' else 'largest'} {s['param']} for which '{s['holds']}'")
    far_end, goal_end = ("high", "low") if s["goal"] == "min" else ("low", "high")
    if "grid" in s:
        g = s["grid"]
        lo_n, hi_n = math.ceil(lo / g - 1e-9), math.floor(hi / g + 1e-9)
        if s["positive"]:
            lo_n = max(1, lo_n)
        if hi_n < lo_n:
            raise PointFailed(f"no multiple of {g}{unit} between {lo} and {hi}{unit}")
        integral = isinstance(g, int) and isinstance(lo, int)
        at = (lambda n: n * g) if integral else (lambda n: round(n * g, 6))
        far_n, goal_n = (hi_n, lo_n) if toward < 0 else (lo_n, hi_n)
        step_text = f"{g} MHz grid step" if legacy else f"grid step ({g}{unit})"
    else:
        tol = s["tolerance"]
        at = lambda x: x  # noqa: E731
        far_n, goal_n = (hi, lo) if toward < 0 else (lo, hi)
        step_text = f"tolerance ({tol}{unit})"
    far = p.run(at(far_n))
    if not far["valid"]:
        if legacy:
            raise PointFailed(f"not sustained even at {far['value']} MHz ({far['error'] or str(far['underruns']) + ' underruns'})")
        raise PointFailed(f"the search never brackets {what}: {p.name(far['value'])}, the range's {far_end} end, "
                          f"{_why_not(far)} - so nowhere in [{lo}, {hi}] if it is monotone: widen 'range' or check 'holds'")
    goal = p.run(at(goal_n))
    if goal["valid"] and "grid" not in s:
        if legacy:
            raise PointFailed(f"already no underruns at the search's low end, {lo} MHz: lower 'low'")
        raise PointFailed(f"the search never brackets {what}: it already holds at {p.name(goal['value'])}, the range's "
                          f"{goal_end} end ({goal['shown']}): widen 'range' past it")
    if goal["valid"]:
        best_n = goal_n
    else:
        good, bad = far_n, goal_n  # good holds, bad does not
        if "grid" in s:
            while abs(good - bad) > 1:
                mid = (good + bad) // 2
                good, bad = (mid, bad) if p.run(at(mid))["valid"] else (good, mid)
        else:
            while abs(good - bad) > tol:
                mid = (good + bad) / 2
                good, bad = (mid, bad) if p.run(mid)["valid"] else (good, mid)
        best_n = good
    # Confirm one step either side: the bisection's bracket is at most one step wide, so one
    # step toward the goal is at or past its failing end, and one step back must hold too.
    step = 1 if "grid" in s else tol
    best = p.run(at(best_n))
    beyond_v, within_v = at(best_n + toward * step), at(best_n - toward * step)
    beyond = p.run(beyond_v) if s["allowed"](beyond_v) else None
    within = p.run(within_v) if s["allowed"](within_v) else None
    # An answer that the runs around it do not confirm is no answer: what holds is not monotone
    # in the parameter (rc100 without an output FIFO holds only at whole multiples of the pixel
    # clock), and the bisection's answer is an artefact of where it probed.
    if within is not None and not within["valid"]:
        if legacy:
            raise PointFailed(f"the search did not bracket a minimum clock: {best['clock']} MHz has no underruns but one "
                              f"{step_text} above, {within['clock']} MHz, " + _what_fails(within) + " - what holds is not "
                              "monotone in the clock (a display path without an output FIFO holds only at whole multiples "
                              "of the pixel clock: search it with grid: 25.175, or give it an output_fifo)")
        raise PointFailed(f"the search did not bracket {what}: {p.name(best['value'])} holds but one {step_text} "
                          f"{'above' if toward < 0 else 'below'}, {within['value']}{unit}, {_why_not(within)} - what "
                          f"holds is not monotone in {s['param']}")
    if beyond is not None and beyond["valid"]:
        if legacy:
            raise PointFailed(f"the search did not bracket a minimum clock: one {step_text} below {best['clock']} MHz, "
                              f"{beyond['clock']} MHz, has no underruns either - what holds is not monotone in the clock")
        hint = f": it holds at the range's {goal_end} end, so widen 'range' past it" if best_n == goal_n else \
            f" - what holds is not monotone in {s['param']}"
        raise PointFailed(f"the search did not bracket {what}: one {step_text} {'below' if toward < 0 else 'above'} "
                          f"{p.name(best['value'])}, {beyond['value']}{unit}, holds too ({beyond['shown']}){hint}")
    result = {
        "param": s["param"], "goal": s["goal"], "holds": s["holds"], "value": best["value"],
        "step": s["grid"] if "grid" in s else tol, "grid": s.get("grid"), "tolerance": None if "grid" in s else tol,
        "beyond": beyond["value"] if beyond else None, "holds_beyond": beyond["valid"] if beyond else None,
        "refused_beyond": beyond["error"] if beyond else None,
        "within": within["value"] if within else None, "holds_within": within["valid"] if within else None,
        "refused_within": within["error"] if within else None,
        "confirmed": (within is None or within["valid"]) and (beyond is None or not beyond["valid"]),
        "runs": len(p.probes), "probes": p.probes,
    }
    if s.get("format"):
        result["setting"] = s["format"].replace("{}", study_mod.format_value(best["value"]))
    if s["clock"] and s["goal"] == "min":
        # The minimum-clock search's own columns (results.csv, the report), as before.
        result.update({
            "option": s["param"], "tolerance": s["grid"] if "grid" in s else tol,
            "min_clock_mhz": best["value"],
            "clock_above_mhz": within["value"] if within else None,
            "underruns_above": within["underruns"] if within else None,
            "refused_above": within["error"] if within else None,
            "clock_below_mhz": beyond["value"] if beyond else None,
            "underruns_below": beyond["underruns"] if beyond else None,
            "refused_below": beyond["error"] if beyond else None,
        })
    return best, result


def search_clock(lensvp, point, workdir):
    """The minimum-clock search (`search: {clock_mhz: {...}}`): the general search of the clock."""
    return search(lensvp, point, workdir)


def run_point(params_path, point_path, lensvp):
    with open(params_path) as f:
        point = json.load(f)
    d = os.path.dirname(point_path)
    stats_path = os.path.join(d, "stats.json")
    err_path = os.path.join(d, "error.txt")
    for stale in (err_path, stats_path, os.path.join(d, study_mod.SERIES_FILE)):
        if os.path.exists(stale):
            os.remove(stale)
    try:
        if point.get("search"):
            best, result = search(lensvp, point, os.path.join(d, "search"))
            os.replace(best["path"], stats_path)
            best_series = _series_path(best["path"])
            if os.path.exists(best_series):
                os.replace(best_series, os.path.join(d, study_mod.SERIES_FILE))
            args, extra = best["args"], {"search": result}
        else:
            rc, stats, err, args = run_lensvp(lensvp, point["platform"], point["options"], stats_path)
            if rc != 0:
                raise PointFailed(err)
            extra = {}
    except PointFailed as e:
        with open(err_path, "w") as f:
            f.write(str(e) + "\n")
        raise
    out = dict(point, status="ok", command=args[1:], stats="stats.json", **extra)
    write_whole(point_path, json.dumps(out, indent=2))
