#!/usr/bin/env python3
"""The stance yaw-moment bound (formulation key yaw_moment_max_m) holds in a real solve.

Solves the small step of CONFIG twice through offline_opt: without the bound, to show the
free optimum asks for more than BOUND (so the check below can fail), and with
yaw_moment_max_m = BOUND, whose every stance node must have |m_n| <= BOUND f_n.
usage: check_yaw_moment.py OFFLINE_OPT CONFIG OUT_DIR BOUND
"""
import json
import os
import sys

import small_solve


def solve(exe, cfg, out, bound):
    if bound > 0:
        cfg["formulation"]["yaw_moment_max_m"] = bound
    small_solve.solve(exe, cfg, out)
    gait = cfg["gaits"][0]["name"]
    with open(os.path.join(out, gait + ".json")) as f:
        nodes = json.load(f)["nodes"]
    # lambda: the stance wrench (force, moment), world frame; level ground, n = z.
    return max(abs(n["lambda"][5]) / n["lambda"][2] for n in nodes if n["lambda"][2] > 1.0)


def main():
    if len(sys.argv) != 5:
        sys.exit(__doc__.strip().splitlines()[-1])
    exe, cfg_path, out, bound = sys.argv[1], sys.argv[2], sys.argv[3], float(sys.argv[4])
    cfg = small_solve.load(cfg_path)
    free = solve(exe, json.loads(json.dumps(cfg)), os.path.join(out, "free"), 0)
    held = solve(exe, cfg, os.path.join(out, "bounded"), bound)
    print(f"max |m_n| / f_n: free {free:.5f} m, bounded {held:.5f} m (bound {bound} m)")
    if not free > bound:
        sys.exit(f"the free solve stays within {bound} m already: the check cannot fail")
    if held > bound * (1 + 1e-6) + 1e-7:
        sys.exit(f"yaw moment {held:.6f} m exceeds the bound {bound} m")


if __name__ == "__main__":
    main()
