#!/usr/bin/env python3
"""Displayed frames are bit for bit what they were: a fixed set of whole-board runs against the
checksums recorded in checksums.json (every displayed frame's FNV-1a 64, and the counters a
bit-exact model must also keep: three-point pixels, underruns, torn frames, reads a pixel).

  golden_test.py LENSVP CASE          run one case, exit 1 naming what differs
  golden_test.py LENSVP --list        the case names
  golden_test.py LENSVP --record      re-record every case (only for a change that is meant to
                                      change the displayed frames; say so in the commit)

A speed-up (a faster interpolator, SIMD rows, a decode-ahead thread) must leave every case as
it is.  Key scripts and the input image are made here, so the cases need nothing but LENSVP.
"""
import json
import os
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
RECORD = os.path.join(HERE, "checksums.json")
KEYS = "# time_ms key\n30 +\n55 +\n80 -\n120 +\n"

# name -> run options ({keys} is replaced by a key script's path).
CASES = {
    # rc100, immediate swap: 150 frames at 60 fps of a 25 fps source, so torn frames included.
    "rc100_cache1": ["--platform", "rc100", "--frames", "150"],
    "rc100_cache2": ["--platform", "rc100", "--frames", "60", "--interp", "cache2"],
    "rc100_four": ["--platform", "rc100", "--frames", "30", "--interp", "four"],
    "rc100_vsync": ["--platform", "rc100", "--frames", "60", "--swap", "vsync"],
    # Strong distortion off centre: three-point pixels, aliases, jumps.
    "rc100_k04_edge_offcentre": ["--platform", "rc100", "--frames", "30", "--k", "0.4", "--centre", "250,300",
                            "--norm", "edge"],
    "rc100_cache2_k09": ["--platform", "rc100", "--frames", "20", "--interp", "cache2", "--k", "0.9"],
    # Too slow a clock: underruns.
    "rc100_slow_clock": ["--platform", "rc100", "--frames", "30", "--clock-mhz", "18", "--output-fifo", "512"],
    "rc100_fifo": ["--platform", "rc100", "--frames", "40", "--output-fifo", "64", "--clock-mhz", "26"],
    # The firmware boots the board and steps k with key presses (the mapping changes mid-run).
    "rc100_firmware_keys": ["--platform", "rc100", "--frames", "40", "--firmware", "--keys", "{keys}"],
    "hd720": ["--platform", "hd720", "--frames", "20"],
    "hd720_p60": ["--platform", "hd720", "--frames", "10", "--fps", "60"],
    "hd720_grey": ["--platform", "hd720", "--frames", "10", "--channels", "1"],
    "hd720_filters": ["--platform", "hd720", "--frames", "10", "--taps", "5", "--phases", "32", "--window", "hann",
                      "--line-buffer", "25"],
}
KEPT = ["output_checksums", "three_point_pixels", "underruns", "torn_frames", "framestore_reads_per_pixel",
        "output_frames", "input_frames", "k_end"]


def run_case(lensvp, name, tmp):
    keys = os.path.join(tmp, "keys.txt")
    with open(keys, "w") as f:
        f.write(KEYS)
    stats = os.path.join(tmp, name + ".json")
    args = [a.replace("{keys}", keys) for a in CASES[name]]
    p = subprocess.run([lensvp, "run", *args, "--quiet", "--stats", stats, "--force"], capture_output=True, text=True)
    if p.returncode != 0:
        sys.exit(f"{name}: lensvp run {' '.join(args)} exited {p.returncode}: {p.stderr.strip()}")
    with open(stats) as f:
        s = json.load(f)
    return {k: s[k] for k in KEPT if k in s}


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    lensvp, what = sys.argv[1], sys.argv[2]
    if what == "--list":
        print("\n".join(CASES))
        return
    with tempfile.TemporaryDirectory() as tmp:
        if what == "--record":
            rec = {name: run_case(lensvp, name, tmp) for name in CASES}
            with open(RECORD, "w") as f:
                json.dump(rec, f, indent=1, sort_keys=True)
                f.write("\n")
            print(f"recorded {len(rec)} cases in {RECORD}")
            return
        if what not in CASES:
            sys.exit(f"no case {what!r}; the cases are {', '.join(CASES)}")
        with open(RECORD) as f:
            want = json.load(f)[what]
        got = run_case(lensvp, what, tmp)
    bad = []
    for k in sorted(set(want) | set(got)):
        w, g = want.get(k), got.get(k)
        if k == "output_checksums" and w != g and w and g:
            first = next((i for i, (a, b) in enumerate(zip(w, g)) if a != b), min(len(w), len(g)))
            bad.append(f"output_checksums: first differs at displayed frame {first} of {len(w)} "
                       f"(recorded {w[first] if first < len(w) else '-'}, now {g[first] if first < len(g) else '-'})")
        elif w != g:
            bad.append(f"{k}: recorded {w}, now {g}")
    if bad:
        sys.exit(f"{what}: lensvp run {' '.join(CASES[what])}\n  " + "\n  ".join(bad))
    print(f"{what}: {len(got.get('output_checksums', []))} displayed frames as recorded")


if __name__ == "__main__":
    main()
