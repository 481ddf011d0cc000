#!/usr/bin/python3
"""Scenario analysis: reads the run's LCM log (decoded with the lcm-gen Python types) and
computes the summary metrics. Every definition is stated next to its code and repeated in
summary.json under "definitions", so a reader of the numbers knows what they mean.
"""
import math
import os
import sys

import numpy as np

import lcmlog
import scenario as scen

FALL_TORSO_HEIGHT_M = 0.35   # torso origin above the ground under it; standing is ~0.55
PLATEAU_SETTLE_S = 2.0       # steps starting this soon after a plateau starts are skipped
SLOPE_SETTLE_S = 3.0         # slope fit starts this long after the speed reaches its plateau
SOLE_HALF_LEN_M = 0.0425     # models/cosmos_body.xml sole geom (85 mm x 60 mm)
SOLE_HALF_WID_M = 0.03
SOLE_X_OFFSET_M = 0.0        # the sole geom centre is at the sole site in x
MODE_WALK, MODE_ESTOP = 2, 3

DEFINITIONS = {
    "fell": f"torso origin below {FALL_TORSO_HEIGHT_M} m above the ground under it, or an "
            "e-stop / tilt fault in the controller telemetry",
    "speed_tracking_rmse_mps": "RMS over walking steps of (step-averaged whole-body CoM x "
                               "velocity - reference at the step's mid time); reference = the "
                               "scenario's velocity_profile",
    "plateau_speed_error_mps": "mean |step-averaged CoM x velocity - reference| over steps lying "
                               "wholly inside a flat, non-zero segment of velocity_profile, "
                               f"skipping steps that start < {PLATEAU_SETTLE_S} s after the "
                               "segment starts; null if there is no such step",
    "com_z_range_m": "[min, max] while walking of CoM height above the ground under the CoM, "
                     "minus the nominal = its mean over the initial stand (t in [0.2 s, stand_s])",
    "cop_in_support_fraction": "fraction of walking samples with a foot in contact whose "
                               "whole-robot CoP lies in the convex hull of the contacting soles "
                               "(85 x 60 mm rectangles at the sole sites, aligned with x)",
    "steps": "stance-leg switches in the controller telemetry while in walk mode",
    "energy_period_steps": "1 or 2: lag-2 against lag-1 differences of the step work over "
                           "steps wholly on flat non-zero reference segments (>= 4 needed)",
    "energy_per_step_j": "mean over steps of the actuators' absolute mechanical work "
                         "sum_j |tau_j qd_j| dt (measured torque x true joint velocity)",
    "estimator_velocity_rmse_mps": "RMS of |telemetry v_est[0:2] - ground-truth torso velocity "
                                   "[0:2]| over all ticks before a fall",
    "baseline_velocity_rmse_mps": "the same for telemetry v_baseline (stance-leg kinematic "
                                  "velocity, low-passed, computed in the same run; all zero "
                                  "unless the controller runs its estimator)",
    "step_table": "per complete walking step: start and end (stance switches), mean CoM x "
                  "velocity, the reference at the step's mid time and its rate there (m/s^2, "
                  "central difference over 0.1 s), on_plateau (wholly inside a flat non-zero "
                  f"segment, starting >= {PLATEAU_SETTLE_S} s into it), the range (max - min) of "
                  "CoM height above the ground, toe_cross_phase = (first time the CoM x passes "
                  "the stance sole's toe, stance sole in contact - start) / step time, null if "
                  "it does not pass in the step, and the mean distance of the CoP behind the "
                  "stance toe (stance sole in contact)",
    "controller_tick_p99_us": "99th percentile of telemetry compute_ns (wall clock)",
    "slope_fit_residual_m": "RMS residual of a straight-line fit of CoM z against time, from "
                            f"{SLOPE_SETTLE_S} s after the speed plateau starts to the end",
    "slope_rate_error_frac": "|fitted CoM climb rate - plateau speed x tan(slope)| / the latter: "
                             "the CoM rises as fast as walking up the floor implies",
}
# "safety" holds transport counters: a lockstep answer that came after the 20 ms resend is
# answered twice, and the late copy counts as stale, however the simulation went.
WALL_CLOCK_FIELDS = ("wall_time_s", "realtime_factor", "controller_tick_p99_us",
                     "controller_tick_max_us", "deadline_misses", "safety")


def load_types(build_dir):
    sys.path.insert(0, os.path.join(build_dir, "lcm_types", "python"))
    from cosmos import controller_telemetry_t, robot_state_t, sim_ground_truth_t  # noqa: E402
    return robot_state_t, sim_ground_truth_t, controller_telemetry_t


def read_log(log_path, prefix, build_dir):
    st_t, gt_t, tel_t = load_types(build_dir)
    msgs = lcmlog.decode_channels(log_path, {prefix + "STATE": st_t, prefix + "GROUND_TRUTH": gt_t,
                                             prefix + "TELEMETRY": tel_t})
    return (_dedupe(msgs[prefix + "STATE"]), _dedupe(msgs[prefix + "GROUND_TRUTH"]),
            _dedupe(msgs[prefix + "TELEMETRY"]), msgs[None])


def _dedupe(msgs):
    """Keeps the first message of each seq (lockstep resends repeat a seq), in seq order."""
    seen = {}
    for m in msgs:
        seen.setdefault(m.seq, m)
    return [seen[k] for k in sorted(seen)]


def _steps(tel):
    """Stance switches in walk mode: list of (t_start, t_end) per complete step."""
    t = np.array([m.utime for m in tel]) * 1e-6
    stance = np.array([m.stance for m in tel])
    walk = np.array([m.mode for m in tel]) == MODE_WALK
    sw = [i for i in range(1, len(tel)) if walk[i] and walk[i - 1] and stance[i] != stance[i - 1]]
    return [(t[a], t[b]) for a, b in zip(sw, sw[1:])], t[sw] if sw else np.array([])


def _interval_mean(t, y, t0, t1):
    sel = (t >= t0) & (t < t1)
    return float(np.mean(y[sel])) if np.any(sel) else math.nan


def _flat_segments(profile, duration):
    """(t_start, t_end, v) of flat non-zero segments; the last point holds to the end."""
    segs = [(t0, t1, v0) for (t0, v0), (t1, v1) in zip(profile, profile[1:]) if v0 == v1 and v0 != 0]
    if profile[-1][1] != 0 and profile[-1][0] < duration:
        last = profile[-1]
        if segs and segs[-1][1] == last[0] and segs[-1][2] == last[1]:
            segs[-1] = (segs[-1][0], duration, last[1])
        else:
            segs.append((last[0], duration, last[1]))
    return segs


def _in_hull(px, py, pts):
    """Point in convex hull of pts (list of (x, y)), by the monotone-chain hull."""
    pts = sorted(set(pts))
    if len(pts) < 3:
        return False

    def cross(o, a, b):
        return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])
    lower, upper = [], []
    for p in pts:
        while len(lower) >= 2 and cross(lower[-2], lower[-1], p) <= 0:
            lower.pop()
        lower.append(p)
    for p in reversed(pts):
        while len(upper) >= 2 and cross(upper[-2], upper[-1], p) <= 0:
            upper.pop()
        upper.append(p)
    hull = lower[:-1] + upper[:-1]
    return all(cross(hull[i], hull[(i + 1) % len(hull)], (px, py)) >= -1e-12 for i in range(len(hull)))


def _sole_corners(fx, fy):
    return [(fx + sx * SOLE_HALF_LEN_M + SOLE_X_OFFSET_M, fy + sy * SOLE_HALF_WID_M)
            for sx in (-1, 1) for sy in (-1, 1)]


def arrays(states, gts, tel):
    """Time series as numpy arrays (ground truth and state matched by seq)."""
    a = {"t": np.array([g.sim_time for g in gts])}
    a["slope"] = gts[0].slope if gts else 0.0
    for k in ("com_pos", "com_vel", "base_pos", "base_linvel", "cop"):
        a[k] = np.array([getattr(g, k) for g in gts])
    a["foot_pos"] = np.array([g.foot_pos for g in gts])
    a["foot_contact"] = np.array([g.foot_contact for g in gts])
    a["foot_cop"] = np.array([g.foot_cop for g in gts])
    a["qd"] = np.array([g.qd for g in gts])
    a["energy"] = np.array([g.kinetic_energy + g.potential_energy for g in gts])
    tau_by_seq = {s.seq: s.tau for s in states}
    a["tau"] = np.array([tau_by_seq.get(g.seq, (0.0,) * 10) for g in gts])
    a["gseq"] = np.array([g.seq for g in gts])
    tan = math.tan(a["slope"])
    a["ground_com"] = a["com_pos"][:, 0] * tan if len(gts) else np.array([])
    a["ground_base"] = a["base_pos"][:, 0] * tan if len(gts) else np.array([])
    a["tel_t"] = np.array([m.utime for m in tel]) * 1e-6
    a["tel_mode"] = np.array([m.mode for m in tel])
    a["tel_stance"] = np.array([m.stance for m in tel])
    a["tel_vtarget"] = np.array([m.v_target for m in tel])
    a["tel_vest"] = np.array([m.v_est for m in tel])
    a["tel_vbase"] = np.array([m.v_baseline for m in tel])
    a["tel_seq"] = np.array([m.seq for m in tel])
    a["tel_compute_ns"] = np.array([m.compute_ns for m in tel])
    a["tel_faults"] = np.array([m.faults for m in tel])
    return a


def analyze(s, a, tel):
    """Returns the summary metrics (simulation fields only; the runner adds wall time)."""
    t = a["t"]
    out = {"definitions": DEFINITIONS}
    out["sim_time_s"] = float(t[-1]) if len(t) else 0.0
    out["samples"] = int(len(t))
    gs = a["gseq"]
    out["log_missing_samples"] = int(gs[-1] - gs[0] + 1 - len(gs)) if len(gs) else None
    torso_h = a["base_pos"][:, 2] - a["ground_base"]
    fall_i = np.nonzero(torso_h < FALL_TORSO_HEIGHT_M)[0]
    estop = bool(np.any(a["tel_mode"] == MODE_ESTOP))
    out["fell"] = bool(len(fall_i) > 0 or estop)
    out["fall_time_s"] = float(t[fall_i[0]]) if len(fall_i) else None
    out["estop"] = estop
    out["faults_seen"] = int(np.bitwise_or.reduce(a["tel_faults"])) if len(tel) else 0
    out["torso_height_range_m"] = [float(torso_h.min()), float(torso_h.max())]
    out["final_x_m"] = float(a["com_pos"][-1, 0])
    walk_t = a["tel_t"][a["tel_mode"] == MODE_WALK]
    walk_start = float(walk_t[0]) if len(walk_t) else None
    out["walk_start_s"] = walk_start
    # Nominal CoM height: mean over the initial stand.
    h = a["com_pos"][:, 2] - a["ground_com"]
    stand_sel = (t >= 0.2) & (t <= max(s["stand_s"], 0.25))
    nominal = float(np.mean(h[stand_sel])) if np.any(stand_sel) else float(h[0])
    out["com_z_nominal_m"] = nominal
    walking = (t >= walk_start) if walk_start is not None else np.zeros_like(t, bool)
    if out["fall_time_s"] is not None:
        walking &= t < out["fall_time_s"]
    rel = h[walking] - nominal
    out["com_z_range_m"] = [float(rel.min()), float(rel.max())] if len(rel) else None
    steps, sw_t = _steps(tel)
    if out["fall_time_s"] is not None:
        steps = [st for st in steps if st[1] <= out["fall_time_s"]]
    out["steps"] = len(steps)
    out["step_times_s"] = [round(b - a_, 4) for a_, b in steps]
    _speed_metrics(s, a, steps, out)
    _energy(s, a, steps, out)
    _cop(a, walking, out)
    _estimator(a, out["fall_time_s"], out)
    comp = a["tel_compute_ns"]
    out["controller_tick_p99_us"] = float(np.percentile(comp, 99) / 1e3) if len(comp) else None
    out["controller_tick_max_us"] = float(comp.max() / 1e3) if len(comp) else None
    out["deadline_misses"] = int(tel[-1].deadline_misses) if tel else None
    if s["slope_deg"] != 0:
        _slope_fit(s, a, out)
    out["regimes"] = _regimes(s, a, walking)
    out["step_table"] = step_table(s, a, steps)
    return out


def _stance_rel(a):
    """Per ground-truth sample: the stance sole (the foot the controller calls stance) in
    contact, and the CoP, CoG and torso x relative to that sole's centre."""
    t = a["t"]
    stance = np.interp(t, a["tel_t"], a["tel_stance"]).round().astype(int)
    idx = np.arange(len(t))
    fx = a["foot_pos"][idx, stance, 0]
    return {"in_contact": a["foot_contact"][idx, stance] > 0, "cop": a["cop"][:, 0] - fx,
            "cog": a["com_pos"][:, 0] - fx, "body": a["base_pos"][:, 0] - fx}


def _regimes(s, a, walking):
    """Per speed regime of the reference (walking samples only): where the CoP and CoG sit
    relative to the stance sole (the foot in contact the controller calls stance).
    slow: reference < 0.3 m/s (in place and the start of the ramp, as the paper's [0, 4] s);
    accelerating: reference rising; accelerating_to_0.3: rising and < 0.3 m/s (Fig. 9's
    "accelerating from 0 to 0.3 m/s"); fast: reference >= 0.9 m/s; in_place: reference 0 and
    not rising; walking: reference > 0. front_edge: CoP within 15 % of the half-length from
    the toe."""
    t = a["t"]
    if not len(a["tel_t"]):
        return {}
    prof = s["velocity_profile"]
    ref = np.array([scen.velocity_at(prof, x) for x in t])
    dref = np.array([scen.velocity_at(prof, x + 0.05) for x in t]) - ref
    rel = _stance_rel(a)
    cop_rel, cog_rel = rel["cop"], rel["cog"]
    body_minus_cog = a["base_pos"][:, 0] - a["com_pos"][:, 0]
    L = SOLE_HALF_LEN_M
    regimes = {"slow": ref < 0.3, "accelerating": dref > 1e-9,
               "accelerating_to_0.3": (dref > 1e-9) & (ref < 0.3), "fast": ref >= 0.9,
               "in_place": (ref == 0) & (dref == 0), "walking": ref > 0}
    out = {}
    for name, sel in regimes.items():
        sel = sel & walking & rel["in_contact"]
        n = int(np.count_nonzero(sel))
        if n == 0:
            out[name] = {"samples": 0}
            continue
        out[name] = {
            "samples": n,
            "cop_in_stance_foot_fraction": float(np.mean(np.abs(cop_rel[sel]) <= L)),
            "cop_front_edge_fraction": float(np.mean(cop_rel[sel] >= 0.85 * L)),
            "cop_mean_from_toe_m": float(np.mean(L - cop_rel[sel])),
            "cog_ahead_of_toe_fraction": float(np.mean(cog_rel[sel] > L)),
            "body_minus_cog_x_mean_m": float(np.mean(body_minus_cog[sel])),
            "body_minus_stance_sole_x_mean_m": float(np.mean(rel["body"][sel])),
        }
    return out


STEP_TABLE_COLUMNS = ("t_start_s", "t_end_s", "v_mean_mps", "ref_mid_mps", "ref_rate_mps2",
                      "on_plateau", "cog_z_range_m", "toe_cross_phase", "cop_from_toe_mean_m")


def step_table(s, a, steps):
    """One row per complete walking step (columns STEP_TABLE_COLUMNS, defined in
    DEFINITIONS["step_table"]): what the paper's per-step trends are read from."""
    t = a["t"]
    prof = s["velocity_profile"]
    segs = _flat_segments(prof, s["duration_s"])
    rel = _stance_rel(a) if len(a["tel_t"]) else None
    h = a["com_pos"][:, 2] - a["ground_com"]
    vx = a["com_vel"][:, 0]
    L = SOLE_HALF_LEN_M
    rows = []
    for t0, t1 in steps:
        sel = (t >= t0) & (t < t1)
        if not np.any(sel) or rel is None:
            continue
        tm = 0.5 * (t0 + t1)
        rate = (scen.velocity_at(prof, tm + 0.05) - scen.velocity_at(prof, tm - 0.05)) / 0.1
        con = sel & rel["in_contact"]
        ahead = np.nonzero(con & (rel["cog"] > L))[0]
        phase = float((t[ahead[0]] - t0) / (t1 - t0)) if len(ahead) else None
        cop = float(np.mean(L - rel["cop"][con])) if np.any(con) else None
        rows.append([round(float(t0), 4), round(float(t1), 4), float(np.mean(vx[sel])),
                     float(scen.velocity_at(prof, tm)), round(float(rate), 6),
                     _on_plateau(t0, t1, segs), float(np.ptp(h[sel])), phase, cop])
    return {"columns": list(STEP_TABLE_COLUMNS), "rows": rows}


def _on_plateau(t0, t1, segs):
    """The step lies wholly inside a flat non-zero segment and starts >= PLATEAU_SETTLE_S
    into it (the steps the plateau speed error is taken over)."""
    return any(t0 >= ts + PLATEAU_SETTLE_S and t1 <= te for ts, te, _v in segs)


def _speed_metrics(s, a, steps, out):
    t, vx = a["t"], a["com_vel"][:, 0]
    prof = s["velocity_profile"]
    rows = []
    for t0, t1 in steps:
        vm = _interval_mean(t, vx, t0, t1)
        rows.append((t0, t1, vm, scen.velocity_at(prof, 0.5 * (t0 + t1))))
    out["step_speeds"] = [[round(r[0], 4), round(r[2], 4), round(r[3], 4)] for r in rows]
    err = [r[2] - r[3] for r in rows if not math.isnan(r[2])]
    out["speed_tracking_rmse_mps"] = float(np.sqrt(np.mean(np.square(err)))) if err else None
    plateau = []
    for ts, te, v in _flat_segments(prof, s["duration_s"]):
        plateau += [abs(r[2] - v) for r in rows
                    if r[0] >= ts + PLATEAU_SETTLE_S and r[1] <= te and not math.isnan(r[2])]
    out["plateau_steps"] = len(plateau)
    out["plateau_speed_error_mps"] = float(np.mean(plateau)) if plateau else None
    out["max_step_speed_mps"] = float(max(r[2] for r in rows)) if rows else None


def _energy(s, a, steps, out):
    t = a["t"]
    dt = np.diff(t, prepend=t[0])
    power = np.sum(np.abs(a["tau"] * a["qd"]), axis=1)
    work = [float(np.sum((power * dt)[(t >= t0) & (t < t1)])) for t0, t1 in steps]
    out["step_work_j"] = [round(w, 3) for w in work]
    out["energy_per_step_j"] = float(np.mean(work)) if work else None
    # Period seen in the per-step work over steps wholly on flat non-zero reference
    # segments (the paper: four cycles at constant speed): compare lag-1 and lag-2
    # differences; period two if the lag-2 differences are under half the lag-1 ones.
    segs = _flat_segments(s["velocity_profile"], s["duration_s"])
    flat = [w for w, (t0, t1) in zip(work, steps) if any(ts <= t0 and t1 <= te for ts, te, _v in segs)]
    out["energy_period_steps_used"] = len(flat)
    if len(flat) >= 4:
        w = np.array(flat)
        d1, d2 = np.mean(np.abs(np.diff(w))), np.mean(np.abs(w[2:] - w[:-2]))
        out["energy_period_steps"] = 2 if d2 < 0.5 * d1 else 1
        out["energy_lag1_lag2_mean_abs_diff_j"] = [float(d1), float(d2)]
    else:
        out["energy_period_steps"] = None


def _cop(a, walking, out):
    n_in = n = 0
    fc, fp, cop = a["foot_contact"], a["foot_pos"], a["cop"]
    for i in np.nonzero(walking)[0]:
        pts = []
        for f in (0, 1):
            if fc[i, f]:
                pts += _sole_corners(fp[i, f, 0], fp[i, f, 1])
        if not pts:
            continue
        n += 1
        n_in += _in_hull(cop[i, 0], cop[i, 1], pts)
    out["cop_in_support_fraction"] = float(n_in / n) if n else None


def _estimator(a, fall_t, out):
    for key, field in (("estimator_velocity_rmse_mps", "tel_vest"),
                       ("baseline_velocity_rmse_mps", "tel_vbase")):
        out[key] = _velocity_rmse(a, a[field], fall_t)


def _velocity_rmse(a, v, fall_t):
    if not len(a["tel_seq"]):
        return None
    idx = {int(q): i for i, q in enumerate(a["gseq"])}
    end = math.inf if fall_t is None else fall_t
    e = [np.linalg.norm(np.array(v[k][:2]) - a["base_linvel"][idx[int(q)], :2])
         for k, q in enumerate(a["tel_seq"]) if int(q) in idx and a["tel_t"][k] < end]
    return float(np.sqrt(np.mean(np.square(e)))) if e else None


def _slope_fit(s, a, out):
    segs = _flat_segments(s["velocity_profile"], s["duration_s"])
    end = out["fall_time_s"] if out["fall_time_s"] is not None else s["duration_s"]
    t0 = segs[0][0] + SLOPE_SETTLE_S if segs else s["stand_s"] + SLOPE_SETTLE_S
    sel = (a["t"] >= t0) & (a["t"] <= end)
    if np.count_nonzero(sel) < 100:
        out["slope_fit_residual_m"] = None
        out["slope_fit_rate_mps"] = None
        return
    tt, z = a["t"][sel], a["com_pos"][sel, 2]
    k, c = np.polyfit(tt, z, 1)
    out["slope_fit_residual_m"] = float(np.sqrt(np.mean((z - (k * tt + c)) ** 2)))
    out["slope_fit_rate_mps"] = float(k)
    out["slope_fit_window_s"] = [float(tt[0]), float(tt[-1])]
    v = segs[0][2] if segs else 0.0
    out["slope_expected_rate_mps"] = float(v * math.tan(math.radians(s["slope_deg"])))
    e = out["slope_expected_rate_mps"]
    out["slope_rate_error_frac"] = float(abs(k - e) / abs(e)) if e != 0 else None


def check_pass(s, summ):
    """Returns a list of failed criteria, one line each."""
    fails = []
    p = s["pass"]
    if p.get("no_fall") and summ["fell"]:
        ft = summ["fall_time_s"]
        fails.append(f"no_fall: the robot fell (at {'-' if ft is None else f'{ft:.3f}'} s, estop {summ['estop']})")
    if "max_plateau_speed_error_mps" in p:
        e, lim = summ["plateau_speed_error_mps"], p["max_plateau_speed_error_mps"]
        if e is None:
            fails.append("max_plateau_speed_error_mps: no complete step on a flat speed plateau")
        elif e > lim:
            fails.append(f"max_plateau_speed_error_mps: {e:.3f} > {lim}")
    if "com_z_band_m" in p:
        lo, hi = p["com_z_band_m"]
        r = summ["com_z_range_m"]
        if r is None or r[0] < lo or r[1] > hi:
            rs = "none" if r is None else f"[{r[0]:+.3f}, {r[1]:+.3f}]"
            fails.append(f"com_z_band_m: range {rs} m not inside ({lo}, {hi})")
    if "max_slope_fit_residual_m" in p:
        r, lim = summ.get("slope_fit_residual_m"), p["max_slope_fit_residual_m"]
        if r is None or r > lim:
            fails.append(f"max_slope_fit_residual_m: {r} > {lim}")
    if "max_slope_rate_error_frac" in p:
        r, lim = summ.get("slope_rate_error_frac"), p["max_slope_rate_error_frac"]
        if r is None or r > lim:
            fails.append(f"max_slope_rate_error_frac: {r} > {lim} (fitted climb "
                         f"{summ.get('slope_fit_rate_mps')} m/s, expected "
                         f"{summ.get('slope_expected_rate_mps')} m/s)")
    return fails


if __name__ == "__main__":
    import sys as _sys

    import scenario as _scen
    _sys.exit(_scen.module_main(__file__, "the summary metrics of a run"))
