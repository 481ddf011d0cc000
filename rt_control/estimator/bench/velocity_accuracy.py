#!/usr/bin/python3
"""Forward torso-velocity error of the InEKF (telemetry v_est) and of the baseline
(telemetry v_baseline: stance-leg kinematics, low-passed), both against the simulator's
ground truth (torso CoM velocity), per regime of one scenario run, from the run's LCM log.

  velocity_accuracy.py SCENARIO.json RUN_DIR [SCENARIO.json RUN_DIR ...] [--build build]
                       [--check]

Regimes (times from the scenario's stand_s and velocity_profile, sim seconds):
  stand    : [0.3, stand_s]  (the controller stands; the EKF starts at t = 0)
  in place : walking with reference 0, from stand_s + 0.5 to the first speed change
  v = X    : reference flat at X > 0, from 1 s after it is reached to its end
Forward = the ground-truth heading's x axis (yaw of the torso), so a slow yaw drift of the
robot does not count as velocity error. Prints one markdown row per regime.
--check: exit 1 (a FAIL line each) unless the robot did not fall and, per regime: stepping
in place and walking, the EKF's forward RMS is below the baseline's; walking (v = X), at
most the issue's goal, 0.03 m/s; standing, at most STAND_MAX_MPS (both estimators are then
at the ~1 mm/s noise floor and the EKF does not reliably beat the baseline: see
docs/benchmarks.md, ## Estimator). Exit 2 (one line on stderr) on a missing or unreadable run.
"""
import argparse
import math
import os
import sys

import numpy as np

TOP = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..", ".."))
sys.path.insert(0, os.path.join(TOP, "tools", "scenario"))
import analyze  # noqa: E402
import lcmlog  # noqa: E402
import scenario as scen  # noqa: E402

WALK_GOAL_MPS = 0.03  # issue 5: <= 0.03 m/s RMS while walking
STAND_MAX_MPS = 0.005  # standing: a ceiling, not a comparison (both are ~1 mm/s)


def prefix_of(log):
    for _ts, ch, _d in lcmlog.events(log):
        if ch.endswith("TELEMETRY"):
            return ch[: -len("TELEMETRY")]
    raise ValueError(f"{log}: no TELEMETRY channel")


def regimes(s):
    """[(name, t0, t1)] from the scenario's stand time and velocity profile."""
    prof, out = s["velocity_profile"], [("stand", 0.3, s["stand_s"])]
    first_move = next((ta for (ta, _va), (_tb, vb) in zip(prof, prof[1:]) if vb != 0),
                      s["duration_s"])
    if first_move > s["stand_s"] + 1.0:
        out.append(("in place", s["stand_s"] + 0.5, first_move))
    for (ta, va), (tb, vb) in zip(prof, prof[1:]):
        if va == vb and va > 0 and tb - ta > 1.5:
            out.append((f"v = {va:g}", ta + 1.0, tb))
    return out


def forward_errors(a, tel_field, end):
    """(t, forward error, lateral error) of a telemetry velocity against ground truth."""
    idx = {int(q): i for i, q in enumerate(a["gseq"])}
    rows = []
    for k, q in enumerate(a["tel_seq"]):
        i = idx.get(int(q))
        if i is None or a["tel_t"][k] >= end:
            continue
        w, x, y, z = a["base_quat"][i]
        yaw = math.atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))
        e = np.array(a[tel_field][k][:2]) - a["base_linvel"][i, :2]
        c, sn = math.cos(yaw), math.sin(yaw)
        rows.append((a["tel_t"][k], c * e[0] + sn * e[1], -sn * e[0] + c * e[1]))
    return np.array(rows)


def rms(x):
    return float(np.sqrt(np.mean(np.square(x)))) if len(x) else float("nan")


def run_rows(scen_path, run_dir, build):
    s = scen.load(scen_path)
    log = os.path.join(run_dir, "run.lcmlog")
    states, gts, tel, _bad = analyze.read_log(log, prefix_of(log), build)
    a = analyze.arrays(states, gts, tel)
    a["base_quat"] = np.array([g.base_quat for g in gts])
    a["tel_vbase"] = np.array([m.v_baseline for m in tel])
    h = a["base_pos"][:, 2] - a["ground_base"]
    fall = np.nonzero(h < analyze.FALL_TORSO_HEIGHT_M)[0]
    end = a["t"][fall[0]] if len(fall) else math.inf
    ekf, base = forward_errors(a, "tel_vest", end), forward_errors(a, "tel_vbase", end)
    rows = []
    for name, t0, t1 in regimes(s):
        sel = (ekf[:, 0] >= t0) & (ekf[:, 0] < min(t1, end)) if len(ekf) else []
        if not np.count_nonzero(sel):
            rows.append((s["name"], name, t0, t1, None, None, None))
            continue
        rows.append((s["name"], name, t0, min(t1, end), rms(ekf[sel, 1]), rms(base[sel, 1]),
                     rms(ekf[sel, 2])))
    return rows, math.isfinite(end)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("pairs", nargs="+", help="SCENARIO.json RUN_DIR, repeated")
    ap.add_argument("--build", default=os.path.join(TOP, "build"))
    ap.add_argument("--check", action="store_true", help="assert EKF < baseline, goal")
    a = ap.parse_args()
    if len(a.pairs) % 2:
        print("velocity_accuracy: give SCENARIO.json RUN_DIR pairs", file=sys.stderr)
        return 2
    print("| run | regime | sim time (s) | EKF forward RMS (m/s) | baseline forward RMS (m/s) "
          "| EKF / baseline | EKF lateral RMS (m/s) |")
    print("|---|---|---|---|---|---|---|")
    fails = []
    for sp, rd in zip(a.pairs[::2], a.pairs[1::2]):
        try:
            rows, fell = run_rows(sp, rd, a.build)
        except (OSError, ValueError, KeyError, lcmlog.LogError, scen.ScenarioError) as e:
            print(f"velocity_accuracy: {rd}: {e}", file=sys.stderr)
            return 2
        if fell:
            fails.append(f"{rd}: the robot fell")
        for name, reg, t0, t1, e, b, lat in rows:
            fails += check_row(name, reg, e, b)
            if e is None:
                print(f"| {name} | {reg} | {t0:.1f}-{t1:.1f} | (no samples) | | | |")
                continue
            tag = " (fell later)" if fell else ""
            print(f"| {name}{tag} | {reg} | {t0:.1f}-{t1:.1f} | {e:.4f} | {b:.4f} | "
                  f"{e / b:.2f} | {lat:.4f} |")
    if a.check:
        for f in fails:
            print("FAIL " + f)
        return 1 if fails else 0
    return 0


def check_row(name, reg, e, b):
    """The --check criteria for one regime row; returns failure lines."""
    if e is None:
        return [f"{name} {reg}: no samples"]
    out = []
    if reg == "stand":
        if e > STAND_MAX_MPS:
            out.append(f"{name} {reg}: EKF {e:.4f} m/s above {STAND_MAX_MPS} while standing")
    elif not e < b:
        out.append(f"{name} {reg}: EKF {e:.4f} not below baseline {b:.4f} m/s")
    if reg.startswith("v =") and e > WALK_GOAL_MPS:
        out.append(f"{name} {reg}: EKF {e:.4f} m/s above the goal {WALK_GOAL_MPS}")
    return out


if __name__ == "__main__":
    sys.exit(main())
