#!/usr/bin/python3
"""Per gait of an offline_opt output DIR: where the first swing sole starts relative to
the stance sole, and how far each left-stance step is from the right-stance step before
it (CoM x and swing-sole x relative to the stance sole, at the LGL nodes: both steps
have the same nodes, so node k is the same phase). The exporter warns above 0.05 m.

usage: step_symmetry.py DIR [GAIT ...]   (exit 1 if a gait is above 0.05 m)"""
import json
import os
import sys

TOL_M = 0.05


def rel_x(nodes, step):
    """(CoM x, swing-sole x) relative to the step's stance sole at its first node."""
    ns = [n for n in nodes if n["step"] == step]
    st, sw = ("lsole", "rsole") if step % 2 == 0 else ("rsole", "lsole")
    x0 = ns[0][st][0]
    return [(n["com"][0] - x0, n[sw][0] - x0) for n in ns]


def main(argv):
    if len(argv) < 2 or not os.path.isdir(argv[1]):
        sys.stderr.write("usage: step_symmetry.py DIR [GAIT ...]\n")
        return 2
    d = argv[1]
    names = argv[2:] or sorted(f[:-5] for f in os.listdir(d)
                               if f.endswith(".json") and f != "report.json")
    bad = 0
    print("| gait | swing start x, y rel. stance (m) | step 1 swing x start→end | "
          "step 2 swing x start→end | max |step 2 − step 1| (m) |")
    print("|---|---|---|---|---|")
    for name in names:
        with open(os.path.join(d, name + ".json")) as f:
            nodes = json.load(f)["nodes"]
        n0 = nodes[0]
        dx, dy = n0["rsole"][0] - n0["lsole"][0], n0["lsole"][1] - n0["rsole"][1]
        a, b = rel_x(nodes, 1), rel_x(nodes, 2)
        asym = max(max(abs(p[0] - q[0]), abs(p[1] - q[1])) for p, q in zip(a, b))
        bad += asym > TOL_M
        print(f"| {name} | {dx:+.3f}, {dy:.3f} | {a[0][1]:+.2f}→{a[-1][1]:+.2f} | "
              f"{b[0][1]:+.2f}→{b[-1][1]:+.2f} | {asym:.3f}{' **> 0.05**' if asym > TOL_M else ''} |")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
