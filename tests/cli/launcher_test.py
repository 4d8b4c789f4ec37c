#!/usr/bin/env python3
"""`lensvp` (the launcher, platform/cli/launcher.cpp) answers as lensvp-main does.

  launcher_test.py LENSVP
--help, every CMD --help and --version: the same bytes as lensvp-main prints (each under its
own program name); any other command line goes to lensvp-main unchanged (output and exit
status); without lensvp-main beside it the launcher says so in one line, exit 2; lensvp-main runs
with the launcher's glibc malloc tunables added to GLIBC_TUNABLES, a user's own kept and winning.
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
        # A stand-in lensvp-main that shows the environment and arguments it was given.
        with open(os.path.join(tmp, "lensvp-main"), "w") as f:
            f.write('#!/bin/sh\necho "$GLIBC_TUNABLES"\necho "$@"\nexit 7\n')
        os.chmod(os.path.join(tmp, "lensvp-main"), 0o755)
        ours = "glibc.malloc.hugetlb=1:glibc.malloc.top_pad=8388608"
        for given, want in [(None, ours), ("glibc.rtld.nns=2", "glibc.rtld.nns=2:" + ours),
                            ("glibc.malloc.top_pad=0", "glibc.malloc.top_pad=0:glibc.malloc.hugetlb=1"),
                            ("glibc.malloc.hugetlb=0:glibc.malloc.top_pad=1", "glibc.malloc.hugetlb=0:glibc.malloc.top_pad=1")]:
            env = {k: v for k, v in os.environ.items() if k != "GLIBC_TUNABLES"}
            if given is not None:
                env["GLIBC_TUNABLES"] = given
            p = subprocess.run([alone, "run", "--frames", "1"], capture_output=True, text=True, env=env)
            if (p.returncode, p.stdout) != (7, f"{want}\nrun --frames 1\n"):
                bad.append(f"GLIBC_TUNABLES={given!r}: lensvp-main got {p.stdout!r}, exit {p.returncode} "
                           f"(want {want!r}, the arguments unchanged and its exit 7)")
    if bad:
        sys.exit("\n".join(bad))
    print(f"{len(answered)} answers as lensvp-main's, {len(passed)} command lines passed through")


if __name__ == "__main__":
    main()
