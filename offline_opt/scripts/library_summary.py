#!/usr/bin/python3
"""Merges the report.json of library runs (e.g. a sweep split into chains that ran in
parallel) into one DIR/report.json in library.json order, and writes DIR/summary.md:
one row per gait with the figures the issue asks for and the left/right step mismatch
("mirror_asymmetry_m" of the reports, as scripts/step_symmetry.py prints it).

usage: library_summary.py LIBRARY_CONFIG DIR REPORT.json [REPORT.json ...]"""
import json
import os
import sys


def gait_name(g):
    return ("slope" if g.get("slope_deg", 0) else "level") + "_%.2f" % g["speed_mps"]


def main(argv):
    if len(argv) >= 2 and argv[1] in ("-h", "--help"):
        print(__doc__)
        return 0
    if len(argv) < 4:
        sys.stderr.write(__doc__)
        return 2
    cfg, d, reports = argv[1], argv[2], argv[3:]
    order = [g.get("name", gait_name(g)) for g in json.load(open(cfg))["gaits"]]
    by_name, head = {}, None
    for r in reports:
        rep = json.load(open(r))
        head = head or {k: v for k, v in rep.items() if k != "gaits"}
        for g in rep["gaits"]:
            by_name[g["name"]] = g
    missing = [n for n in order if n not in by_name]
    if missing:
        sys.stderr.write("library_summary: no result for %s\n" % ", ".join(missing))
        return 1
    merged = dict(head, config=os.path.relpath(cfg), merged_from=reports,
                  gaits=[by_name[n] for n in order])
    with open(os.path.join(d, "report.json.tmp"), "w") as f:
        json.dump(merged, f, indent=2)
    os.replace(os.path.join(d, "report.json.tmp"), os.path.join(d, "report.json"))
    gs = merged["gaits"]
    ok = sum(g["converged"] for g in gs)
    lines = ["# Library sweep: %s" % os.path.relpath(cfg), "",
             "%d/%d gaits converged; total solve wall time %.1f s, %d iterations; worst unscaled "
             "violation %.1e." % (ok, len(gs), sum(g["solve_time_s"] for g in gs),
                                  sum(g["iterations"] for g in gs),
                                  max(g["max_constraint_violation"] for g in gs)), "",
             "| gait | status | iterations | time (s) | violation | target | achieved CoG | "
             "dE per step (J) | step times (s) | L/R mismatch (m) |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    for g in gs:
        lines.append("| %s | %s | %d | %.1f | %.1e | %.2f | %.3f | %s | %s | %.3f |" % (
            g["name"], g["status"], g["iterations"], g["solve_time_s"],
            g["max_constraint_violation"], g["target_speed_mps"], g["achieved_speed_mps"],
            ", ".join("%.2f" % e for e in g["energy_change_per_step_j"]),
            ", ".join("%.3f" % t for t in g["step_times_s"]), g["mirror_asymmetry_m"]))
    with open(os.path.join(d, "summary.md"), "w") as f:
        f.write("\n".join(lines) + "\n")
    print("\n".join(lines))
    return 0 if ok == len(gs) else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv))
