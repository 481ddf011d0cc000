#!/usr/bin/python3
"""Numbers for the paper's Fig. 6 claims from an ablation run's output directory.

usage: /usr/bin/python3 offline_opt/scripts/ablation_numbers.py ABLDIR
For each gait: the energy change per step (eq. 19 terms summed), the spread of those
changes over steps 1..3 (step 0 starts from a free initial state), the stride-to-stride
difference of the step-start state for steps 1 -> 3 (all coordinates but x:
|x_3(0) - x_1(0)|_inf, positions and velocities), and the energy at each step start (a
creeping value shows as a positive trend, J/step).
"""
import json
import os
import sys


def numbers(d):
    """One dict per gait of ABLDIR's report (the table's columns); raises OSError/ValueError
    /KeyError on an unreadable directory."""
    with open(os.path.join(d, "report.json")) as f:
        rep = json.load(f)
    out = []
    for g in rep["gaits"]:
        with open(os.path.join(d, g["name"] + ".json")) as f:
            tr = json.load(f)
        starts = {}
        for n in tr["nodes"]:
            starts.setdefault(n["step"], n)
        st = [starts[s] for s in sorted(starts)]
        dq = max((max(abs(a - b) for a, b in zip(st[s + 2]["q"][1:], st[s]["q"][1:]))
                  for s in range(1, len(st) - 2)), default=float("nan"))
        dv = max((max(abs(a - b) for a, b in zip(st[s + 2]["qd"], st[s]["qd"]))
                  for s in range(1, len(st) - 2)), default=float("nan"))
        e = [n["energy"] for n in st]
        de = g["energy_change_per_step_j"]
        out.append({"name": g["name"], "converged": g["converged"], "de": de,
                    "stability_criterion": g.get("stability_criterion"), "periodicity": g.get("periodicity"),
                    "spread_j": max(de[1:]) - min(de[1:]), "stride_dq": dq, "stride_dqd": dv,
                    "e_starts": e,
                    "trend_j_per_step": (e[-1] - e[0]) / (len(e) - 1) if len(e) > 1 else float("nan")})
    return out


def main(argv):
    if len(argv) >= 2 and argv[1] in ("-h", "--help"):
        print(__doc__)
        return 0
    if len(argv) != 2:
        print(__doc__, file=sys.stderr)
        return 2
    print("| gait | converged | dE per step (J) | spread steps 1-3 (J) | stride diff q, 1->3 (rad, m) | stride diff qd, 1->3 | E at step starts (J) | trend (J/step) |")
    print("|---|---|---|---|---|---|---|---|")
    for r in numbers(argv[1]):
        print("| %s | %s | %s | %.3f | %.4f | %.4f | %s | %+.3f |" % (
            r["name"], r["converged"], ", ".join("%.2f" % v for v in r["de"]), r["spread_j"],
            r["stride_dq"], r["stride_dqd"], ", ".join("%.2f" % v for v in r["e_starts"]),
            r["trend_j_per_step"]))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
