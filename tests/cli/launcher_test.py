#!/usr/bin/env python3
"""`lensvp` (the launcher, platform/cli/launcher.cpp) answers as lensvp-main does.

  launcher_test.py LENSVP
--help, every CMD --help and --version: the same bytes as lensvp-main prints (each under its
own program name); any other command line goes to lensvp-main unchanged (output and exit
status); without lensvp-main beside it the launcher says so in one line, exit 2.
"""
import os
import shutil
import subprocess
import sys
import tempfile

COMMANDS = ["lut", "correct", "run", "calibrate", "mesh", "energy"]


def run(prog, *args, argv0=None):
    p = subprocess.run([argv0 or prog, *args], executable=prog, capture_output=True, text=True)
    return p.returncode, p.stdout, p.stderr


def main():
    launcher = os.path.abspath(sys.argv[1])
    main_bin = os.path.join(os.path.dirname(launcher), "lensvp-main")
    bad = []
    answered = [["--help"], ["-h"], ["--version"]] + [[c, "--help"] for c in COMMANDS] + [[c, "-h"] for c in COMMANDS]
    for args in answered:
        # The same program name for both, as a user's shell would pass it.
        want = run(main_bin, *args, argv0="lensvp")
        got = run(launcher, *args, argv0="lensvp")
        if got != want:
            bad.append(f"lensvp {' '.join(args)}: launcher {got[0]} {got[1][:200]!r}, lensvp-main {want[0]} {want[1][:200]!r}")
    passed = [["run", "--frames", "0"], ["nonsense"], ["run", "--platform", "rc100", "--frames", "1", "--quiet"],
              ["lut"], ["run", "--help", "--frames", "2"], []]
    for args in passed:
        want, got = run(main_bin, *args, argv0="lensvp"), run(launcher, *args, argv0="lensvp")
        if got != want:
            bad.append(f"lensvp {' '.join(args)}: launcher {got}, lensvp-main {want}")
    with tempfile.TemporaryDirectory() as tmp:
        alone = os.path.join(tmp, "lensvp")
        shutil.copy(launcher, alone)
        rc, out, err = run(alone, "run", "--frames", "1")
        if rc != 2 or "lensvp-main" not in err or err.count("\n") != 1:
            bad.append(f"launcher without lensvp-main: exit {rc}, stderr {err!r} (want exit 2 and one line naming it)")
        rc, out, err = run(alone, "--help")
        if rc != 0 or "Subcommands:" not in out:
            bad.append(f"launcher without lensvp-main, --help: exit {rc}, {out[:100]!r}")
    if bad:
        sys.exit("\n".join(bad))
    print(f"{len(answered)} answers as lensvp-main's, {len(passed)} command lines passed through")


if __name__ == "__main__":
    main()
