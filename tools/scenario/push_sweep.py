#!/usr/bin/python3
"""Largest push survived: bisection over the force of one torso push, each trial a full
scenario run through the runner (lockstep, no video).

usage: tools/scenario/push_sweep.py BASE.json --axis x|y --out DIR [--t 10] [--dur 0.1]
       [--max-n 400] [--iters 6] [--push-times K] [--build DIR]
Writes DIR/push_<axis>.json: trials and the largest survived impulse (N*s). The base
scenario must not fall without a push (checked first); after the bisection, pushes of 25, 50
and 75 % of the limit are run too (bisection assumes survival is monotonic in the force).
--push-times K > 1 pushes at K times spread over one 0.5 m/s stride from --t, and a force
counts as survived at half of them or more: at one time survival is all or nothing with the
phase of the gait the push lands in.
"""
import argparse
import json
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import atomic_file  # noqa: E402
import scenario as scen  # noqa: E402

PUSH_T0 = 10.0  # s of scenario time (walk05_base.json's push)
STRIDE_S = 0.6  # two 0.3 s steps of the 0.5 m/s gait


def push_times(k, t0=PUSH_T0):
    """k push times (scenario s): t0 alone, or k spread over one stride at 0.5 m/s (two
    steps, 0.6 s) from t0, so that the push lands at every phase of both steps."""
    return [t0] if k == 1 else [round(t0 + i * STRIDE_S / k, 4) for i in range(k)]


def trial(base, axis, force, a, tag):
    """Survived at half or more of the push times (all of them for the unpushed run)."""
    times = push_times(a.push_times, a.t)
    if not force or len(times) == 1:
        return trial_at(base, axis, force, a, tag, a.t)
    ok = sum(trial_at(base, axis, force, a, f"{tag}_t{i}", t) for i, t in enumerate(times))
    print(f"push_sweep: {axis} {force * a.dur:6.2f} N*s survived at {ok} of {len(times)} push times",
          flush=True)
    return 2 * ok >= len(times)


def trial_at(base, axis, force, a, tag, t):
    s = json.loads(json.dumps(base))
    f = [0.0, 0.0, 0.0]
    f[0 if axis == "x" else 1] = force
    if force:
        s["pushes"] = [{"t_s": t, "force_n": f, "duration_s": a.dur}]
    s["name"] = f"{base.get('name', 'push')}_{axis}{force:g}"
    s["pass"] = {"no_fall": True}
    d = os.path.join(a.out, f"{axis}_{tag}")
    os.makedirs(d, exist_ok=True)
    path = os.path.join(d, "scenario.json")
    with open(path, "w") as fh:
        json.dump(s, fh, indent=1)
    r = subprocess.run([sys.executable, os.path.join(HERE, "run_scenario.py"), path, "--out", d,
                        "--build", a.build, "--no-video", "--no-figures", "--quiet"],
                       capture_output=True, text=True)
    if r.returncode == 2:
        raise SystemExit(f"push_sweep: run broke: {r.stderr.strip().splitlines()[-1]}")
    with open(os.path.join(d, "summary.json")) as fh:
        summ = json.load(fh)
    print(f"push_sweep: {axis} {force:7.1f} N x {a.dur} s = {force * a.dur:6.2f} N*s at {t:g} s: "
          f"{'FELL' if summ['fell'] else 'survived'}", flush=True)
    return not summ["fell"]


def bisect_largest(survives, hi, iters):
    """The largest x in [0, hi] that survives(x, tag) accepts, by bisection (which assumes
    survival is monotonic), then 25, 50 and 75 % of the result not tried yet, to check
    that. tag names the trial: "0", "1", ... and "check0", "check1", "check2".
    Returns (lo, hi, trials, check), trials and check lists of (x, survived)."""
    lo, trials = 0.0, []
    for i in range(iters):
        mid = 0.5 * (lo + hi)
        ok = survives(mid, f"{i}")
        trials.append((mid, ok))
        lo, hi = (mid, hi) if ok else (lo, mid)
    tried = {x for x, _ in trials}
    check = [(x, survives(x, f"check{k}"))
             for k, x in enumerate(lo * f for f in (0.25, 0.5, 0.75)) if x > 0 and x not in tried]
    return lo, hi, trials, check


def main():
    ap = argparse.ArgumentParser()
    ap.error = lambda m: sys.exit(f"push_sweep: {m} (see --help)")
    ap.add_argument("base")
    ap.add_argument("--axis", choices=("x", "y"), required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--t", type=float, default=PUSH_T0)
    ap.add_argument("--dur", type=float, default=0.1)
    ap.add_argument("--max-n", type=float, default=400.0)
    ap.add_argument("--iters", type=int, default=6)
    ap.add_argument("--push-times", type=int, default=1)
    ap.add_argument("--build", default=os.path.join(os.getcwd(), "build"))
    a = ap.parse_args()
    if a.push_times < 1:
        ap.error("--push-times must be >= 1")
    try:
        scen.load(a.base)
    except scen.ScenarioError as e:
        raise SystemExit(f"push_sweep: {e}")
    with open(a.base) as fh:
        base = json.load(fh)
    os.makedirs(a.out, exist_ok=True)
    if not trial(base, a.axis, 0.0, a, "none"):
        raise SystemExit("push_sweep: the base scenario falls without a push")
    lo, hi, tr, ck = bisect_largest(lambda f, tag: trial(base, a.axis, f, a, tag), a.max_n, a.iters)
    trials, check = ([{"force_n": f, "impulse_ns": f * a.dur, "survived": ok} for f, ok in x]
                     for x in (tr, ck))
    res = {"base": os.path.abspath(a.base), "axis": a.axis, "t_s": a.t, "duration_s": a.dur,
           "push_times_s": push_times(a.push_times, a.t),
           "trials": trials, "monotonic_check": check,
           "monotonic": all(c["survived"] for c in check), "largest_survived_force_n": lo,
           "largest_survived_impulse_ns": lo * a.dur,
           "bracket_impulse_ns": [lo * a.dur, hi * a.dur]}
    path = os.path.join(a.out, f"push_{a.axis}.json")
    atomic_file.write_text(path, json.dumps(res, indent=1))
    print(f"push_sweep: {a.axis}: largest survived impulse {lo * a.dur:.2f} N*s "
          f"(bracket [{lo * a.dur:.2f}, {hi * a.dur:.2f}]); smaller pushes all survived: "
          f"{res['monotonic']} -> {path}")


if __name__ == "__main__":
    main()
