"""lensvp studies from Python (a notebook, a script): a sweep's results as a pandas DataFrame,
and one design point run and its stats returned.

    import sys; sys.path.insert(0, "scripts/study")     # or PYTHONPATH=scripts/study
    import lensvp_study as ls
    df = ls.load("out/sweep-smallest_hd720")            # results.csv: one row a point
    df[["part", "search_param", "search_value", "multipliers.total"]]
    stats = ls.run_point("hd720", {"output_fifo.depth": 377}, frames=2)
    stats["underruns"]                                  # 1440: one pixel short of 378

`load(DIR)` reads `DIR/results.csv` (what `lensvp sweep` writes): numbers are numbers (int64 or
float64; NaN where a point has no value), `true`/`false` columns are booleans (dtype bool;
object with None where a point has none), text stays text.  `run_point(platform, params, **options)` runs one
`lensvp run` (a temporary directory; nothing is left behind) and returns its `--stats` as the
nested dict lensvp writes (`flat=True`: flattened like results.csv's columns,
`bram_blocks.total`).  Names are those a study takes (`lensvp params --platform NAME`): a dict
for parameters by path (`{"output_fifo.depth": 378}`), keyword arguments for aliases and run
options (`frames=2`, `clock_mhz=96.5`, `interp="cache2"`, `quality=True`); in a keyword `__`
stands for `.` (`output_fifo__depth=378`).  Errors: `StudyError` (a name the board does not
have, a directory that is no sweep's), `PointFailed` (lensvp refused or failed the run: its
one-line message).
"""

import os
import tempfile

import collect
import point as point_mod
import study as study_mod
from point import PointFailed  # noqa: F401  (re-exported: ls.PointFailed)
from study import StudyError  # noqa: F401

__all__ = ["load", "run_point", "flat", "StudyError", "PointFailed"]

_BOOLS = {"true": True, "false": False}


def load(out_dir):
    """The sweep in OUT_DIR (`lensvp sweep --out`, default out/sweep-NAME) as a pandas DataFrame."""
    import pandas as pd  # (Debian's python3-pandas; only load needs it)
    out_dir = os.fspath(out_dir)
    csv_path = os.path.join(out_dir, "results.csv")
    if not os.path.isdir(out_dir):
        raise StudyError(f"{out_dir}: no such directory (a sweep's output: lensvp sweep STUDY.yaml --out DIR)")
    if not os.path.isfile(csv_path):
        what = "a sweep's output without results.csv (run lensvp sweep again to collect it)" \
            if os.path.exists(os.path.join(out_dir, "plan.json")) else "not a sweep's output directory"
        raise StudyError(f"{out_dir}: {what}")
    # Everything as text first: "" is missing, true/false booleans, then numbers where every value is one.
    try:
        df = pd.read_csv(csv_path, dtype=str, keep_default_na=False)
    except (pd.errors.ParserError, pd.errors.EmptyDataError, UnicodeDecodeError) as e:
        raise StudyError(f"{csv_path}: not a sweep's results ({type(e).__name__}: {' '.join(str(e).split())})")
    for col in df.columns:
        values = df[col]
        present = values[values != ""]
        if present.empty:
            df[col] = pd.Series([float("nan")] * len(df), index=df.index)
        elif present.isin(list(_BOOLS)).all():
            df[col] = values.map(lambda v: _BOOLS.get(v))
        else:
            nums = pd.to_numeric(present, errors="coerce")
            if nums.notna().all():
                df[col] = pd.to_numeric(values.replace("", float("nan")))
    return df


def _names(platform, params, options, lensvp):
    names = study_mod.catalog(lensvp)
    if platform not in names:
        raise StudyError(f"unknown platform {platform!r} (one of {', '.join(names)})")
    known = names[platform]
    merged = {}
    if params is not None:
        if not isinstance(params, dict):
            raise StudyError(f"params must be a dict of name to value (e.g. {{'output_fifo.depth': 378}}), not {params!r}")
        merged.update(params)
    for key, value in options.items():
        name = key if key in known else key.replace("__", ".")
        if name in merged:
            raise StudyError(f"'{name}' given twice (in params and as {key}=)")
        merged[name] = value
    for name, value in merged.items():
        if name in ("stats", "out", "force", "quiet"):
            raise StudyError(f"'{name}' belongs to run_point itself (it writes and reads the stats)")
        study_mod.check_option(platform, name, "run_point", lensvp)
        study_mod.check_scalar(value, f"run_point {name}")
        study_mod.check_flag(name, value, f"run_point {name}")
    return merged


def run_point(platform, params=None, *, lensvp=None, flat=False, **options):
    """Runs one point (`lensvp run --platform PLATFORM ...`) and returns its stats."""
    lensvp = os.path.abspath(lensvp or study_mod.default_lensvp())
    if not os.access(lensvp, os.X_OK):
        raise StudyError(f"no lensvp binary at '{lensvp}' (build it, pass lensvp=, or set $LENSVP)")
    opts = _names(platform, params, options, lensvp)
    with tempfile.TemporaryDirectory(prefix="lensvp_point_") as d:
        rc, stats, err, _ = point_mod.run_lensvp(lensvp, platform, opts, os.path.join(d, "stats.json"))
    if rc != 0:
        raise PointFailed(err)
    return collect.flat_stats(stats) if flat else stats


def flat(stats):
    """A run's nested stats flattened as results.csv's columns (`bram_blocks.total`, `bank_utilisation.0`)."""
    return collect.flat_stats(stats)
