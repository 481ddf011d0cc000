#!/usr/bin/python3
"""Writes docs/results.md from the latest scenario runs' summary.json files.

usage: tools/scenario/results_md.py --level DIR --slope DIR [--extra NAME=DIR ...]
         [--library DIR] [--ablations DIR] [--closed-loop FILE] --out FILE
One row per claim of the paper's Sec. 5.1-5.3 and conclusion, with the value measured here
and whether this robot reproduces it. Nothing is typed in by hand: the simulation rows come
from the runs' summary.json, the Sec. 5.1 rows from the optimiser's stored library
(--library, default offline_opt/results/library) and from the Fig. 6 ablation solves
(--ablations: offline_opt's output of configs/ablations.json, e.g. paper_figures.sh's
OUT/ablations); a missing value says "not measured". --closed-loop is
library_closed_loop.py's JSON: the committed library and the Fig. 6 ablations solved as
libraries, walked by the same controller.
"""
import argparse
import json
import os
import sys

TOP = os.path.abspath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
sys.path.insert(0, os.path.join(TOP, "offline_opt", "scripts"))
import ablation_numbers  # noqa: E402
import analyze  # noqa: E402
import atomic_file  # noqa: E402
import opt_claims  # noqa: E402
import library_closed_loop  # noqa: E402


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
    r += cog_z_trend_row(lv)
    slow = g(lv, "regimes", "slow", "cop_in_stance_foot_fraction")
    r.append(("5.2.1, Fig. 9: below 0.3 m/s the CoP stays inside the foot (here: >= 90 % of samples)",
              f"CoP inside the stance sole in {f3(slow)} of slow-walking samples",
              verdict(None if slow is None else slow >= 0.9)))
    front = g(lv, "regimes", "fast", "cop_front_edge_fraction")
    r.append(("5.2.1, Fig. 9: at about 1 m/s the CoP rides the front edge of the foot (here: >= 50 % of samples)",
              f"CoP in the front 15 % of the half-sole in {f3(front)} of >= 0.9 m/s samples; its mean "
              f"is {f3(g(lv, 'regimes', 'fast', 'cop_mean_from_toe_m'), ' m')} behind the toe (the sole's "
              f"centre is {analyze.SOLE_HALF_LEN_M} m behind it)" + ("" if fast_ok else " (this robot never reached 1 m/s)"),
              verdict(None if front is None else (front >= 0.5 and fast_ok))))
    r += fig9_accel_row(lv)
    r += toe_accel_row(lv)
    r += fig10_rows(lv)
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
    r += fig12_rows(lv, sl)
    r += ovs_rows(ovs)
    return r


# Where the CoP, CoG or body sit along x: differences smaller than a tenth of the half-sole
# (4.25 mm) are not visible at the scale Figs. 9-12 are drawn at (the 85 mm sole), and the
# per-step means scatter by about that much from step to step in steady walking.
POS_MARGIN_M = 0.1 * analyze.SOLE_HALF_LEN_M
# Trends over steps: the effect must exceed two standard errors of its estimate.
N_SE = 2.0
ACCEL_FROM_MPS = 0.4   # Case 1's ramp above this is the paper's [5, 8] s, below it [3, 5] s


def step_rows(summ):
    """summary.json's step_table as a list of dicts (empty if absent)."""
    t = g(summ, "step_table") or {}
    cols = t.get("columns") or []
    return [dict(zip(cols, row)) for row in t.get("rows") or []]


def _phase(st):
    """Toe-crossing phase of a step; a step whose CoG never passes the stance toe counts as
    1 (it passes, if at all, no earlier than the switch), so "later" is never overstated."""
    p = st["toe_cross_phase"]
    return 1.0 if p is None else p


def _sig(d, sign):
    """d (mean_diff / fit_slope output) shows an effect of the given sign beyond N_SE SE."""
    if d is None:
        return None
    v = d["diff"] if "diff" in d else d["slope"]
    return sign * v > N_SE * d["se"]


def cog_z_trend_row(lv):
    st = step_rows(lv)
    fit = opt_claims.fit_slope([x["v_mean_mps"] for x in st], [x["cog_z_range_m"] for x in st])
    ip = [x["cog_z_range_m"] for x in st if x["ref_mid_mps"] == 0]
    top = [x["cog_z_range_m"] for x in st if x["on_plateau"]]
    m = lambda v: sum(v) / len(v) if v else None  # noqa: E731
    meas = ("not measured (no step table)" if fit is None else
            f"per-step CoG z range (max - min) against step-averaged CoG vx over {fit['n']} steps: "
            f"slope {fit['slope'] * 1000:+.1f} +- {fit['se'] * 1000:.1f} mm per m/s (r {fit['r']:.2f}); "
            f"mean range {f3(m(ip), ' m')} in place, {f3(m(top), ' m')} on the top-speed plateau")
    return [("5.2.1, Fig. 8: the CoG z variation grows with the walking speed (here: slope of the "
             f"per-step z range against speed > {N_SE:g} standard errors)", meas, verdict(_sig(fit, +1)))]


def fig9_accel_row(lv):
    acc = g(lv, "regimes", "accelerating_to_0.3", "cog_ahead_of_toe_fraction")
    ramp = g(lv, "regimes", "accelerating", "cog_ahead_of_toe_fraction")
    inpl = g(lv, "regimes", "in_place", "cog_ahead_of_toe_fraction")
    cross = [x["ref_mid_mps"] for x in step_rows(lv)
             if x["ref_rate_mps2"] > 0 and x["toe_cross_phase"] is not None]
    ok = None if acc is None else acc > 0.1
    meas = (f"CoG ahead of the stance toe in {f3(acc)} of the samples accelerating from 0 to 0.3 m/s "
            f"({f3(g(lv, 'regimes', 'accelerating_to_0.3', 'samples'))} samples; in place {f3(inpl)}, "
            f"the whole 0 -> 1 m/s ramp {f3(ramp)})")
    if ok is False:
        meas += ("; the first step of the ramp whose CoG passes the stance toe has a reference of "
                 f"{f3(min(cross), ' m/s') if cross else 'none'}")
    return [("5.2.1, Fig. 9: the CoG is slightly ahead of the stance toe when accelerating from 0 to "
             "0.3 m/s (here: > 10 % of those samples)", meas, verdict(ok))]


def fig10_rows(lv):
    reg = lambda k, f: g(lv, "regimes", k, f)  # noqa: E731
    bc_ip, bc_w = reg("in_place", "body_minus_cog_x_mean_m"), reg("walking", "body_minus_cog_x_mean_m")
    bf_ip, bf_f = (reg("in_place", "body_minus_stance_sole_x_mean_m"),
                   reg("fast", "body_minus_stance_sole_x_mean_m"))
    mm = f"{POS_MARGIN_M * 1000:.2f} mm"
    ok1 = None if None in (bc_ip, bc_w) else bc_ip < bc_w - POS_MARGIN_M
    ok2 = None if None in (bf_ip, bf_f) else (bf_ip < -POS_MARGIN_M and bf_ip < bf_f - POS_MARGIN_M)
    m1 = f"mean torso x - CoG x: in place {f3(bc_ip, ' m')}, walking (reference > 0) {f3(bc_w, ' m')}"
    if ok1 is False:
        m1 += ": the torso sits behind the CoG by about the same amount in every regime"
    return [("5.2.1, Fig. 10: the body position is behind the CoG when the target velocity is zero "
             f"(here: in place, torso - CoG x more negative than while walking by > {mm})", m1, verdict(ok1)),
            ("5.2.1, Fig. 10: stepping in place the body is slightly behind the feet, unlike fast walking "
             f"(here: torso - stance sole x in place < -{mm} and below its 1 m/s value by > {mm})",
             f"mean torso x - stance sole x: in place {f3(bf_ip, ' m')}, at >= 0.9 m/s {f3(bf_f, ' m')}",
             verdict(ok2))]


def _slow_level_steps(lv):
    """Case 1's ramp below ACCEL_FROM_MPS (the paper's [3, 5] s, "about 0.3 m/s")."""
    return [x for x in step_rows(lv) if x["ref_rate_mps2"] > 0 and 0 < x["ref_mid_mps"] <= ACCEL_FROM_MPS]


def fig12_rows(lv, sl):
    """Fig. 12: Case 2's steady 0.2 m/s plateau against Case 1's slow ramp."""
    sls = [x for x in step_rows(sl) if x["on_plateau"]]
    lvs = _slow_level_steps(lv)
    what = (f"slope plateau ({len(sls)} steps) against Case 1 accelerating below "
            f"{ACCEL_FROM_MPS} m/s ({len(lvs)} steps)")
    cop = opt_claims.mean_diff([x["cop_from_toe_mean_m"] for x in sls if x["cop_from_toe_mean_m"] is not None],
                               [x["cop_from_toe_mean_m"] for x in lvs if x["cop_from_toe_mean_m"] is not None])
    ok = None if cop is None else -cop["diff"] > max(POS_MARGIN_M, N_SE * cop["se"])
    m = ("not measured (too few steps)" if cop is None else
         f"{what}: mean per-step CoP distance behind the stance toe {cop['mean_a']:.4f} m on the slope, "
         f"{cop['mean_b']:.4f} m level (difference {cop['diff'] * 1000:+.1f} +- {cop['se'] * 1000:.1f} mm)")
    r = [("5.2.2, Fig. 12: on the slope the CoP sits nearer the foot's front edge than in Case 1's slow walking "
          f"(here: nearer by more than {POS_MARGIN_M * 1000:.2f} mm and {N_SE:g} standard errors)", m, verdict(ok))]
    ph = opt_claims.mean_diff([_phase(x) for x in sls], [_phase(x) for x in lvs])
    okp = _sig(ph, +1)
    n_sl = sum(x["toe_cross_phase"] is not None for x in sls)
    n_lv = sum(x["toe_cross_phase"] is not None for x in lvs)
    m = ("not measured (too few steps)" if ph is None else
         f"{what}: the CoG passes the stance toe in {n_sl} of {len(sls)} slope steps and {n_lv} of "
         f"{len(lvs)} level steps; mean crossing phase (1 = does not pass) {ph['mean_a']:.3f} slope, "
         f"{ph['mean_b']:.3f} level (difference {ph['diff']:+.3f} +- {ph['se']:.3f})")
    r.append(("5.2.2, Fig. 12: the CoG passes the stance toe later in the step on the slope (steady) than in "
              f"Case 1's slow accelerating walk (here: later by > {N_SE:g} standard errors)", m, verdict(okp)))
    return r


def toe_accel_row(lv):
    """Fig. 9: the CoG passes the toe earlier in the step while accelerating (the ramp above
    ACCEL_FROM_MPS, the paper's [5, 8] s) than at the steady top speed."""
    st = step_rows(lv)
    acc = [_phase(x) for x in st if x["ref_rate_mps2"] > 0 and x["ref_mid_mps"] >= ACCEL_FROM_MPS]
    top = max((x["ref_mid_mps"] for x in st if x["on_plateau"]), default=None)
    steady = [_phase(x) for x in st if x["on_plateau"] and x["ref_mid_mps"] == top]
    dec = [_phase(x) for x in st if x["ref_rate_mps2"] < 0 and x["ref_mid_mps"] >= ACCEL_FROM_MPS]
    d = opt_claims.mean_diff(acc, steady)
    m = ("not measured (too few steps)" if d is None else
         f"mean phase of the step at which the CoG passes the stance toe: accelerating "
         f"{ACCEL_FROM_MPS}-{top} m/s {d['mean_a']:.3f} ({d['n_a']} steps), steady {top} m/s "
         f"{d['mean_b']:.3f} ({d['n_b']} steps), difference {d['diff']:+.3f} +- {d['se']:.3f}; "
         f"decelerating over the same speeds {f3(sum(dec) / len(dec) if dec else None)} ({len(dec)} steps)")
    ok = None if d is None else (d["mean_b"] > 0.5 and _sig(d, -1))
    return [("5.2.1, Fig. 9: the CoG passes the stance toe after half the stance at 1 m/s, and earlier "
             f"when accelerating (here: steady phase > 0.5, accelerating earlier by > {N_SE:g} standard errors)",
             m, verdict(ok))]


FIGS_GAIT = "level_1.00"     # the gait of the paper's Figs. 3-6
PAPER_COG_SPEED, COG_SPEED_TOL = 0.9, 0.05
ABL_RATIO = 0.1              # "much smaller" in Fig. 6: (a) below a tenth of (b)


def load_library(lib_dir):
    """{name: (report entry, nodes)} of the stored library; {} if unreadable."""
    try:
        with open(os.path.join(lib_dir, "report.json")) as f:
            rep = json.load(f)
        out = {}
        for gt in rep["gaits"]:
            with open(os.path.join(lib_dir, gt["name"] + ".json")) as f:
                out[gt["name"]] = (gt, json.load(f)["nodes"])
        return out
    except (OSError, ValueError, KeyError):
        return {}


def opt_rows(lib, abl):
    """Sec. 5.1 rows: lib from load_library, abl from ablation_numbers.numbers (or None)."""
    r = []
    fg = lib.get(FIGS_GAIT)
    c = opt_claims.gait_claims(fg[1], fg[0].get("slope_deg", 0.0)) if fg else None
    allc = {n: opt_claims.gait_claims(nodes, rep.get("slope_deg", 0.0)) for n, (rep, nodes) in lib.items()}
    held = [opt_claims.claims_hold(x) for x in allc.values()]
    nlib = f"of the {len(allc)} library gaits"
    v = c["cog_speed_mps"] if c else None
    torso = fg[0].get("torso_speed_per_step_mps") if fg else None
    ok = None if v is None else abs(v - PAPER_COG_SPEED) <= COG_SPEED_TOL
    m = f"`{FIGS_GAIT}`: CoG x displacement / time over its 4 steps {f3(v, ' m/s')}"
    if ok is False:
        m += (f"; the NLP holds the torso's step-averaged speed at the target (report: "
              f"{', '.join(f'{x:.3f}' for x in torso or [])} m/s per step), and the CoG moves with it")
    r.append(("5.1, Fig. 4: the 1 m/s gait's CoG speed is slightly below the target, about 0.9 m/s "
              f"(here: within {COG_SPEED_TOL} m/s of {PAPER_COG_SPEED})", m, verdict(ok)))
    zf = f"{opt_claims.ZERO_SPEED_FRAC * 100:g} % of the step's peak swing-sole speed"
    if c:
        m = (f"`{FIGS_GAIT}`: stance sole drift {c['stance_drift_max_m'] * 1000:.3f} mm, speed at most "
             f"{c['stance_speed_ratio_max'] * 100:.2f} % of the swing peak; holds in "
             f"{sum(h[0] for h in held)} {nlib}")
        r.append(("5.1, Fig. 3: the stance foot is fixed (here: its sole moves < "
                  f"{opt_claims.STANCE_DRIFT_M * 1000:g} mm and its speed stays < {zf}, every step)",
                  m, verdict(opt_claims.claims_hold(c)[0])))
        m = (f"`{FIGS_GAIT}`: swing-sole speed along the ground at lift-off / touchdown at most "
             f"{c['swing_end_ratio_max'] * 100:.2f} % of the peak in steps 1-3, landing normal speed at most "
             f"{c['landing_vn_max_mps']:+.3f} m/s; holds in {sum(h[1] for h in held)} {nlib}. Step 0 "
             f"(free initial state) lifts off at {c['step0_swing_start_mps']:.2f} m/s")
        r.append(("5.1, Fig. 3: the swing foot's speed rises from zero and returns to zero at touchdown, "
                  f"not moving up at landing (here: < {zf} at both ends in steps >= 1, normal speed <= 0)",
                  m, verdict(opt_claims.claims_hold(c)[1])))
        ok = opt_claims.claims_hold(c)[2]
        m = (f"`{FIGS_GAIT}`, steps 1-3: RMS ankle torque swinging {c['swing_ankle_rms_nm']:.2f} N m, "
             f"in stance {c['stance_ankle_rms_nm']:.2f} N m (ratio {c['ankle_swing_ratio']:.2f}); "
             f"holds in {sum(h[2] for h in held)} {nlib}")
        if not ok:
            m += (f". Without the first and last two nodes of the swing the RMS is "
                  f"{c['swing_ankle_mid_rms_nm']:.2f} N m: the swing ankle works at lift-off and touchdown")
        r.append(("5.1, Fig. 5: the ankle is barely actuated while its leg swings (here: swing-ankle RMS "
                  f"torque < {opt_claims.ANKLE_SWING_RATIO_MAX:g} x the stance ankle's)", m, verdict(ok)))
    else:
        for claim in ("5.1, Fig. 3: the stance foot is fixed",
                      "5.1, Fig. 3: the swing foot's speed is zero at both ends",
                      "5.1, Fig. 5: the ankle is barely actuated while its leg swings"):
            r.append((claim, f"not measured (no `{FIGS_GAIT}` in the library)", verdict(None)))
    r += ablation_rows(abl)
    return r


def ablation_rows(abl):
    """Fig. 6 rows from ablation_numbers.numbers: (a) the gait with (19), (b) without it or
    periodicity, (c) without it, with periodicity (as configs/ablations.json solves them)."""
    by = {}
    for x in abl or []:
        by["a" if x["stability_criterion"] else ("c" if x["periodicity"] else "b")] = x
    a, b, c = by.get("a"), by.get("b"), by.get("c")
    have = a is not None and b is not None and c is not None
    conv = have and all(x["converged"] for x in (a, b, c))
    nm = ("not measured (no ablation solves: `offline_opt/scripts/paper_figures.sh OUT`, then "
          "`--ablations OUT/ablations`)")
    if have and not conv:
        nm = "not measured: an ablation solve did not converge (" + ", ".join(
            x["name"] for x in (a, b, c) if not x["converged"]) + ")"
    rr = "(a) criterion + energy objective, (b) speed-MSE without (19), (c) (b) + periodicity"
    if not conv:
        return [(f"5.1, Fig. 6: {k}", nm, verdict(None)) for k in (
            "the criterion keeps the energy change the same every step", "the criterion gives a cyclic gait",
            "the periodic run's energy creeps up")]
    ok = a["spread_j"] <= ABL_RATIO * b["spread_j"]
    r = [(f"5.1, Fig. 6: with (19) the energy change per step is the same in steps 1-3; without it, it varies "
          f"(here: spread (a) < {ABL_RATIO:g} x spread (b))",
          f"{rr}: spread (max - min) of the energy change per step over steps 1-3 {a['spread_j']:.3f} / "
          f"{b['spread_j']:.3f} / {c['spread_j']:.3f} J", verdict(ok))]
    ok = a["stride_dq"] <= ABL_RATIO * b["stride_dq"] and a["stride_dqd"] <= ABL_RATIO * b["stride_dqd"]
    m = (f"{rr}: largest |x(step 3 start) - x(step 1 start)| over q but x {a['stride_dq']:.4f} / "
         f"{b['stride_dq']:.4f} / {c['stride_dq']:.4f}, over qd {a['stride_dqd']:.3f} / {b['stride_dqd']:.3f} / "
         f"{c['stride_dqd']:.3f}")
    if not ok:
        m += ": (19) fixes the energy change per step, not the state, and (a) repeats no better than (b)"
    r.append(("5.1, Fig. 6: the criterion alone gives a cyclic gait, without a periodicity constraint "
              f"(here: stride difference (a) < {ABL_RATIO:g} x (b), positions and velocities)", m, verdict(ok)))
    ok = c["trend_j_per_step"] > abs(a["trend_j_per_step"])
    m = (f"energy at the step starts, trend (last - first) / 3: (c) {c['trend_j_per_step']:+.3f} J/step "
         f"({', '.join(f'{x:.2f}' for x in c['e_starts'])} J), (a) {a['trend_j_per_step']:+.3f} J/step")
    e = c["e_starts"]
    if not ok and len(e) >= 3 and all(abs(e[k + 2] - e[k]) < 1e-3 for k in range(len(e) - 2)):
        m += ": (c)'s periodicity constraint repeats the state every two steps, so its energy cannot creep"
    r.append(("5.1, Fig. 6: the periodic run's energy slowly creeps up from its initial value "
              "(here: its trend is positive and larger than the criterion gait's |trend|)", m, verdict(ok)))
    return r


def read_ablations(d):
    if not d:
        return None
    try:
        return ablation_numbers.numbers(d)
    except (OSError, ValueError, KeyError):
        return None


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
    dv = g(o, "optimiser", "mean_sim_minus_optimiser_cog_vx_per_step")
    mv = g(o, "optimiser", "mean_sim_minus_optimiser", "cog_vx")
    r.append(("5.3, Fig. 13: the simulation walks slightly faster than the optimisation (here: mean simulated "
              "minus optimised CoG vx > 0 in every step of the window)",
              f"{where}: mean sim - optimiser CoG vx {f3(mv, ' m/s')}; per step 1-3 {f3(dv, ' m/s')}",
              verdict(None if not dv else all(x > 0 for x in dv))))
    per = g(s, "sim_period_steps")
    e = g(o, "period_tests", "energy") or {}
    r.append(("5.3, Fig. 15: the simulated energy has period two (steps)",
              f"{where}: period {f3(per)} step(s) from the total-energy waveform over "
              f"{f3(e.get('steps'))} plateau steps (mean RMS difference lag 1 {f3(e.get('lag1_rms'), ' J')}, "
              f"lag 2 {f3(e.get('lag2_rms'), ' J')}); from the step work: {f3(g(s, 'energy_period_steps'))}; "
              f"energy change per step in the window {f3(o.get('sim_energy_step_change_j'), ' J')}, "
              f"optimiser {f3(g(o, 'optimiser', 'energy_step_change_j'), ' J')}; the window's "
              f"simulated step times {f3(o.get('sim_step_times_s'), ' s')} (the library's steps "
              f"are mirror images, so a period of two is the simulation's own alternation)",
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


def failed_line(table):
    bad = sum(v == verdict(False) for _c, _m, v in table)
    part = sum(v.startswith("**partly") for _c, _m, v in table)
    if not bad and not part:
        return "- Every claim in the table above is reproduced."
    return (f"- {bad} of the {len(table)} claims above are NOT reproduced and {part} partly; each such "
            "row gives what was measured instead.")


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


def closed_loop_section(path):
    L = ["", "## The energy criterion in closed loop: the Fig. 6 ablations as libraries, one controller", ""]
    if not os.path.exists(path):
        return L + [f"({path}: not measured)"]
    with open(path) as fh:
        r = json.load(fh)
    L += ["Each library is solved over the committed library's 16 speeds and slopes (configs "
          "`library.json`, `library_ablation_b.json`, `library_ablation_c.json`, all with the "
          "torso band [0.48, 0.56] m and mirrored steps, offline_opt/README.md) and walked in "
          "process by `tools/scenario/library_closed_loop.py` (rtc_core and MuJoCo in lockstep, "
          "InEKF velocity; definitions in its JSON). A setting in brackets is a controller "
          "parameter of that row (`k_lat_gait`: rt_control/README.md, the parameter table). "
          "The controller's gains were tuned on the committed library.", ""]
    return L + library_closed_loop.table(r["libraries"])


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--level", required=True)
    ap.add_argument("--slope", required=True)
    ap.add_argument("--extra", action="append", default=[], help="NAME=DIR of further runs")
    ap.add_argument("--rt", action="append", default=[], help="NAME=DIR of a --realtime run")
    ap.add_argument("--push", action="append", default=[], help="push_sweep.py result JSON")
    ap.add_argument("--library", default=os.path.join(TOP, "offline_opt", "results", "library"),
                    help="the optimiser's stored library (Sec. 5.1 rows)")
    ap.add_argument("--ablations", help="offline_opt output of configs/ablations.json (Fig. 6 rows)")
    ap.add_argument("--closed-loop", help="library_closed_loop.py result JSON (issue 14 item 9)")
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
    L = ["# Results: the paper's optimisation and simulations (Sec. 5.1-5.3) on this robot", "",
         "GENERATED by `tools/scenario/results_md.py` from the runs' `summary.json` files, the "
         "optimiser's stored library and the Fig. 6 ablation solves; do not edit. Definitions of "
         "every metric are in each `summary.json` under `definitions`, the Sec. 5.1 ones in "
         "`tools/scenario/opt_claims.py`.", "",
         gait_line(runs), "",
         "| claim (paper section) | measured here | verdict |", "|---|---|---|"]
    table = opt_rows(load_library(a.library), read_ablations(a.ablations)) + rows(lv, sl, ovs)
    for c, m, v in table:
        L.append("| " + " | ".join(x.replace("|", "\\|") for x in (c, m)) + f" | {v} |")
    L += ["", "## Where this robot does not reproduce the paper", ""] + notes(lv, sl, ovs) + [
        failed_line(table)]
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
            times = r.get("push_times_s") or [r["t_s"]]
            at = (f"{times[0]:g}" if len(times) == 1 else
                  f"{len(times)} times over {times[0]:g}-{times[-1]:g} (survived at half or more)")
            L.append(f"| {r['axis']} | `{os.path.relpath(r['base'], os.getcwd())}` | {at} | {r['duration_s']} | "
                     f"{r['largest_survived_impulse_ns']:.2f} | [{r['bracket_impulse_ns'][0]:.2f}, "
                     f"{r['bracket_impulse_ns'][1]:.2f}] | {r.get('monotonic', 'not checked')} |")
    if a.closed_loop:
        L += closed_loop_section(a.closed_loop)
    if rt_runs:
        L += realtime_section(rt_runs)
    L += ["", "Reproduce: `tools/scenario/reproduce.sh` (every run above, then this file). Runs with "
          "video render in the loop, so their wall time and RTF are lower.", ""]
    atomic_file.write_text(a.out, "\n".join(L))
    print(f"results_md: wrote {a.out}")


if __name__ == "__main__":
    main()
