#!/usr/bin/python3
"""Writes docs/results.md from the latest scenario runs' summary.json files.

usage: tools/scenario/results_md.py --level DIR --slope DIR [--extra NAME=DIR ...] --out FILE
One row per claim of the paper's Sec. 5.2-5.3 and conclusion, with the value measured here
and whether this robot reproduces it. Nothing is typed in by hand: every value comes from
a summary.json; a missing value says "not measured".
"""
import argparse
import json
import os
import sys


def load(d):
    p = os.path.join(d, "summary.json")
    if not os.path.exists(p):
        return None
    with open(p) as f:
        return json.load(f)


def g(summ, *path):
    v = summ
    for k in path:
        if not isinstance(v, dict) or k not in v or v[k] is None:
            return None
        v = v[k]
    return v


def f3(v, unit=""):
    if v is None:
        return "not measured"
    if isinstance(v, list):
        return "[" + ", ".join(f"{x:+.3f}" for x in v) + "]" + unit
    if isinstance(v, bool):
        return str(v)
    return f"{v:.3f}{unit}" if isinstance(v, float) else f"{v}{unit}"


def verdict(ok):
    return "not measured" if ok is None else ("reproduced" if ok else "**NOT reproduced**")


def reached(summ, v):
    """Did the run actually walk at v? (max step-averaged speed within 0.1 m/s of v)"""
    m = g(summ, "max_step_speed_mps")
    return m is not None and m >= v - 0.1


def rows(lv, sl, ovs):
    r = []
    fell = g(lv, "fell")
    fast_ok = lv is not None and reached(lv, 1.0)
    r.append(("5.2.1: Case 1 walks the 20 s profile 0 -> 1 m/s -> 0 without falling",
              f"fell {f3(fell)}, fall at {f3(g(lv, 'fall_time_s'), ' s')}, {f3(g(lv, 'steps'))} steps, "
              f"max step-averaged speed {f3(g(lv, 'max_step_speed_mps'), ' m/s')}",
              verdict(None if fell is None else (not fell and fast_ok))))
    pe = g(lv, "plateau_speed_error_mps")
    r.append(("5.2.1, Fig. 8: the CoG speed follows the reference (plateau error <= 0.05 m/s)",
              f"plateau error {f3(pe, ' m/s')} over {f3(g(lv, 'plateau_steps'))} steps, tracking RMSE "
              f"{f3(g(lv, 'speed_tracking_rmse_mps'), ' m/s')}",
              verdict(None if lv is None else (pe is not None and pe <= 0.05 and fast_ok))))
    zr = g(lv, "com_z_range_m")
    r.append(("5.2.1, Fig. 8: CoG height stays within (-0.03, 0.02) m of nominal",
              f"range {f3(zr, ' m')} (walking part, up to a fall)",
              verdict(None if zr is None else (zr[0] > -0.03 and zr[1] < 0.02 and not fell))))
    slow = g(lv, "regimes", "slow", "cop_in_stance_foot_fraction")
    r.append(("5.2.1, Fig. 9: below 0.3 m/s the CoP stays inside the foot (here: >= 90 % of samples)",
              f"CoP inside the stance sole in {f3(slow)} of slow-walking samples",
              verdict(None if slow is None else slow >= 0.9)))
    front = g(lv, "regimes", "fast", "cop_front_edge_fraction")
    r.append(("5.2.1, Fig. 9: at about 1 m/s the CoP rides the front edge of the foot (here: >= 50 % of samples)",
              f"CoP in the front 15 % of the half-sole in {f3(front)} of >= 0.9 m/s samples"
              + ("" if fast_ok else " (this robot never reached 1 m/s)"),
              verdict(None if front is None else (front >= 0.5 and fast_ok))))
    acc = g(lv, "regimes", "accelerating", "cog_ahead_of_toe_fraction")
    r.append(("5.2.1, Fig. 9: the CoG runs ahead of the stance toe when accelerating (here: > 10 % of samples)",
              f"CoG ahead of the stance toe in {f3(acc)} of accelerating samples",
              verdict(None if acc is None else acc > 0.1)))
    inpl = g(lv, "regimes", "in_place", "body_minus_cog_x_mean_m")
    r.append(("5.2.1, Fig. 10: walking in place, the body position stays behind the CoG",
              f"mean torso x - CoG x in place {f3(inpl, ' m')}",
              verdict(None if inpl is None else inpl < 0)))
    sfell = g(sl, "fell")
    spe = g(sl, "plateau_speed_error_mps")
    r.append(("5.2.2, Fig. 11: 5 deg slope at 0.2 m/s, tracked, no fall",
              f"fell {f3(sfell)}, plateau error {f3(spe, ' m/s')}, {f3(g(sl, 'steps'))} steps",
              verdict(None if sfell is None else (not sfell and spe is not None and spe <= 0.05))))
    res = g(sl, "slope_fit_residual_m")
    r.append(("5.2.2, Fig. 11: after the start the CoG height rises linearly",
              f"fit rate {f3(g(sl, 'slope_fit_rate_mps'), ' m/s')} (expected "
              f"{f3(g(sl, 'slope_expected_rate_mps'), ' m/s')}), RMS residual {f3(res, ' m')}",
              verdict(None if res is None else (res < 0.01 and not sfell))))
    sl_walked = (g(sl, "steps") or 0) >= 4
    d_sl = g(sl, "regimes", "slow", "cop_mean_from_toe_m") if sl_walked else None
    d_lv = g(lv, "regimes", "slow", "cop_mean_from_toe_m")
    r.append(("5.2.2, Fig. 12: on the slope the CoP sits nearer the foot's front edge than on level ground",
              f"mean CoP distance from the toe: slope {f3(d_sl, ' m')}, level slow walking {f3(d_lv, ' m')}"
              + ("" if sl_walked else f" (the slope run took {f3(g(sl, 'steps'))} steps: no comparison)"),
              verdict(None if d_sl is None or d_lv is None else d_sl < d_lv)))
    r += ovs_rows(ovs)
    return r


OVS_VX_RMS, OVS_Z_RMS = 0.1, 0.02  # m/s, m: "follows the optimised gait" here


def pick_ovs(runs):
    """(name, summary) of the run for Fig. 13-15: Case 1 if it has four steps at speed, else
    the run that has them at the highest speed."""
    ok = [(n, s) for n, _d, s in runs if s is not None and g(s, "opt_vs_sim", "status") == "ok"]
    for n, s in ok:
        if n == "level_walk":
            return n, s
    ok = [x for x in ok if g(x[1], "mode") == "lockstep"
          and "slope_" not in (g(x[1], "opt_vs_sim", "optimiser", "file") or "")]
    return max(ok, key=lambda x: g(x[1], "opt_vs_sim", "speed_mps")) if ok else (None, None)


def ovs_rows(ovs):
    name, s = ovs
    o = g(s, "opt_vs_sim") or {}
    where = (f"run `{name}` at {o.get('speed_mps')} m/s, sim {f3(o.get('window_s'))} s"
             if name else "no run with four steps at a steady speed")
    rms = g(o, "optimiser", "rms_sim_minus_optimiser") or {}
    hrms = g(o, "controller_gait", "rms_sim_minus_controller_gait") or {}
    gen = g(o, "controller_gait", "generator")
    vx, z = rms.get("cog_vx"), rms.get("cog_z")
    r = [("5.3, Fig. 13-14: the simulated CoG x velocity and height, knee velocity and torque "
          f"follow the optimised gait (here: RMS CoG vx <= {OVS_VX_RMS} m/s and CoG z <= {OVS_Z_RMS} m)",
          f"{where}: RMS sim - optimiser (`{g(o, 'optimiser', 'name')}`) CoG vx {f3(vx, ' m/s')}, "
          f"z {f3(z, ' m')}, knee qd {f3(rms.get('knee_qd'), ' rad/s')}, knee tau "
          f"{f3(rms.get('knee_tau'), ' N m')}; the controller plays `{gen}` (RMS sim - that gait: "
          f"CoG vx {f3(hrms.get('cog_vx'), ' m/s')}, knee tau {f3(hrms.get('knee_tau'), ' N m')})",
          verdict(None if vx is None else (vx <= OVS_VX_RMS and z <= OVS_Z_RMS)))]
    per = g(s, "sim_period_steps")
    e = g(o, "period_tests", "energy") or {}
    r.append(("5.3, Fig. 15: the simulated energy has period two (steps)",
              f"{where}: period {f3(per)} step(s) from the total-energy waveform over "
              f"{f3(e.get('steps'))} plateau steps (mean RMS difference lag 1 {f3(e.get('lag1_rms'), ' J')}, "
              f"lag 2 {f3(e.get('lag2_rms'), ' J')}); from the step work: {f3(g(s, 'energy_period_steps'))}; "
              f"energy change per step in the window {f3(o.get('sim_energy_step_change_j'), ' J')}, "
              f"optimiser {f3(g(o, 'optimiser', 'energy_step_change_j'), ' J')}",
              period_verdict(per, g(s, "energy_period_steps"))))
    return r


def period_verdict(wave, work):
    """Both period tests agree, or say plainly that they do not."""
    if wave is None and work is None:
        return verdict(None)
    if wave == work or None in (wave, work):
        return verdict((wave or work) == 2)
    return (f"**partly**: step work period {work}, total-energy waveform period {wave}")


def gait_line(runs):
    cg = [g(s, "opt_vs_sim", "controller_gait") for _n, _d, s in runs if s is not None]
    cg = [c for c in cg if c and c.get("status") == "ok"]
    if not cg:
        return "The gait library the controller ran is not recorded in these runs."
    c = cg[0]
    opt, boot = c.get("level_speeds_optimised"), c.get("level_speeds_bootstrap")
    sp = lambda v: ", ".join(f"{x:.2f}" for x in v) if v else "none"  # noqa: E731
    return (f"The controller ran the gait library `{c.get('generator')}` (`gaitlib/include/"
            "cosmos_gaitlib.h`, read back by `gaitlib_dump`). Level gaits from the optimiser at "
            f"{sp(opt)} m/s; BOOTSTRAP (not optimised) gaits at {sp(boot)} m/s.")


def notes(lv, sl, ovs=(None, None)):
    """Plain statements drawn from the runs (no hand-typed numbers)."""
    n = []
    o = g(ovs[1], "opt_vs_sim", "optimiser") or {}
    rms, bias = o.get("rms_sim_minus_optimiser") or {}, o.get("mean_sim_minus_optimiser") or {}
    if rms and not (rms["cog_vx"] <= OVS_VX_RMS and rms["cog_z"] <= OVS_Z_RMS):
        n.append(f"- Fig. 13-14 (run `{ovs[0]}`): against the optimiser's `{o.get('name')}`, the "
                 f"simulated CoG is on average {f3(bias.get('cog_z'), ' m')} higher (negative: lower) "
                 f"and {f3(bias.get('cog_vx'), ' m/s')} faster; RMS CoG vx {f3(rms.get('cog_vx'), ' m/s')}, "
                 f"z {f3(rms.get('cog_z'), ' m')}, knee torque {f3(rms.get('knee_tau'), ' N m')} "
                 f"(mean difference {f3(bias.get('knee_tau'), ' N m')}).")
    if lv is not None and lv["fell"]:
        n.append(f"- Case 1: the robot reaches a step-averaged {f3(g(lv, 'max_step_speed_mps'), ' m/s')} "
                 f"(reference 1 m/s) but falls at {f3(g(lv, 'fall_time_s'), ' s')} of the 20 s profile "
                 f"(e-stop {lv['estop']}). Steps on the plateau before the fall: "
                 f"{f3(g(lv, 'plateau_steps'))} counted after the 2 s settling time.")
    if sl is not None and sl["fell"] and (g(sl, "steps") or 0) == 0:
        n.append(f"- Case 2: the controller does not stand on the 5 deg slope. It falls at "
                 f"{f3(g(sl, 'fall_time_s'), ' s')} (tilt e-stop), before its first step. The same "
                 "happens standing only and on a 2 deg slope (runs `slope5_stand_only`, "
                 "`slope2_walk` below, if listed). So the slope claims are not measured.")
    if g(lv, "sim_period_steps") == 1:
        e = g(lv, "opt_vs_sim", "period_tests", "energy") or {}
        n.append("- Fig. 15: on Case 1's 1 m/s plateau the simulated total energy repeats every step, "
                 f"not every two (over {f3(e.get('steps'))} steps: lag-1 {f3(e.get('lag1_rms'), ' J')}, "
                 f"lag-2 {f3(e.get('lag2_rms'), ' J')}); the step work says period "
                 f"{f3(g(lv, 'energy_period_steps'))}.")
    st = g(lv, "opt_vs_sim", "controller_gait", "looked_up_gaits_status") or []
    if any("bootstrap" in x for x in st):
        n.append("- At Case 1's top speed the controller looked up BOOTSTRAP gaits, not the "
                 "optimiser's; the paper's claims about the optimised gait are about another library.")
    return n


FAULTS = {1: "stale sensor", 2: "non-finite", 4: "joint limit", 8: "torque limit", 16: "tilt",
          32: "e-stop", 64: "bad request"}


def fault_names(bits):
    return "+".join(v for k, v in FAULTS.items() if bits & k) or "none"


def pct(d, unit=" ms"):
    if not d:
        return "not measured"
    return f"{d['p50']:.2f} / {d['p99']:.2f} / {d['max']:.1f}{unit}"


def realtime_section(rt_runs):
    L = ["", "## Real time (`--realtime`): sim_bridge and rt_control free-running at 1 kHz over udpm LCM", "",
         "Timing from the LCM log's kernel receive stamps (`rt_timing.py`) and one stall witness per "
         "CPU (`stall_witness.py`: a SCHED_FIFO thread above ours that does nothing). p50 / p99 / max.", "",
         "| run | scheduling | stale limit (ms) | fell | steps | plateau error (m/s) | first fault (culprit) | "
         "STATE interval (ms) | controller tick interval (ms) | sensor age at tick (ms) | "
         "sim / controller gaps > 5 ms (in a witness stall) | largest witness stall (ms) | deadline misses |",
         "|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    facts = []
    for name, d, s in rt_runs:
        t = g(s, "timing")
        if s is None or t is None:
            L.append(f"| {name} | ({d}: no real-time summary.json) |" + " |" * 11)
            continue
        pr = g(s, "realtime_setup", "sched_fifo_priority_sim")
        sched = f"SCHED_FIFO {pr}" if pr else "normal (SCHED_OTHER)"
        ff = t.get("first_fault")
        ffs = "none" if not ff else (f"{fault_names(ff['bits'])} at {ff['sim_time_s']:.3f} s "
                                     f"({ff['culprit']})")
        w = t.get("witness") or {}
        sg, cg = w.get("simulator_gaps_over_5ms") or {}, w.get("controller_gaps_over_5ms") or {}
        wl = max((c.get("largest_ms") or 0 for c in (w.get("per_cpu") or {}).values()), default=None)
        fell = f"{s['fell']}" + (f" at {s['fall_time_s']:.2f} s" if s.get("fall_time_s") else "")
        L.append(f"| {name} | {sched} | {g(s, 'realtime_setup', 'stale_ms')} | {fell} | {s['steps']} | "
                 f"{f3(s['plateau_speed_error_mps'])} | {ffs} | {pct(t.get('state_interval_ms'))} | "
                 f"{pct(t.get('tick_interval_ms'))} | {pct(t.get('state_age_at_tick_ms'))} | "
                 f"{sg.get('gaps')} ({sg.get('during_a_witness_stall')}) / {cg.get('gaps')} "
                 f"({cg.get('during_a_witness_stall')}) | {f3(wl)} | {t.get('deadline_misses')} |")
        if sg.get("gaps"):
            facts.append(f"- `{name}`: {sg.get('during_a_witness_stall')} of the simulator's "
                         f"{sg.get('gaps')} and {cg.get('during_a_witness_stall')} of the "
                         f"controller's {cg.get('gaps')} gaps > 5 ms fell in a stall of the "
                         "witness, i.e. of the vCPU itself.")
    return L + [""] + facts


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--level", required=True)
    ap.add_argument("--slope", required=True)
    ap.add_argument("--extra", action="append", default=[], help="NAME=DIR of further runs")
    ap.add_argument("--rt", action="append", default=[], help="NAME=DIR of a --realtime run")
    ap.add_argument("--push", action="append", default=[], help="push_sweep.py result JSON")
    ap.add_argument("--out", required=True)
    a = ap.parse_args()
    lv, sl = load(a.level), load(a.slope)
    if lv is None and sl is None:
        print(f"results_md: no summary.json in {a.level} or {a.slope}", file=sys.stderr)
        sys.exit(2)
    runs = [("level_walk", a.level, lv), ("slope_walk", a.slope, sl)]
    for e in a.extra:
        name, _, d = e.partition("=")
        runs.append((name, d, load(d)))
    rt_runs = []
    for e in a.rt:
        name, _, d = e.partition("=")
        rt_runs.append((name, d, load(d)))
    ovs = pick_ovs(runs)
    L = ["# Results: the paper's simulations (Sec. 5.2-5.3) on this robot", "",
         "GENERATED by `tools/scenario/results_md.py` from the runs' `summary.json` files; do not "
         "edit. Definitions of every metric are in each `summary.json` under `definitions`.", "",
         gait_line(runs), "",
         "| claim (paper section) | measured here | verdict |", "|---|---|---|"]
    for c, m, v in rows(lv, sl, ovs):
        L.append(f"| {c} | {m} | {v} |")
    L += ["", "## Where this robot does not reproduce the paper", ""] + (
        notes(lv, sl, ovs) or ["- Every claim in the table above is reproduced."])
    if ovs[0]:
        L += ["", f"Fig. 13-15 of run `{ovs[0]}`: `fig13_opt_vs_sim_cog.png`, `fig14_opt_vs_sim_knee.png`, "
              f"`fig15_opt_vs_sim_energy.png` in its output folder (`{dict((n, d) for n, d, _ in runs)[ovs[0]]}`)."]
    L += ["", "## Runs", "", "| run | scenario | mode | sim time (s) | wall (s) | RTF | passed | failed criteria | "
          "estimator v RMSE (m/s) | tick p99 (us) | CoP in support |", "|---|---|---|---|---|---|---|---|---|---|---|"]
    for name, d, s in runs + rt_runs:
        if s is None:
            L.append(f"| {name} | ({d}: no summary.json) | | | | | | | | | |")
            continue
        fc = "; ".join(s.get("failed_criteria") or []) or "-"
        L.append(f"| {name} | `{os.path.relpath(s['scenario'], os.getcwd())}` | {s['mode']} | "
                 f"{f3(s['sim_time_s'])} | {f3(s['wall_time_s'])} | {f3(s['realtime_factor'])} | "
                 f"{s['passed']} | {fc} | {f3(s['estimator_velocity_rmse_mps'])} | "
                 f"{f3(s['controller_tick_p99_us'])} | {f3(s['cop_in_support_fraction'])} |")
    if a.push:
        L += ["", "## Largest push survived (push_sweep.py: bisection, one torso push per run)", "",
              "| axis | base scenario | push at (s) | duration (s) | largest survived impulse (N s) | bracket (N s) | "
              "25/50/75 % of it survived too |",
              "|---|---|---|---|---|---|---|"]
        for pth in a.push:
            if not os.path.exists(pth):
                L.append(f"| ({pth}: not measured) | | | | | | |")
                continue
            with open(pth) as fh:
                r = json.load(fh)
            L.append(f"| {r['axis']} | `{os.path.relpath(r['base'], os.getcwd())}` | {r['t_s']} | {r['duration_s']} | "
                     f"{r['largest_survived_impulse_ns']:.2f} | [{r['bracket_impulse_ns'][0]:.2f}, "
                     f"{r['bracket_impulse_ns'][1]:.2f}] | {r.get('monotonic', 'not checked')} |")
    if rt_runs:
        L += realtime_section(rt_runs)
    L += ["", "Reproduce: `tools/scenario/reproduce.sh` (every run above, then this file). Runs with "
          "video render in the loop, so their wall time and RTF are lower.", ""]
    tmp = a.out + ".tmp"
    with open(tmp, "w") as f:
        f.write("\n".join(L))
    os.replace(tmp, a.out)
    print(f"results_md: wrote {a.out}")


if __name__ == "__main__":
    main()
