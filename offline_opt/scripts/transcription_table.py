#!/usr/bin/python3
"""Side-by-side table of the transcription comparison (LGL vs Hermite-Simpson).

usage: /usr/bin/python3 offline_opt/scripts/transcription_table.py DIR [DIR ...]
  Each DIR is the --out directory of one run of offline_opt/configs/transcription_compare.json
  (report.json with accuracy_check). With several runs the times are given per run and as
  the median; everything else is from the first run (and the script says if a later run's
  status, iteration count or errors differ).
Prints a Markdown table on stdout.
"""
import json
import os
import statistics
import sys


def load(d):
    with open(os.path.join(d, "report.json")) as f:
        return {g["name"]: g for g in json.load(f)["gaits"]}


def fmt_list(v, f="%.1e"):
    return " / ".join(f % x for x in v)


def main(dirs):
    runs = [load(d) for d in dirs]
    names = list(runs[0])
    def head(n):
        g = runs[0][n]
        return "%s, stance %s (`%s`)" % ("LGL" if g["transcription"] == "lgl" else "Hermite–Simpson",
                                      g.get("stance_constraint", "position"), n)
    print("| | " + " | ".join(head(n) for n in names) + " |")
    print("|---|" + "---:|" * len(names))
    def row(label, get):
        print("| %s | %s |" % (label, " | ".join(get(n) for n in names)))
    row("status", lambda n: runs[0][n]["status"])
    row("iterations", lambda n: " / ".join(str(r[n]["iterations"]) for r in runs))
    for key, label in (("solve_time_s", "wall s"), ("solve_cpu_s", "CPU s")):
        def t(n, key=key):
            v = [r[n].get(key, float("nan")) for r in runs]
            per = " / ".join("%.1f" % x for x in v)
            return per if len(v) == 1 else "%s (median %.1f)" % (per, statistics.median(v))
        row(label, t)
    row("max violation (unscaled)", lambda n: "%.1e" % runs[0][n]["max_constraint_violation"])
    row("achieved CoG speed m/s", lambda n: "%.3f" % runs[0][n]["achieved_speed_mps"])
    row("step times s", lambda n: fmt_list(runs[0][n]["step_times_s"], "%.3f"))
    for key, label in (("integration_q_error_per_step", "q end error (max), rad or m"),
                       ("integration_qd_error_per_step", "q̇ end error (max), rad/s")):
        row(label, lambda n, key=key: "%.2e" % max(runs[0][n][key]))
        row(label.replace("(max)", "per step"), lambda n, key=key: fmt_list(runs[0][n][key]))
    if "stance_sole_velocity_max_per_step" in runs[0][names[0]]:
        row("stance-sole max abs(J q̇) per step at the nodes, m/s",
            lambda n: fmt_list(runs[0][n]["stance_sole_velocity_max_per_step"]))
        row("stance-sole max abs(J q̈ + J̇ q̇) per step at the nodes, m/s²",
            lambda n: fmt_list(runs[0][n]["stance_sole_acceleration_max_per_step"]))
    for i, r in enumerate(runs[1:], 1):
        for n in names:
            a, b = runs[0][n], r[n]
            if (a["status"], a["iterations"]) != (b["status"], b["iterations"]) or \
                    max(abs(x - y) for x, y in zip(a["integration_q_error_per_step"],
                                                   b["integration_q_error_per_step"])) > 1e-9:
                print("\nnote: run %d (%s) differs for %s: %s, %d iterations, q errors %s"
                      % (i + 1, dirs[i], n, b["status"], b["iterations"],
                         fmt_list(b["integration_q_error_per_step"])))


if __name__ == "__main__":
    if len(sys.argv) >= 2 and sys.argv[1] in ("-h", "--help"):
        print(__doc__)
        sys.exit(0)
    if len(sys.argv) < 2:
        sys.stderr.write(__doc__)
        sys.exit(2)
    main(sys.argv[1:])
