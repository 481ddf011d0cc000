#!/usr/bin/python3
"""A sweep with failing gaits through the real offline_opt: the variant "even" asks for an
even node count, which offline_opt rejects (exit 2) for each of its gaits. The sweep must
report them, finish the other chain, write its data and header, and exit 1.

usage: failed_gait_test.py SWEEP SPEC OFFLINE_OPT WORKDIR
"""
import json
import os
import shutil
import subprocess
import sys

sweep, spec, exe, work = sys.argv[1:5]
shutil.rmtree(work, ignore_errors=True)
r = subprocess.run(["/usr/bin/python3", sweep, "run", spec, "--out", work, "--offline-opt", exe],
                   capture_output=True, text=True)
print(r.stderr)
with open(os.path.join(work, "report.json")) as f:
    rep = json.load(f)
bad = ["v0.00_s0.0_h0.10_even", "v0.05_s0.0_h0.10_even"]
checks = [
    (r.returncode == 1, "exit %d, expected 1" % r.returncode),
    (rep["failed"] == bad, "failed %s" % rep["failed"]),
    (rep["converged"] == 2, "converged %d" % rep["converged"]),
    ([g["exit_code"] for g in rep["gaits"]] == [0, 0, 2, 2], "exit codes"),
    ("nodes_per_step must be odd" in (rep["gaits"][2].get("error") or ""), "offline_opt's reason"),
    (rep["header"]["gaits"] == ["v0.00_s0.0_h0.10_cosmos", "v0.05_s0.0_h0.10_cosmos"], "header"),
    (os.path.exists(os.path.join(work, "h.h")), "no header"),
    (sum(1 for _ in open(os.path.join(work, "gaits.jsonl"))) == 2, "gaits.jsonl lines"),
    (all("FAILED" in r.stderr and n in r.stderr for n in bad), "failures not reported on stderr"),
]
fails = [m for ok, m in checks if not ok]
for m in fails:
    print("FAIL: " + m)
sys.exit(1 if fails else 0)
