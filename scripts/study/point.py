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

import study as study_mod
from whole_file import write_whole


class PointFailed(Exception):
    pass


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
    if options.get("series") is True:  # beside the stats: series.csv (a search's probes: series_<clock>.csv)
        base = os.path.basename(stats_path)
        name = study_mod.SERIES_FILE if base == "stats.json" else "series_" + base[len("clock_"):-len(".json")] + ".csv"
        args += ["--series", os.path.join(os.path.dirname(stats_path), name)]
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


class _Prober:
    """valid(clock): the run at that clock finished with zero underruns.  A refused clock
    (exit 2: e.g. a clock the board cannot take without an output FIFO) is not valid; a crash
    fails the point."""

    def __init__(self, lensvp, point, workdir):
        self.lensvp, self.point, self.workdir = lensvp, point, workdir
        self.probes, self.runs = [], {}

    def run(self, clock):
        clock = round(clock, 6)
        if clock in self.runs:
            return self.runs[clock]
        opts = dict(self.point["options"], **{self.point["search"]["option"]: clock})
        path = os.path.join(self.workdir, f"clock_{clock:.6f}.json")
        rc, stats, err, args = run_lensvp(self.lensvp, self.point["platform"], opts, path)
        if rc not in (0, 2):
            raise PointFailed(f"at {clock} MHz: {err}")
        underruns = stats["underruns"] if stats else None
        self.probes.append({"clock_mhz": clock, "exit": rc, "underruns": underruns, "error": err})
        r = {"clock": clock, "valid": rc == 0 and underruns == 0, "stats": stats, "underruns": underruns,
             "error": err, "args": args, "path": path}
        self.runs[clock] = r
        return r


def _what_fails(run):
    return f"is refused ({run['error']})" if run["error"] else f"has {run['underruns']} underruns"


def search_clock(lensvp, point, workdir):
    s = point["search"]
    os.makedirs(workdir, exist_ok=True)
    p = _Prober(lensvp, point, workdir)
    tol = s["tolerance"]
    if "grid" in s:
        g = s["grid"]
        lo_n, hi_n = max(1, math.ceil(s["low"] / g - 1e-9)), math.floor(s["high"] / g + 1e-9)
        if hi_n < lo_n:
            raise PointFailed(f"no multiple of {g} MHz between {s['low']} and {s['high']} MHz")
        at = lambda n: round(n * g, 6)
        top = p.run(at(hi_n))
        if not top["valid"]:
            raise PointFailed(f"not sustained even at {at(hi_n)} MHz ({top['error'] or str(top['underruns']) + ' underruns'})")
        if p.run(at(lo_n))["valid"]:
            best_n = lo_n
        else:
            lo, hi = lo_n, hi_n  # lo not valid, hi valid
            while hi - lo > 1:
                mid = (lo + hi) // 2
                if p.run(at(mid))["valid"]:
                    hi = mid
                else:
                    lo = mid
            best_n = hi
        best = p.run(at(best_n))
        above = p.run(at(best_n + 1))
        below = p.run(at(best_n - 1)) if best_n - 1 >= 1 else None
    else:
        lo, hi = float(s["low"]), float(s["high"])
        top = p.run(hi)
        if not top["valid"]:
            raise PointFailed(f"not sustained even at {hi} MHz ({top['error'] or str(top['underruns']) + ' underruns'})")
        if p.run(lo)["valid"]:
            raise PointFailed(f"already no underruns at the search's low end, {lo} MHz: lower 'low'")
        while hi - lo > tol:
            mid = (lo + hi) / 2
            if p.run(mid)["valid"]:
                hi = mid
            else:
                lo = mid
        # Confirm one tolerance either side: the bisection's bracket (lo, hi] is at most tol
        # wide, so hi - tol is at or below lo (must have underruns) and hi + tol above it.
        best = p.run(hi)
        above = p.run(hi + tol)
        below = p.run(hi - tol) if hi - tol > 0 else None
    # A minimum that the runs around it do not confirm is no minimum: the underruns are not
    # monotone in the clock (rc100 without an output FIFO holds only at whole multiples of the
    # pixel clock), and the bisection's answer is an artefact of where it probed.
    step = f"{s['grid']} MHz grid step" if "grid" in s else f"tolerance ({tol} MHz)"
    if not above["valid"]:
        raise PointFailed(f"the search did not bracket a minimum clock: {best['clock']} MHz has no underruns but one "
                          f"{step} above, {above['clock']} MHz, " + _what_fails(above) + " - what holds is not "
                          "monotone in the clock (a display path without an output FIFO holds only at whole multiples "
                          "of the pixel clock: search it with grid: 25.175, or give it an output_fifo)")
    if below is not None and below["valid"]:
        raise PointFailed(f"the search did not bracket a minimum clock: one {step} below {best['clock']} MHz, "
                          f"{below['clock']} MHz, has no underruns either - what holds is not monotone in the clock")
    result = {
        "option": s["option"], "tolerance": tol, "grid": s.get("grid"),
        "min_clock_mhz": best["clock"],
        "clock_above_mhz": above["clock"], "underruns_above": above["underruns"],
        "refused_above": above["error"],
        "clock_below_mhz": below["clock"] if below else None,
        "underruns_below": below["underruns"] if below else None,
        "refused_below": below["error"] if below else None,
        "confirmed": above["valid"] and (below is None or not below["valid"]),
        "runs": len(p.probes), "probes": p.probes,
    }
    return best, result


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
            best, result = search_clock(lensvp, point, os.path.join(d, "search"))
            os.replace(best["path"], stats_path)
            best_series = best["path"].replace("clock_", "series_")[:-len(".json")] + ".csv"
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
