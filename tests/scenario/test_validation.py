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
    ("noise key", dict(GOOD, sensor_noise={"gyro": 1}), "sensor_noise"),
    ("name not a string", dict(GOOD, name=5), "name"),
    ("criterion not a bool", dict(GOOD, **{"pass": {"no_fall": "yes"}}), "pass.no_fall"),
    ("band not numbers", dict(GOOD, **{"pass": {"com_z_band_m": ["a", 1]}}), "com_z_band_m"),
    ("seed beyond sim_bridge's range", dict(GOOD, seed=2 ** 64 + 1), "seed"),
    ("integer beyond a double", dict(GOOD, duration_s=10 ** 400), "duration_s"),
    ("key with a newline", dict(GOOD, **{"bad\nkey": 1}), "unknown key 'bad?key'"),
]
# Bad command lines with a good scenario: (name, extra arguments, out dir or None, expected text).
CLI = [
    ("unknown option", ["--bogus"], None, "--bogus"),
    ("port out of range", ["--port", "99999"], None, "--port"),
    ("priority not a number", ["--rt-priority", "x"], None, "--rt-priority"),
    ("out not writable", [], "/proc/no_such_dir/out", "cannot write"),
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
    p = os.path.join(d, "latin1.json")
    with open(p, "wb") as f:
        f.write(b'{"name": "caf\xe9", "duration_s": 2}')
    files.append(("not UTF-8", p, "not UTF-8"))
    p = os.path.join(d, "a_directory.json")
    os.mkdir(p)
    files.append(("a directory", p, "is a directory"))
    for name, p, want in files:
        out = os.path.join(d, "out_" + name.replace(" ", "_"))
        r = subprocess.run([sys.executable, runner, p, "--out", out, "--build", build],
                           capture_output=True, text=True, timeout=30)
        lines = r.stderr.strip().splitlines()
        ok = r.returncode == 2 and len(lines) == 1 and want in lines[0] and not os.path.exists(out)
        print(f"{'ok  ' if ok else 'FAIL'} {name}: exit {r.returncode}, stderr {r.stderr.strip()!r}")
        fails += not ok
    good = os.path.join(d, "good.json")
    with open(good, "w") as f:
        json.dump(GOOD, f)
    for name, extra, out, want in CLI:
        out = out or os.path.join(d, "out_cli_" + name.replace(" ", "_"))
        r = subprocess.run([sys.executable, runner, good, "--out", out, "--build", build] + extra,
                           capture_output=True, text=True, timeout=30)
        lines = r.stderr.strip().splitlines()
        ok = r.returncode == 2 and len(lines) == 1 and want in lines[0] and not os.path.exists(out)
        print(f"{'ok  ' if ok else 'FAIL'} command line, {name}: exit {r.returncode}, stderr {r.stderr.strip()!r}")
        fails += not ok
n = len(files) + len(CLI)
print(f"{n - fails}/{n} bad scenarios and command lines rejected with one line before anything started")
sys.exit(1 if fails else 0)
