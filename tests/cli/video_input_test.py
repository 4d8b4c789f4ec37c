#!/usr/bin/env python3
"""A video file as `lensvp run --input`, frames decoded ahead on a worker thread (--input-ahead):
the displayed frames are the same as when the simulation thread decodes them itself.

  (CLIPS: the directory make_clips wrote the clips into; WORKDIR: a scratch directory)
  video_input_test.py LENSVP CLIPS WORKDIR CLIP   one clip (make_clips' name, e.g. mjpg_pal) on both
                                                       boards: --input-ahead 0, 1 and the default give the
                                                       same checksums of every displayed frame, the same
                                                       summary and stderr; the clip moves and loops
  video_input_test.py LENSVP CLIPS WORKDIR blank  a clip of empty frames (raw_blank: all of one colour)
                                                       is run, with one warning that it holds no picture;
                                                       the other clips get none
  video_input_test.py LENSVP CLIPS WORKDIR stop   SIGINT stops a video run at a frame boundary (the
                                                       worker joined: exit 130, the summary, --stats); a run
                                                       shorter than the clip ends normally
"""
import json
import os
import shutil
import signal
import subprocess
import sys
import time

CLIP_FRAMES = 48  # make_clips' default
# Output frames a board needs to show more than the clip: rc100 shows 25 input frames a second at
# 59.94, hd720 50 at 50.
FRAMES = {"rc100": 130, "hd720": 60}
NO_PICTURE = "the file holds no picture"


def fail(msg):
    sys.exit("FAIL: " + msg)


def run(lensvp, work, board, clip, ahead, tag):
    stats = os.path.join(work, f"{board}_{tag}.json")
    args = [lensvp, "run", "--platform", board, "--input", clip, "--frames", str(FRAMES[board]), "--stats", stats,
            "--force"]
    if ahead is not None:
        args += ["--input-ahead", str(ahead)]
    p = subprocess.run(args, capture_output=True, text=True, cwd=work, timeout=600)
    if p.returncode != 0:
        fail(f"{' '.join(args)} exited {p.returncode}: {p.stdout}{p.stderr}")
    with open(stats) as f:
        s = json.load(f)
    # The summary without its wall-clock figures.
    summary = [l for l in p.stdout.splitlines() if "wall" not in l]
    return s, summary, p.stderr


def check_clip(lensvp, clips, work, name):
    clip = os.path.join(clips, name + ".avi")
    for board in ("rc100", "hd720"):
        base, base_summary, base_err = run(lensvp, work, board, clip, 0, "inline")
        if NO_PICTURE in base_err:
            fail(f"{name} {board}: a clip with a picture is reported as none: {base_err}")
        if " @ 0x" in base_err:
            fail(f"{name} {board}: the codec's messages reached stderr: {base_err}")
        if base["input_frames"] <= CLIP_FRAMES:
            fail(f"{board}: only {base['input_frames']} input frames, the clip does not loop")
        for ahead in (1, None):
            s, summary, err = run(lensvp, work, board, clip, ahead, f"ahead{ahead}")
            what = f"{name} {board} --input-ahead {ahead if ahead is not None else 'default'}"
            for key in ("output_checksums", "output_sources", "input_frames", "torn_frames", "underruns"):
                if s[key] != base[key]:
                    fail(f"{what}: {key} differs from --input-ahead 0")
            if summary != base_summary:
                fail(f"{what}: the summary differs:\n{summary}\nagainst\n{base_summary}")
            if err != base_err:  # (the worker's reads leave stderr alone: FFmpeg's log is off)
                fail(f"{what}: stderr differs: {err!r} against {base_err!r}")
        # The clip moves (frames of different input frames differ) and loops (input frame n + 48
        # shows what n showed).
        by_source = {}
        for src, c in zip(base["output_sources"], base["output_checksums"]):
            by_source.setdefault(src, set()).add(c)
        if len(set(base["output_checksums"])) < FRAMES[board] // 4:
            fail(f"{name} {board}: only {len(set(base['output_checksums']))} different displayed frames")
        # The loop's period: the smallest p with input frames n and n + p showing the same picture
        # (for three n at least); an intact clip's is its 48 frames, a damaged one's what decodes.
        period = next((p for p in range(2, 2 * CLIP_FRAMES)
                       if sum(1 for s in by_source if s >= 0 and by_source[s] & by_source.get(s + p, set())) >= 3), None)
        damaged = "corrupt" in name or "truncated" in name
        if period is None or (period != CLIP_FRAMES and not damaged) or period > CLIP_FRAMES:
            fail(f"{name} {board}: the clip does not loop every {CLIP_FRAMES} frames (period {period})")
        print(f"{name} {board}: {len(base['output_checksums'])} frames equal with --input-ahead 0, 1 and 3; "
              f"loops every {period} input frames")


def check_blank(lensvp, clips, work):
    clip = os.path.join(clips, "raw_blank.avi")
    for board in ("rc100", "hd720"):
        p = subprocess.run([lensvp, "run", "--platform", board, "--input", clip, "--frames", "3"],
                           capture_output=True, text=True, cwd=work, timeout=120)
        if p.returncode != 0:
            fail(f"{board}: raw_blank exited {p.returncode}: {p.stderr}")
        warned = [l for l in p.stderr.splitlines() if NO_PICTURE in l]
        if len(warned) != 1 or "its first 8 frames are all one colour (R,G,B " not in warned[0] or "In file" in p.stderr:
            fail(f"{board}: raw_blank: expected one warning that the clip holds no picture, got: {p.stderr!r}")
        print(f"blank {board}: {warned[0]}")


def check_stop(lensvp, clips, work):
    clip = os.path.join(clips, "mjpg_pal.avi")
    # Shorter than the clip: 5 output frames (3 input frames); the worker stops with the run.
    for board in ("rc100", "hd720"):
        p = subprocess.run([lensvp, "run", "--platform", board, "--input", clip, "--frames", "5", "--quiet"],
                           capture_output=True, text=True, timeout=120)
        if p.returncode != 0 or p.stderr:
            fail(f"{board}: a 5-frame run exited {p.returncode}: {p.stderr}")
    # SIGINT: stopped at a frame boundary, the frames so far whole.
    frames = os.path.join(work, "frames")
    shutil.rmtree(frames, ignore_errors=True)  # (a previous run's frame_00002.png would signal at once)
    os.makedirs(frames)
    stats = os.path.join(work, "stop.json")
    p = subprocess.Popen([lensvp, "run", "--input", clip, "--frames", "100000", "--out", frames, "--stats", stats,
                          "--force"], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    deadline = time.time() + 120
    while not os.path.exists(os.path.join(frames, "frame_00002.png")) and time.time() < deadline:
        time.sleep(0.05)
    p.send_signal(signal.SIGINT)
    out, err = p.communicate(timeout=120)
    if p.returncode != 130:
        fail(f"SIGINT: exit {p.returncode} (expected 130): {out}{err}")
    if "interrupted by SIGINT: stopped at a frame boundary" not in out:
        fail(f"SIGINT: the summary does not say so: {out}")
    with open(stats) as f:
        s = json.load(f)
    if not s.get("interrupted") or s["output_frames"] < 3:
        fail(f"SIGINT: --stats says interrupted={s.get('interrupted')}, {s['output_frames']} frames")
    print(f"stop: SIGINT after {s['output_frames']} frames, exit 130")


def main():
    lensvp, clips, work, case = sys.argv[1:5]
    os.makedirs(work, exist_ok=True)
    if case == "stop":
        check_stop(lensvp, clips, work)
    elif case == "blank":
        check_blank(lensvp, clips, work)
    else:
        check_clip(lensvp, clips, work, case)


if __name__ == "__main__":
    main()
