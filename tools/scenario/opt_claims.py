#!/usr/bin/python3
"""The paper's Sec. 5.1 claims about the optimised gait (Figs. 3-5), measured on a stored
optimiser solution (offline_opt/results/library/<gait>.json: nodes with t, step, com, vcom,
lsole, rsole, lsole_v, rsole_v, u), and the trend statistics results_md.py uses.

Conventions of the solution files (offline_opt/README.md "Formulation"): step 0 has the
left leg in stance and the legs alternate; u is the 10 joint torques, left leg first, each
leg hip roll, hip yaw, hip pitch, knee, ankle. Step 0 starts from a free initial state (no
impact before it), so the claims about a swing that follows an impact use steps >= 1.
"""
import math

import numpy as np

L_ANKLE_U, R_ANKLE_U = 4, 9
# Speeds of the soles count as zero below this fraction of the step's peak swing-sole speed
# along the ground: at 1 m/s that is ~0.15 m/s of a ~3 m/s swing, the scale Fig. 3 is drawn at.
ZERO_SPEED_FRAC = 0.05
STANCE_DRIFT_M = 0.001        # "fixed": the stance sole moves less than this over its step
ANKLE_SWING_RATIO_MAX = 0.2   # "barely actuated": swing-ankle RMS torque < 20 % of stance's


def _by_step(nodes):
    by = {}
    for n in nodes:
        by.setdefault(n["step"], []).append(n)
    return [by[s] for s in sorted(by)]


def cog_speed(nodes):
    """Mean CoG x speed over the whole solution: CoG x displacement / elapsed time."""
    return (nodes[-1]["com"][0] - nodes[0]["com"][0]) / (nodes[-1]["t"] - nodes[0]["t"])


def gait_claims(nodes, slope_deg=0.0):
    """Figs. 3-5's qualitative claims as numbers, per step and worst case. Speeds along the
    ground are v_t = vx cos(a) + vz sin(a) and v_n = -vx sin(a) + vz cos(a) (a = slope)."""
    a = math.radians(slope_deg)
    ca, sa = math.cos(a), math.sin(a)
    out = {"cog_speed_mps": cog_speed(nodes), "steps": []}
    sw_u, st_u, sw_mid_u = [], [], []
    for s, ns in enumerate(_by_step(nodes)):
        left = s % 2 == 0
        st, sw = ("lsole", "rsole") if left else ("rsole", "lsole")
        p_st = np.array([n[st] for n in ns])
        v_st = np.array([n[st + "_v"] for n in ns])
        v_sw = np.array([n[sw + "_v"] for n in ns])
        vt = v_sw[:, 0] * ca + v_sw[:, 2] * sa
        vn = -v_sw[:, 0] * sa + v_sw[:, 2] * ca
        peak = max(float(np.max(np.abs(vt))), 1e-9)   # a swing sole that never moves: ratios huge
        u = np.array([n["u"] for n in ns])
        u_sw, u_st = (u[:, R_ANKLE_U], u[:, L_ANKLE_U]) if left else (u[:, L_ANKLE_U], u[:, R_ANKLE_U])
        out["steps"].append({
            "stance_drift_m": float(np.max(np.linalg.norm(p_st - p_st[0], axis=1))),
            "stance_speed_max_mps": float(np.max(np.linalg.norm(v_st, axis=1))),
            "swing_peak_mps": peak,
            "swing_start_mps": float(abs(vt[0])), "swing_end_mps": float(abs(vt[-1])),
            "swing_landing_vn_mps": float(vn[-1]),
            "swing_ankle_rms_nm": float(np.sqrt(np.mean(u_sw ** 2))),
            "stance_ankle_rms_nm": float(np.sqrt(np.mean(u_st ** 2)))})
        if s >= 1:
            sw_u += list(u_sw)
            st_u += list(u_st)
            sw_mid_u += list(u_sw[2:-2])
    steps = out["steps"]
    out["stance_drift_max_m"] = max(x["stance_drift_m"] for x in steps)
    out["stance_speed_ratio_max"] = max(x["stance_speed_max_mps"] / x["swing_peak_mps"] for x in steps)
    later = steps[1:]
    out["swing_end_ratio_max"] = max(max(x["swing_start_mps"], x["swing_end_mps"]) / x["swing_peak_mps"]
                                     for x in later) if later else None
    out["step0_swing_start_mps"] = steps[0]["swing_start_mps"]
    out["landing_vn_max_mps"] = max(x["swing_landing_vn_mps"] for x in steps)
    rms = lambda v: float(np.sqrt(np.mean(np.square(v)))) if v else None  # noqa: E731
    out["swing_ankle_rms_nm"], out["stance_ankle_rms_nm"] = rms(sw_u), rms(st_u)
    out["swing_ankle_mid_rms_nm"] = rms(sw_mid_u)
    out["ankle_swing_ratio"] = (out["swing_ankle_rms_nm"] / out["stance_ankle_rms_nm"]
                                if sw_u and out["stance_ankle_rms_nm"] else None)
    return out


def claims_hold(c):
    """(stance foot fixed, swing speed zero at both ends and landing not upward, ankle barely
    actuated in swing) for gait_claims' output."""
    fixed = c["stance_drift_max_m"] <= STANCE_DRIFT_M and c["stance_speed_ratio_max"] <= ZERO_SPEED_FRAC
    ends = (c["swing_end_ratio_max"] is not None and c["swing_end_ratio_max"] <= ZERO_SPEED_FRAC
            and c["landing_vn_max_mps"] <= 1e-6)
    ankle = c["ankle_swing_ratio"] is not None and c["ankle_swing_ratio"] <= ANKLE_SWING_RATIO_MAX
    return fixed, ends, ankle


# --- trend statistics (per-step samples) ---

def fit_slope(x, y):
    """Least-squares slope of y on x, its standard error and Pearson's r (None if < 3 points
    or no spread in x)."""
    x, y = np.asarray(x, float), np.asarray(y, float)
    if len(x) < 3 or np.ptp(x) == 0:
        return None
    k, c = np.polyfit(x, y, 1)
    res = y - (k * x + c)
    se = math.sqrt(float(np.sum(res ** 2)) / (len(x) - 2) / float(np.sum((x - x.mean()) ** 2)))
    r = float(np.corrcoef(x, y)[0, 1]) if np.ptp(y) > 0 else 0.0
    return {"slope": float(k), "se": se, "r": r, "n": len(x)}


def mean_diff(a, b):
    """mean(a) - mean(b) and its standard error (Welch), None if either has < 2 values."""
    a, b = np.asarray(a, float), np.asarray(b, float)
    if len(a) < 2 or len(b) < 2:
        return None
    se = math.sqrt(a.var(ddof=1) / len(a) + b.var(ddof=1) / len(b))
    return {"diff": float(a.mean() - b.mean()), "se": se, "mean_a": float(a.mean()),
            "mean_b": float(b.mean()), "n_a": len(a), "n_b": len(b)}


if __name__ == "__main__":
    import sys as _sys

    import scenario as _scen
    _sys.exit(_scen.module_main(__file__, "Sec. 5.1 claims on an optimiser solution", "results_md.py"))
