#!/usr/bin/python3
"""tools/scenario/library_closed_loop.py on the committed library (this build's in-process
loop): it walks Case 1 within its criterion, the push bisection finds a push survived,
the JSON and table are written; bad command lines exit 2 with one line; the table marks a
library that falls.

usage: test_library_closed_loop.py TOOLS_DIR BUILD_DIR OUT_DIR
"""
import json
import os
import subprocess
import sys

tools, build, out = sys.argv[1:4]
tool = os.path.join(tools, "library_closed_loop.py")
sys.path.insert(0, tools)
import library_closed_loop  # noqa: E402

failures = []


def expect(cond, what):
    print(("ok   " if cond else "FAIL ") + what)
    if not cond:
        failures.append(what)


exe = os.path.join(build, "sim_bridge", "inproc", "rtc_sim_loop")
res = os.path.join(out, "result.json")
r = subprocess.run(["/usr/bin/python3", tool, "--exe", f"committed={exe}", "--out", res,
                    "--iters", "2", "--push-times", "4"], capture_output=True, text=True, timeout=600)
expect(r.returncode == 0, f"runs on the committed library (exit {r.returncode}: {r.stderr.strip()[-200:]})")
if r.returncode == 0:
    lib = json.load(open(res))["libraries"]["committed"]
    c = lib["case1"]
    expect(c["compared"] and not c["fell"], "Case 1 walks and its plateau is compared")
    expect(c.get("plateau_error_mps", 1) <= 0.03, f"plateau error {c.get('plateau_error_mps')} <= 0.03 m/s")
    expect(not lib["slope"]["fell"], "walks up the 5 deg slope")
    # 2 bisection steps on [0, 30], survived at half or more of 4 push times over a stride:
    # 15 N s is (measured 18.8 with 5 steps and 8 push times). At one push time survival is
    # all or nothing with the phase the push lands at (15 N s falls at 10 s).
    expect(lib["push_x"]["largest_survived_ns"] >= 15.0, f"forward push {lib['push_x']}")
    expect(os.path.exists(os.path.splitext(res)[0] + ".md"), "the table is written beside the JSON")

# --set reaches every run of its library only: an e-stop at 0.01 rad of tilt fells "strict".
res2 = os.path.join(out, "result_set.json")
r = subprocess.run(["/usr/bin/python3", tool, "--exe", f"plain={exe}", "--exe", f"strict={exe}",
                    "--set", "strict:tilt_estop=0.01", "--out", res2, "--iters", "1"],
                   capture_output=True, text=True, timeout=600)
expect(r.returncode == 0, f"--set run (exit {r.returncode}: {r.stderr.strip()[-200:]})")
if r.returncode == 0:
    libs = json.load(open(res2))["libraries"]
    expect(not libs["plain"]["case1"]["fell"] and libs["strict"]["case1"]["fell"],
           "the --set library falls in Case 1, the other walks")
    expect(libs["strict"]["set"] == ["tilt_estop=0.01"], f"the setting is recorded: {libs['strict']['set']}")

for args, what in ((["--out", res], "no library"),
                   (["--exe", f"a={exe}", "--set", "b:k_swing_ground=1", "--out", res], "--set of an unknown library"),
                   (["--exe", f"a={exe}", "--set", "a:k_swing_ground", "--out", res], "--set without a value"), (["--exe", "a=/no/such", "--out", res], "missing exe"),
                   (["--lib", "a=/no/such/cosmos_gaitlib.h", "--work", out, "--out", res], "missing header"),
                   (["--lib", f"a={exe}", "--work", out, "--out", res], "header not named cosmos_gaitlib.h"),
                   (["--exe", f"a={exe}", "--push-times", "0", "--out", res], "--push-times 0"),
                   (["--no-such-flag-x"], "unknown flag")):
    r = subprocess.run(["/usr/bin/python3", tool] + args, capture_output=True, text=True, timeout=60)
    lines = [l for l in r.stderr.splitlines() if l.strip()]
    expect(r.returncode == 2 and len(lines) == 1, f"{what}: exit 2, one line ({r.returncode}, {lines})")

fake = {"fallen": {"case1": {"fell": True, "compared": False}, "slope": {"fell": True, "vx_mean_mps": None},
                   "push_x": {"largest_survived_ns": 0.0, "fractions_survived": None},
                   "push_y": {"largest_survived_ns": 4.0, "fractions_survived": False}}}
# --push-times K: K push times over one 0.6 s stride from 10 s; the table says which.
expect(library_closed_loop.push_times(1) == [10.0] and library_closed_loop.push_times(4) == [10.0, 10.15, 10.3, 10.45],
       f"push times {library_closed_loop.push_times(4)}")
# push_sweep.py --push-times K --t T spreads them from its own push time.
expect(library_closed_loop.push_times(2, 9.0) == [9.0, 9.3], f"push times from 9 s {library_closed_loop.push_times(2, 9.0)}")
fake["fallen"]["push_x"]["push_times_s"] = library_closed_loop.push_times(4)
expect("at half or more of 4 push times" in library_closed_loop.table(fake)[0], "the table names the push times")
row = library_closed_loop.table(fake)[-1]
expect("| fallen | falls |" in row and "4.0 (a smaller one falls)" in row, f"table row of a falling library: {row}")
print(f"test_library_closed_loop: {len(failures)} failed")
sys.exit(1 if failures else 0)
