#!/usr/bin/env python3
"""Bounded fuzzing of the study-file reader (scripts/study/study.py: load, points), which is
Python and YAML, so not a libFuzzer target: random byte- and line-level mutations of the seed
studies for --seconds.  The reader must accept a file or refuse it with StudyError carrying one
line; any other exception, or a refusal of more than one line, is a finding (saved to
--findings, the command fails).  Each study is also held to a point budget: points() on a
mutated file must not take more than 10 s (a range exploding to millions of points)."""
import argparse
import os
import random
import signal
import sys
import tempfile
import time

SRC = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(SRC, "scripts", "study"))
import study  # noqa: E402

TOKENS = [b"\n", b":", b"- ", b"[", b"]", b"{", b"}", b"..", b"0", b"-1", b"1e308", b".nan", b".inf", b"null",
          b"~", b"!!python/object", b"&a", b"*a", b"'", b'"', b"  ", b"axes", b"options", b"search", b"parts",
          b"platform", b"rc100", b"hd720", b"range", b"step", b"clock_mhz", b"k", b"frames", b"\t", b"%", b"#"]


def mutate(data, rng):
    data = bytearray(data)
    for _ in range(rng.randint(1, 8)):
        op = rng.randrange(6)
        pos = rng.randrange(len(data) + 1)
        if op == 0 and data:
            del data[pos:pos + rng.randint(1, 16)]
        elif op == 1:
            data[pos:pos] = rng.choice(TOKENS)
        elif op == 2 and data:
            data[min(pos, len(data) - 1)] = rng.randrange(256)
        elif op == 3 and data:
            a = rng.randrange(len(data))
            data[pos:pos] = data[a:a + rng.randint(1, 64)]
        elif op == 4:
            lines = bytes(data).split(b"\n")
            rng.shuffle(lines)
            data = bytearray(b"\n".join(lines))
        else:
            data[pos:pos] = str(rng.choice([0, 1, -1, 2**31, 2**63, 10**9, 0.5])).encode()
    return bytes(data[:65536])


class Slow(Exception):
    pass


def check(path):
    """None when the reader behaved, else what went wrong."""
    def alarm(*_):
        raise Slow()
    signal.signal(signal.SIGALRM, alarm)
    signal.alarm(10)
    try:
        s = study.load(path)
        study.points(s)
    except study.StudyError as e:
        if "\n" in str(e).strip() or not str(e).strip():
            return f"StudyError is not one line: {str(e)!r}"
    except Slow:
        return "took more than 10 s"
    except RecursionError:
        return "RecursionError"
    except Exception as e:  # noqa: BLE001 - any other exception is the finding
        return f"{type(e).__name__}: {e}"
    finally:
        signal.alarm(0)
    return None


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--seconds", type=float, default=30)
    ap.add_argument("--findings", default="build-fuzz/findings/study")
    ap.add_argument("--seed", type=int, default=None)
    ap.add_argument("seeds", nargs="+")
    a = ap.parse_args()
    seeds = [open(p, "rb").read() for p in a.seeds if os.path.isfile(p)]
    rng = random.Random(a.seed)
    tmp = tempfile.mkdtemp(prefix="lensvp_fuzz_study_")
    path = os.path.join(tmp, "study.yaml")
    # The regression inputs and seeds themselves first.
    for p in a.seeds:
        if os.path.isfile(p) and (bad := check(p)):
            print(f"fuzz_study: {p}: {bad}")
            return 1
    end, runs = time.monotonic() + a.seconds, 0
    while time.monotonic() < end:
        data = mutate(rng.choice(seeds), rng)
        with open(path, "wb") as f:
            f.write(data)
        runs += 1
        if bad := check(path):
            os.makedirs(a.findings, exist_ok=True)
            out = os.path.join(a.findings, f"finding-{runs}.yaml")
            with open(out, "wb") as f:
                f.write(data)
            print(f"fuzz_study: {bad} (input saved as {out})")
            return 1
    print(f"fuzz_study: {runs} mutated study files, no finding")
    return 0


if __name__ == "__main__":
    sys.exit(main())
