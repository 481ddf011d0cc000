#!/usr/bin/python3
"""Optimisation against simulation (paper Sec. 5.3, Fig. 13-15).

Over four steps of walking at the scenario's top speed (on its slope), puts three gaits side by side:
- the simulation (the run's LCM log: ground truth, and STATE's measured torque);
- the optimiser's 4-step solution at the nearest library speed
  (offline_opt/results/library/<level|slope>_<v>.json: nodes with q, qd, u, CoG, energy);
- the gait the controller looks up (the compiled-in gaitlib/include/cosmos_gaitlib.h,
  printed by build/gaitlib/gaitlib_dump, mixed with the gaits and weights the controller's
  rtc_gait_select picks (build/rt_control/core/rtc_gait_pick), and mirrored for right stance as the controller does).
It also measures the period of the simulated gait in steps (the paper finds two).
"""
import glob
import math
import json
import os
import subprocess

import numpy as np

WINDOW_STEPS = 4       # the paper's four cycles
SETTLE_S = 1.0         # steps starting this soon after the top-speed plateau starts are skipped
NPH = 51               # phase samples per step for the shape comparisons
PERIOD_RATIO = 0.5     # period two if lag-2 differences < this x lag-1 differences
L_KNEE, R_KNEE = 3, 8  # docs/CONVENTIONS.md joint order
OPT_JOINT0 = 6         # optimiser q: x y z yaw pitch roll, then the 10 joints

DEFINITIONS = {
    "opt_vs_sim.window_s": f"{WINDOW_STEPS} complete steps of the simulation, from the first "
                           f"left-stance step starting >= {SETTLE_S} s into the fastest flat "
                           "non-zero segment of velocity_profile",
    "opt_vs_sim.rms_sim_minus_*": "RMS over the window of simulation minus the other gait, each "
                                  f"step resampled on {NPH} phase points (the optimiser's step 0, "
                                  "its free-start transient, is left out)",
    "opt_vs_sim.optimiser.mean_sim_minus_optimiser_cog_vx_per_step": "per window step 1..3: "
        "mean over the step's phase points of simulated minus optimised CoG x velocity",
    "opt_vs_sim.energy": "total mechanical energy KE + PE (sim: MuJoCo's, PE relative to z = 0; "
                         "optimiser: its node energy); *_step_change_j = E at the next step's "
                         "start - E at this step's start (includes the impact)",
    "sim_period_steps": "1 or 2: per-step waveform of the simulated total energy over every "
                        f"complete step of the top-speed plateau after {SETTLE_S} s; period two "
                        f"if the mean RMS difference between steps two apart is < {PERIOD_RATIO} x "
                        "that between consecutive steps. The same test on other signals is in "
                        "opt_vs_sim.period_tests",
}


class GaitError(Exception):
    pass


# --- the simulation side ---

def _walk_switches(a):
    """(time, new stance) of every stance switch in walk mode, from the telemetry."""
    t, st, walk = a["tel_t"], a["tel_stance"], a["tel_mode"] == 2
    i = np.nonzero(walk[1:] & walk[:-1] & (st[1:] != st[:-1]))[0] + 1
    return t[i], st[i]


def _top_segment(s):
    import analyze
    segs = analyze._flat_segments(s["velocity_profile"], s["duration_s"])
    return max(segs, key=lambda x: x[2]) if segs else None


def plateau_steps(s, a, fall_t):
    """(segment, [(t0, t1, stance)]) for the complete steps of the top-speed plateau."""
    seg = _top_segment(s)
    if seg is None:
        return None, []
    ts, te, _v = seg
    end = min(te, fall_t) if fall_t is not None else te
    sw_t, sw_s = _walk_switches(a)
    steps = [(float(sw_t[k]), float(sw_t[k + 1]), int(sw_s[k])) for k in range(len(sw_t) - 1)
             if sw_t[k] >= ts + SETTLE_S and sw_t[k + 1] <= end]
    return seg, steps


def _resample(t, y, t0, t1, n=NPH):
    return np.interp(np.linspace(t0, t1, n), t, y)


def sim_series(a, t0):
    """Simulation signals with time measured from t0."""
    return {"t": a["t"] - t0, "cog_vx": a["com_vel"][:, 0], "cog_z": a["com_pos"][:, 2] - a["ground_com"],
            "knee_qd": a["qd"][:, L_KNEE], "knee_tau": a["tau"][:, L_KNEE], "energy": a["energy"]}


# --- the optimiser side ---

def optimiser_file(top, slope_deg, v):
    """The library solution nearest in speed (level for 0 deg, the 5 deg set for 5 deg)."""
    kind = "level" if abs(slope_deg) < 1e-9 else ("slope" if abs(slope_deg - 5) < 0.5 else None)
    if kind is None:
        return None
    files = glob.glob(os.path.join(top, "offline_opt", "results", "library", f"{kind}_*.json"))
    speeds = {}
    for f in files:
        try:
            speeds[f] = float(os.path.basename(f)[len(kind) + 1:-5])
        except ValueError:
            continue
    return min(speeds, key=lambda f: abs(speeds[f] - v)) if speeds else None


def optimiser_series(path):
    """Node series of the optimiser's 4-step solution; step k has stance k % 2 (0 = left)."""
    with open(path) as f:
        d = json.load(f)
    nodes = d.get("nodes")
    if not nodes:
        raise GaitError(f"{path}: no nodes")
    g = lambda k: np.array([n[k] for n in nodes], dtype=float)  # noqa: E731
    q, qd, u = g("q"), g("qd"), g("u")
    out = {"t": g("t"), "step": np.array([n["step"] for n in nodes]), "cog_vx": g("vcom")[:, 0],
           "cog_z": g("com")[:, 2], "knee_qd": qd[:, OPT_JOINT0 + L_KNEE], "knee_tau": u[:, L_KNEE],
           "energy": g("energy"), "knee_q": q[:, OPT_JOINT0 + L_KNEE]}
    out["step_times_s"] = [st["step_time_s"] for st in d.get("steps", [])]
    out["name"] = d.get("name", os.path.basename(path))
    out["converged"] = bool(d.get("converged"))
    return out


def _optimiser_report(path, name):
    rep = os.path.join(os.path.dirname(path), "report.json")
    try:
        with open(rep) as f:
            for gt in json.load(f).get("gaits", []):
                if gt.get("name") == name:
                    return gt
    except (OSError, ValueError):
        pass
    return {}


# --- the controller's gait (compiled-in header) ---

def header_gaits(build):
    exe = os.path.join(build, "gaitlib", "gaitlib_dump")
    if not os.path.exists(exe):
        raise GaitError(f"{exe} missing: build it (cmake --build {build} --target gaitlib_dump)")
    r = subprocess.run([exe], capture_output=True, text=True, timeout=30)
    if r.returncode != 0:
        raise GaitError(f"gaitlib_dump exit {r.returncode}: {r.stderr.strip()}")
    return json.loads(r.stdout)


def header_pick(build, v, slope=0.0):
    """The gaits and weights the controller's rtc_gait_select mixes at (v, slope), from
    build/rt_control/core/rtc_gait_pick (the C selection itself, not a copy of it)."""
    exe = os.path.join(build, "rt_control", "core", "rtc_gait_pick")
    if not os.path.exists(exe):
        raise GaitError(f"{exe} missing: build it (cmake --build {build} --target rtc_gait_pick)")
    r = subprocess.run([exe, repr(float(v)), repr(float(slope))], capture_output=True, text=True,
                       timeout=30)
    if r.returncode != 0:
        raise GaitError(f"rtc_gait_pick exit {r.returncode}: {r.stderr.strip()}")
    return json.loads(r.stdout)


def header_lookup(lib, v, build, slope=0.0, pick=None):
    """The gait at speed v as the controller mixes it: rtc_gait_select's gaits and weights
    (header_pick, or `pick` when given) applied to the dumped library. Returns a dict of
    numpy arrays."""
    pick = pick or header_pick(build, v, slope)
    by_name = {g["name"]: g for g in lib["gaits"]}
    keys = ("com_x", "com_z", "q", "qd", "tau", "step_time")
    a = None
    for name, w in zip(pick["names"], pick["w"]):
        if name not in by_name:
            raise GaitError(f"rtc_gait_pick names gait '{name}', which gaitlib_dump does not list")
        g = {k: np.array(by_name[name][k], dtype=float) * w for k in keys}
        a = g if a is None else {k: a[k] + g[k] for k in keys}
    a["mixed"] = list(pick["names"])
    a["weight"] = pick["w"][1] if len(pick["w"]) > 1 else 0.0
    return a


def header_series(g, nsteps=WINDOW_STEPS):
    """nsteps steps of the looked-up gait, left stance first, mirrored for right stance as the
    controller does: during right stance the left knee is the gait's swing knee."""
    T, n = float(g["step_time"]), len(g["com_x"])
    s = np.linspace(0.0, 1.0, n)
    parts = {k: [] for k in ("t", "cog_vx", "cog_z", "knee_qd", "knee_tau", "step")}
    for k in range(nsteps):
        knee = L_KNEE if k % 2 == 0 else R_KNEE
        parts["t"].append(k * T + s * T)
        parts["cog_vx"].append(np.gradient(g["com_x"], s * T))
        parts["cog_z"].append(g["com_z"])
        parts["knee_qd"].append(g["qd"][:, knee])
        parts["knee_tau"].append(g["tau"][:, knee])
        parts["step"].append(np.full(n, k))
    out = {k: np.concatenate(v) for k, v in parts.items()}
    out["step_time_s"] = T
    return out


# --- comparisons ---

def _step_shapes(t, y, bounds):
    return [_resample(t, y, t0, t1) for t0, t1 in bounds]


def _rms(a, b):
    return float(np.sqrt(np.mean((np.asarray(a) - np.asarray(b)) ** 2)))


def period_test(shapes):
    """Lag-1 and lag-2 mean RMS differences of per-step waveforms, and the period they show."""
    if len(shapes) < 4:
        return {"steps": len(shapes), "period_steps": None}
    d1 = float(np.mean([_rms(shapes[k], shapes[k - 1]) for k in range(1, len(shapes))]))
    d2 = float(np.mean([_rms(shapes[k], shapes[k - 2]) for k in range(2, len(shapes))]))
    return {"steps": len(shapes), "lag1_rms": d1, "lag2_rms": d2,
            "period_steps": 2 if d2 < PERIOD_RATIO * d1 else 1}


def _opt_bounds(o):
    st = o["step"]
    return [(float(o["t"][st == k][0]), float(o["t"][st == k][-1])) for k in sorted(set(st.tolist()))]


def compare(s, a, summ, top, build):
    """Returns (summary block or None, series for the figures or None)."""
    seg, steps = plateau_steps(s, a, summ.get("fall_time_s"))
    if seg is None:
        return {"status": "no flat non-zero segment in velocity_profile"}, None
    v = seg[2]
    block = {"speed_mps": v, "segment_s": [seg[0], seg[1]], "plateau_steps": len(steps)}
    first = next((k for k, st in enumerate(steps) if st[2] == 0 and k + WINDOW_STEPS <= len(steps)
                  and all(steps[j][1] == steps[j + 1][0] for j in range(k, k + WINDOW_STEPS - 1))), None)
    if first is None:
        block["status"] = (f"fewer than {WINDOW_STEPS} consecutive complete steps on the "
                           f"{v} m/s plateau after {SETTLE_S} s (the run fell or the plateau is short)")
        return block, None
    win = steps[first:first + WINDOW_STEPS]
    t0 = win[0][0]
    sim = sim_series(a, t0)
    bounds = [(b0 - t0, b1 - t0) for b0, b1, _ in win]
    block.update({"status": "ok", "window_s": [win[0][0], win[-1][1]],
                  "sim_step_times_s": [round(b1 - b0, 4) for b0, b1, _ in win]})
    sig = ("cog_vx", "cog_z", "knee_qd", "knee_tau")
    sim_sh = {k: _step_shapes(sim["t"], sim[k], bounds) for k in sig + ("energy",)}
    e_start = [float(np.interp(b0, sim["t"], sim["energy"])) for b0, _ in bounds] + \
              [float(np.interp(bounds[-1][1], sim["t"], sim["energy"]))]
    block["sim_energy_step_start_j"] = [round(x, 3) for x in e_start[:-1]]
    block["sim_energy_step_change_j"] = [round(e_start[k + 1] - e_start[k], 3) for k in range(WINDOW_STEPS)]
    block["sim_energy_step_mean_j"] = [round(float(np.mean(x)), 3) for x in sim_sh["energy"]]
    block["sim_mean_cog_vx_mps"] = float(np.mean(np.concatenate(sim_sh["cog_vx"])))
    series = {"sim": sim, "sim_bounds": bounds, "speed": v, "window_s": block["window_s"]}
    _add_optimiser(s, top, v, sim_sh, block, series)
    _add_header(build, v, sim_sh, block, series, math.radians(float(s.get("slope_deg", 0.0))))
    # Period of the simulated gait over the whole plateau (more steps than the window).
    all_b = [(b0, b1) for b0, b1, _ in steps]
    tests = {k: period_test(_step_shapes(a["t"], y, all_b)) for k, y in (
        ("energy", a["energy"]), ("cog_vx", a["com_vel"][:, 0]),
        ("cog_z", a["com_pos"][:, 2] - a["ground_com"]))}
    tests["step_time"] = _scalar_period([b1 - b0 for b0, b1 in all_b])
    block["period_tests"] = tests
    return block, series


def _scalar_period(x):
    if len(x) < 4:
        return {"steps": len(x), "period_steps": None}
    x = np.asarray(x)
    d1, d2 = float(np.mean(np.abs(np.diff(x)))), float(np.mean(np.abs(x[2:] - x[:-2])))
    return {"steps": len(x), "lag1_mean_abs": d1, "lag2_mean_abs": d2,
            "period_steps": 2 if d2 < PERIOD_RATIO * d1 else 1}


def _add_optimiser(s, top, v, sim_sh, block, series):
    path = optimiser_file(top, s["slope_deg"], v)
    if path is None:
        block["optimiser"] = {"status": f"no optimiser library solution for slope {s['slope_deg']} deg"}
        return
    try:
        o = optimiser_series(path)
    except (OSError, ValueError, KeyError, GaitError) as e:
        block["optimiser"] = {"status": f"unreadable: {e}"}
        return
    ob = _opt_bounds(o)
    osh = {k: _step_shapes(o["t"], o[k], ob) for k in sim_sh}
    rep = _optimiser_report(path, o["name"])
    e0 = [float(o["energy"][o["step"] == k][0]) for k in range(len(ob))]
    ob_blk = {"status": "ok", "file": os.path.relpath(path, top), "name": o["name"],
              "converged": o["converged"], "step_times_s": [round(x, 4) for x in o["step_times_s"]],
              "energy_step_start_j": [round(x, 3) for x in e0],
              "energy_step_change_j": [round(e0[k + 1] - e0[k], 3) for k in range(len(e0) - 1)],
              "energy_step_mean_j": [round(float(np.mean(x)), 3) for x in osh["energy"]],
              "energy_change_per_step_j_report": rep.get("energy_change_per_step_j"),
              "motor_work_per_step_j_report": rep.get("motor_work_j"),
              "period_tests_steps_1_3": {"energy": period_test(osh["energy"][1:])}}
    n = min(len(ob), WINDOW_STEPS)
    ob_blk["rms_sim_minus_optimiser"] = {
        k: _rms(np.concatenate(sim_sh[k][1:n]), np.concatenate(osh[k][1:n])) for k in
        ("cog_vx", "cog_z", "knee_qd", "knee_tau")}
    ob_blk["mean_sim_minus_optimiser"] = {
        k: float(np.mean(np.concatenate(sim_sh[k][1:n])) - np.mean(np.concatenate(osh[k][1:n])))
        for k in ("cog_vx", "cog_z", "knee_qd", "knee_tau")}
    ob_blk["mean_sim_minus_optimiser_cog_vx_per_step"] = [
        float(np.mean(sim_sh["cog_vx"][k]) - np.mean(osh["cog_vx"][k])) for k in range(1, n)]
    block["optimiser"] = ob_blk
    series["opt"] = o
    series["opt_bounds"] = ob


def _add_header(build, v, sim_sh, block, series, slope=0.0):
    try:
        lib = header_gaits(build)
        g = header_lookup(lib, v, build, slope)
    except (OSError, ValueError, KeyError, GaitError, subprocess.TimeoutExpired) as e:
        block["controller_gait"] = {"status": f"unreadable: {e}"}
        return
    h = header_series(g)
    hb = [(k * h["step_time_s"], (k + 1) * h["step_time_s"]) for k in range(WINDOW_STEPS)]
    hsh = {k: _step_shapes(h["t"], h[k], hb) for k in ("cog_vx", "cog_z", "knee_qd", "knee_tau")}
    level = [x for x in lib["gaits"] if abs(x["slope"]) < 1e-9]
    boot = lambda x: "bootstrap" in x.get("status", "")  # noqa: E731
    block["controller_gait"] = {
        "status": "ok", "generator": lib.get("generator"), "mixed": g["mixed"],
        "level_speeds_optimised": [x["target_speed"] for x in level if not boot(x)],
        "level_speeds_bootstrap": [x["target_speed"] for x in level if boot(x)],
        "looked_up_gaits_status": [x.get("status") for x in lib["gaits"] if x["name"] in g["mixed"]],
        "weight": round(g["weight"], 4), "step_time_s": round(h["step_time_s"], 4),
        "rms_sim_minus_controller_gait": {k: _rms(np.concatenate(sim_sh[k]), np.concatenate(hsh[k]))
                                          for k in hsh}}
    series["hdr"] = h


def sim_period(block):
    """The summary's sim_period_steps: the energy-waveform test over the plateau."""
    if not block or "period_tests" not in block:
        return None
    return block["period_tests"]["energy"]["period_steps"]



if __name__ == "__main__":
    import sys as _sys

    import scenario as _scen
    _sys.exit(_scen.module_main(__file__, "Figs. 13-15: optimisation against simulation"))
