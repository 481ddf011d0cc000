#!/usr/bin/env python3
"""mirror_steps (formulation key) makes the exported step the mirror image of the step
before it, in a real solve.

Solves CONFIG's gait twice through offline_opt: without the rows, to show that the free
optimum's steps differ by more than TOL (so the check below can fail), and with
mirror_steps, whose exported step must be within TOL of the mirror of the step before
(report.json's mirror_asymmetry_m: CoM and swing-sole x, m).
usage: check_mirror.py OFFLINE_OPT CONFIG OUT_DIR TOL
"""
import json
import os
import sys

import small_solve


def solve(exe, cfg, out, mirror):
    cfg["formulation"]["mirror_steps"] = mirror
    small_solve.solve(exe, cfg, out)
    with open(os.path.join(out, "report.json")) as f:
        g = json.load(f)["gaits"][0]
    return g["mirror_asymmetry_m"], g["step_times_s"]


def main():
    if len(sys.argv) != 5:
        sys.exit(__doc__.strip().splitlines()[-1])
    exe, cfg_path, out, tol = sys.argv[1], sys.argv[2], sys.argv[3], float(sys.argv[4])
    cfg = small_solve.load(cfg_path)
    free, ts_free = solve(exe, json.loads(json.dumps(cfg)), os.path.join(out, "free"), False)
    held, ts = solve(exe, cfg, os.path.join(out, "mirrored"), True)
    print(f"mirror asymmetry: free {free:.5f} m (steps {ts_free}), mirror_steps {held:.6f} m (steps {ts})")
    if not free > tol:
        sys.exit(f"the free solve is within {tol} m of a mirror image already: the check cannot fail")
    if held > tol:
        sys.exit(f"with mirror_steps the exported step differs by {held:.6f} m (tolerance {tol} m)")
    if any(abs(t - ts[1]) > 1e-6 for t in ts[1:]):
        sys.exit(f"the mirrored steps' times differ: {ts}")


if __name__ == "__main__":
    main()
