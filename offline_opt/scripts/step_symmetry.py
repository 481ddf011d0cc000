#!/usr/bin/python3
"""Per gait of an offline_opt output DIR: where the first swing sole starts relative to
the stance sole, and how far the exported left-stance step is from the right-stance step
before it ("mirror_asymmetry_m" of DIR/report.json, computed by offline_opt: CoM x and
swing-sole x relative to each step's stance sole at 11 phases). The exporter warns above
0.05 m.

usage: step_symmetry.py DIR [GAIT ...]   (exit 1 if a gait is above 0.05 m)"""
import json
import os
import sys

TOL_M = 0.05


def report_gaits(d):
    """name -> gait entry of DIR/report.json."""
    with open(os.path.join(d, "report.json")) as f:
        return {g["name"]: g for g in json.load(f)["gaits"]}


def main(argv):
    if len(argv) >= 2 and argv[1] in ("-h", "--help"):
        print(__doc__)
        return 0
    if len(argv) < 2 or not os.path.isfile(os.path.join(argv[1], "report.json")):
        sys.stderr.write(__doc__ + "\n")
        return 2
    d = argv[1]
    gaits = report_gaits(d)
    names = argv[2:] or list(gaits)
    bad = 0
    print("| gait | swing start x, y rel. stance (m) | exported step | "
          "max |exported − previous step| (m) |")
    print("|---|---|---|---|")
    for name in names:
        with open(os.path.join(d, name + ".json")) as f:
            n0 = json.load(f)["nodes"][0]
        dx, dy = n0["rsole"][0] - n0["lsole"][0], n0["lsole"][1] - n0["rsole"][1]
        g = gaits[name]
        asym = g["mirror_asymmetry_m"]
        bad += asym > TOL_M
        print(f"| {name} | {dx:+.3f}, {dy:.3f} | {g['exported_step']} | "
              f"{asym:.3f}{' **> 0.05**' if asym > TOL_M else ''} |")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
