#!/usr/bin/python3
"""Fuzzes the scenario loader (tools/scenario/scenario.py `load`, what run_scenario.py reads
before it starts anything) for a bounded time: mutated seeds, written to a file and loaded.

usage: fuzz_scenario.py SECONDS CRASH_DIR SEED_DIR...
Each input must load or raise ScenarioError with one non-empty line (run_scenario.py
prints it and exits 2); any other exception is a crash: the input is saved in CRASH_DIR
and the run exits 1. Mutations are random (seeded, so a run can be repeated with the
same SECONDS on the same machine only approximately): byte flips, inserts and deletions,
splices of two seeds, and JSON-aware ones (a number replaced by a huge, negative or
non-finite one, a value nested deeply). Not coverage-guided (atheris is not a Debian
package); prints executions and crashes.
"""
import glob
import os
import random
import sys
import tempfile
import time
import traceback

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..",
                                "tools", "scenario"))
import scenario  # noqa: E402

NUMBERS = [b"1e400", b"-1e400", b"NaN", b"Infinity", b"-0", b"9" * 5000, b"1" + b"0" * 400,
           b"18446744073709551617", b"-9223372036854775809", b"2147483648", b"0.0001", b"1e-400"]
TOKENS = [b"{", b"}", b"[", b"]", b",", b":", b'"', b"\\u0000", b"\\ud800", b"\xff", b"\xc3",
          b"true", b"null", b'"pushes"', b'"seed"', b'"pass"', b'"velocity_profile"']


def mutate(rnd, data, seeds):
    b = bytearray(data)
    for _ in range(rnd.randint(1, 4)):
        k = rnd.randrange(9)
        pos = rnd.randrange(len(b) + 1)
        if k == 0 and b:
            b[min(pos, len(b) - 1)] ^= 1 << rnd.randrange(8)
        elif k == 1:
            b[pos:pos] = bytes([rnd.randrange(256)])
        elif k == 2 and b:
            del b[pos:pos + rnd.randint(1, 16)]
        elif k == 3:
            b[pos:pos] = rnd.choice(TOKENS)
        elif k == 4:  # replace a number
            digits = [i for i, c in enumerate(b) if chr(c).isdigit()]
            if digits:
                i = rnd.choice(digits)
                j = i
                while j < len(b) and chr(b[j]) in "0123456789.eE+-":
                    j += 1
                b[i:j] = rnd.choice(NUMBERS)
        elif k == 5:  # nest a value deeply
            n = rnd.choice([10, 1000, 100000])
            b[pos:pos] = b"[" * n + b"1" + b"]" * n
        elif k == 6:  # splice with another seed
            o = rnd.choice(seeds)
            q = rnd.randrange(len(o) + 1)
            b = b[:pos] + o[q:]
        elif k == 7 and b:  # duplicate a slice
            q = rnd.randrange(len(b))
            b[pos:pos] = b[q:q + rnd.randint(1, 64)]
        elif k == 8 and len(b) > 2:
            del b[pos:]
    return bytes(b[:1 << 20])


def run_one(path, data):
    with open(path, "wb") as f:
        f.write(data)
    try:
        scenario.load(path)
        return None
    except scenario.ScenarioError as e:
        m = str(e)
        if not m or "\n" in m or "\r" in m:
            return f"ScenarioError is not one line: {m[:200]!r}"
        return None
    except BaseException:  # noqa: B902 - anything else is the bug being looked for
        return traceback.format_exc(limit=3)


def main(argv):
    if len(argv) > 1 and argv[1] in ("-h", "--help"):
        print(__doc__)
        return 0
    if len(argv) < 4:
        print(__doc__, file=sys.stderr)
        return 2
    try:
        seconds = float(argv[1])
    except ValueError:
        print(f"fuzz_scenario: SECONDS must be a number, got {argv[1]!r}", file=sys.stderr)
        return 2
    crash_dir = argv[2]
    files = sorted(f for d in argv[3:] for f in glob.glob(os.path.join(d, "*.json")))
    seeds = [open(f, "rb").read() for f in files]
    if not seeds:
        print("fuzz_scenario: no seed files (*.json) in " + " ".join(argv[3:]), file=sys.stderr)
        return 2
    os.makedirs(crash_dir, exist_ok=True)
    rnd = random.Random(15)
    execs, crashes = 0, 0
    with tempfile.TemporaryDirectory(prefix="fuzz_scenario_") as tmp:
        path = os.path.join(tmp, "input.json")
        for s in seeds:  # the seeds themselves first: each must load or be rejected cleanly
            execs += 1
            if run_one(path, s):
                crashes += 1
        end = time.monotonic() + seconds
        while time.monotonic() < end:
            data = mutate(rnd, rnd.choice(seeds), seeds)
            execs += 1
            why = run_one(path, data)
            if why:
                crashes += 1
                out = os.path.join(crash_dir, f"crash-{crashes}.json")
                with open(out, "wb") as f:
                    f.write(data)
                print(f"fuzz_scenario: CRASH saved in {out}:\n{why}")
                if crashes >= 5:
                    break
    print(f"fuzz_scenario: {execs} executions, {crashes} crashes, {len(seeds)} seeds")
    return 1 if crashes else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
