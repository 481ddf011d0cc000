#!/usr/bin/python3
"""Bad scenario files: one line on stderr, exit 2, nothing started (no output written).

usage: test_validation.py RUNNER BUILD_DIR
"""
import json
import os
import subprocess
import sys
import tempfile

runner, build = sys.argv[1], sys.argv[2]
GOOD = {"duration_s": 2.0, "velocity_profile": [[0, 0], [1, 0.1]]}
CASES = [
    ("unknown key", dict(GOOD, speed=1), "unknown key 'speed'"),
    ("bad value", dict(GOOD, slope_deg="five"), "slope_deg"),
    ("out of range", dict(GOOD, mass_scale=7.0), "mass_scale"),
    ("times not increasing", dict(GOOD, velocity_profile=[[1, 0], [0.5, 0]]), "times must increase"),
    ("bad push", dict(GOOD, pushes=[{"t_s": 1, "force_n": [1, 2]}]), "pushes[0]"),
    ("unknown criterion", dict(GOOD, **{"pass": {"fast": True}}), "unknown criterion"),
    ("missing duration", {"velocity_profile": [[0, 0]]}, "duration_s"),
    ("noise key", dict(GOOD, imu_noise={"gyro": 1}), "imu_noise"),
]
fails = 0
with tempfile.TemporaryDirectory() as d:
    files = []
    for name, body, want in CASES:
        p = os.path.join(d, name.replace(" ", "_") + ".json")
        with open(p, "w") as f:
            json.dump(body, f)
        files.append((name, p, want))
    p = os.path.join(d, "broken.json")
    with open(p, "w") as f:
        f.write("{\"duration_s\": 2,,}")
    files.append(("not JSON", p, "not valid JSON"))
    files.append(("missing file", os.path.join(d, "nope.json"), "no such file"))
    for name, p, want in files:
        out = os.path.join(d, "out_" + name.replace(" ", "_"))
        r = subprocess.run([sys.executable, runner, p, "--out", out, "--build", build],
                           capture_output=True, text=True, timeout=30)
        lines = r.stderr.strip().splitlines()
        ok = r.returncode == 2 and len(lines) == 1 and want in lines[0] and not os.path.exists(out)
        print(f"{'ok  ' if ok else 'FAIL'} {name}: exit {r.returncode}, stderr {r.stderr.strip()!r}")
        fails += not ok
print(f"{len(files) - fails}/{len(files)} bad scenarios rejected with one line before anything started")
sys.exit(1 if fails else 0)
