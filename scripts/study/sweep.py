"""lensvp sweep STUDY.yaml [-j N] [--out DIR] [--force] [--dry-run] [--profile DIR] [-- SNAKEMAKE ARGS]

Expands the study into design points, writes each point's parameters under OUT/points/ID/
and runs the Snakemake workflow (Snakefile beside this file) over them: `-j N` is Snakemake's
`--cores N`, `--profile DIR` a Snakemake profile (profiles/slurm: a Slurm cluster).  A point
whose parameters and lensvp binary are unchanged since it last succeeded is not run again.
Writes OUT/results.csv; exit 0 when every point succeeded, 1 when some failed (listed with
their errors), 2 for a bad study file or command line.
"""

import argparse
import csv
import hashlib
import json
import os
import shutil
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import collect  # noqa: E402
import study as study_mod  # noqa: E402
from whole_file import write_whole  # noqa: E402


def fail(msg, code=2):
    print(f"lensvp sweep: {msg}", file=sys.stderr)
    sys.exit(code)


def file_hash(path):
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def binary_identity(lensvp):
    """The binary, the lensvp-main the launcher runs and the plugin it loads for image/video files:
    a rebuild of any re-runs points."""
    ident = {"lensvp": file_hash(lensvp)}
    main = os.path.join(os.path.dirname(lensvp), "lensvp-main")
    if os.path.basename(lensvp) != "lensvp-main" and os.path.exists(main):
        ident["lensvp_main"] = file_hash(main)
    plugin = os.path.join(os.path.dirname(lensvp), "liblensvp_media.so")
    if os.path.exists(plugin):
        ident["media_plugin"] = file_hash(plugin)
    return ident


def write_if_changed(path, text):
    """Leaves an unchanged file alone, so its time stamp tells Snakemake the point is done."""
    if os.path.exists(path):
        with open(path) as f:
            if f.read() == text:
                return False
    write_whole(path, text)
    return True


def main(argv):
    ap = argparse.ArgumentParser(prog="lensvp sweep", description="run a design-space study (Snakemake)")
    ap.add_argument("study", help="study file (YAML)")
    ap.add_argument("-j", "--jobs", type=int, default=1, help="points run at once (Snakemake --cores), default 1")
    ap.add_argument("--out", help="output directory (default: out/sweep-NAME)")
    ap.add_argument("--force", action="store_true", help="use an --out directory that holds another study")
    ap.add_argument("--dry-run", action="store_true", help="list the jobs Snakemake would run, run nothing")
    ap.add_argument("--profile", help="Snakemake profile directory (e.g. scripts/study/profiles/slurm)")
    ap.add_argument("--lensvp", default=os.environ.get("LENSVP", ""), help="lensvp binary (default: build/lensvp)")
    ap.add_argument("--quiet", action="store_true", help="no Snakemake progress, only the summary")
    ap.add_argument("--max-points", type=int, default=study_mod.MAX_POINTS,
                    help=f"refuse a study of more points (counted before anything is written), default {study_mod.MAX_POINTS}")
    ap.add_argument("snakemake_args", nargs="*", help="after --: more Snakemake options")
    try:
        a = ap.parse_args(argv)
    except SystemExit as e:
        sys.exit(0 if e.code == 0 else 2)
    if a.jobs < 1:
        fail(f"-j must be at least 1, not {a.jobs}")
    if a.max_points < 1:
        fail(f"--max-points must be at least 1, not {a.max_points}")
    lensvp = a.lensvp or os.path.join(os.path.dirname(os.path.dirname(HERE)), "build", "lensvp")
    if not os.access(lensvp, os.X_OK):
        fail(f"no lensvp binary at '{lensvp}' (build it, or pass --lensvp)")
    lensvp = os.path.abspath(lensvp)
    try:
        st = study_mod.load(a.study, lensvp)
        points = study_mod.points(st, a.max_points)
    except study_mod.StudyError as e:
        fail(str(e))
    out = os.path.abspath(a.out or os.path.join("out", "sweep-" + st["name"]))

    # The output directory: new, empty, or a previous run of the same study.
    marker = os.path.join(out, "study.json")
    if os.path.isdir(out) and os.listdir(out) and not a.force:
        if not os.path.exists(marker):
            fail(f"'{out}' exists and is not a sweep's output; pass --force to use it anyway")
        with open(marker) as f:
            prev = json.load(f)
        if prev.get("name") != st["name"]:
            fail(f"'{out}' holds the results of study '{prev.get('name')}', not '{st['name']}'; "
                 "pass --force or another --out")
    elif os.path.exists(out) and not os.path.isdir(out):
        fail(f"'{out}' is a file, not a directory")
    os.makedirs(os.path.join(out, "points"), exist_ok=True)
    if a.force and os.path.exists(marker):
        with open(marker) as f:
            if json.load(f).get("name") != st["name"]:
                shutil.rmtree(os.path.join(out, "points"))
                os.makedirs(os.path.join(out, "points"))

    ident = binary_identity(lensvp)
    for p in points:
        d = os.path.join(out, "points", p["id"])
        os.makedirs(d, exist_ok=True)
        write_if_changed(os.path.join(d, "params.json"), json.dumps(dict(p, binary=ident), indent=2, sort_keys=True) + "\n")
    with open(a.study) as f:
        source = f.read()
    write_if_changed(marker, json.dumps({"name": st["name"], "study_file": st["path"], "description": st["description"],
                                          "parts": st["parts"], "plots": st["plots"], "pareto": st["pareto"],
                                          "lensvp": lensvp, "source": source}, indent=2) + "\n")
    plan = {"points": [p["id"] for p in points], "axes": study_mod.axis_names(st)}
    write_if_changed(os.path.join(out, "plan.json"), json.dumps(plan, indent=2) + "\n")

    done_before = {p["id"] for p in points if up_to_date(out, p["id"])}
    snakemake = shutil.which("snakemake")
    if not snakemake:
        fail("snakemake not found on PATH: install Debian's snakemake (scripts/deps does)")
    cmd = [snakemake, "--snakefile", os.path.join(HERE, "Snakefile"), "--directory", out,
           "--config", f"out={out}", f"lensvp={lensvp}", "--keep-going", "--rerun-incomplete",
           "--scheduler", "greedy", "--rerun-triggers", "mtime"]
    if not a.profile:
        # Locally, a point job runs in a thread of this Snakemake (a `run:` job otherwise starts a
        # Snakemake process of its own: ~3 s a point).
        cmd += ["--force-use-threads"]
    if a.profile:
        cmd += ["--profile", os.path.abspath(a.profile)]
    else:
        cmd += ["--cores", str(a.jobs)]
    if a.dry_run:
        cmd += ["--dry-run"]
    elif a.quiet:
        cmd += ["--quiet", "all"]
    cmd += a.snakemake_args
    log = os.path.join(out, "snakemake.log")
    print(f"lensvp sweep: {st['name']}: {len(points)} points ({len(done_before)} already done) in {out}",
          file=sys.stderr)
    env = dict(os.environ, PYTHONDONTWRITEBYTECODE="1")
    if a.dry_run:
        sys.exit(subprocess.run(cmd, env=env).returncode)
    with open(log, "w") as logf:
        proc = subprocess.run(cmd, env=env, stdout=logf if a.quiet else None, stderr=subprocess.STDOUT if a.quiet else None)

    csv_path = os.path.join(out, "results.csv")
    rows = collect.write_csv(out, csv_path)  # also when points failed (Snakemake did not get to it)
    failed = [r for r in rows if r["status"] != "ok"]
    ran = len(points) - len(done_before) - len(failed)
    print(f"lensvp sweep: {len(rows) - len(failed)} of {len(rows)} points done ({ran} run now, "
          f"{len(done_before)} skipped: same parameters and binary), {len(failed)} failed; {csv_path}")
    for r in failed:
        axes = " ".join(f"{k}={r[k]}" for k in plan["axes"] if k in r)
        print(f"  FAILED {r['point']} [{r['part']}] {axes}: {r['error'] or r['status']}")
    if failed:
        sys.exit(1)
    if proc.returncode != 0:
        fail(f"snakemake failed (exit {proc.returncode}); see {log}" if a.quiet else f"snakemake failed (exit {proc.returncode})", 1)
    sys.exit(0)


def up_to_date(out, pid):
    d = os.path.join(out, "points", pid)
    res, par = os.path.join(d, "point.json"), os.path.join(d, "params.json")
    return os.path.exists(res) and os.path.getmtime(res) >= os.path.getmtime(par)


if __name__ == "__main__":
    # Whatever the file system or the user does, one line and a status, never a traceback.
    try:
        main(sys.argv[1:])
    except KeyboardInterrupt:
        fail("interrupted (SIGINT): the points done are kept; the same command resumes", 130)
    except OSError as e:
        fail(f"'{e.filename}': {e.strerror or e}" if e.filename else str(e))
    except (ValueError, KeyError, csv.Error) as e:  # a damaged file of a results directory
        fail(f"a damaged file in the results directory ({type(e).__name__}: {' '.join(str(e).split())})")
