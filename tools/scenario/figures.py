"""PNG figures of one run (matplotlib, Agg): analogues of the paper's Fig. 8-12."""
import os

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import analyze  # noqa: E402
import scenario as scen  # noqa: E402


def _save(fig, out, name):
    tmp = os.path.join(out, f".{name}.tmp.png")
    fig.savefig(tmp, dpi=110)
    plt.close(fig)
    os.replace(tmp, os.path.join(out, name))
    return name


def _finish(ax, ylabel, title):
    ax.set_xlabel("sim time (s)")
    ax.set_ylabel(ylabel)
    ax.legend(fontsize=8)
    ax.set_title(title)


def _stance_x(a, sel):
    """Stance sole x per sample (stance leg from the telemetry)."""
    n = int(np.count_nonzero(sel))
    if not len(a["tel_t"]):
        return a["foot_pos"][sel, 0, 0]
    stance = np.interp(a["t"][sel], a["tel_t"], a["tel_stance"]).round().astype(int)
    return a["foot_pos"][sel, :, 0][np.arange(n), stance]


def fig8(s, a, summ, out):
    t = a["t"]
    ref = [scen.velocity_at(s["velocity_profile"], x) for x in t]
    fig, ax = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
    ax[0].plot(t, a["com_vel"][:, 0], lw=0.5, color="0.6", label="CoM vx (raw)")
    st = np.array(summ["step_speeds"]) if summ["step_speeds"] else np.zeros((0, 3))
    if len(st):
        ax[0].step(st[:, 0], st[:, 1], where="post", color="C0", label="step-averaged CoM vx")
    ax[0].plot(t, ref, "k--", label="reference")
    ax[0].set_ylabel("m/s")
    ax[0].legend(fontsize=8)
    h = a["com_pos"][:, 2] - a["ground_com"] - summ["com_z_nominal_m"]
    ax[1].plot(t, h, color="C1", label="CoM z - nominal")
    for y in (s["pass"].get("com_z_band_m") or []):
        ax[1].axhline(y, color="r", ls=":")
    ax[1].set_ylabel("m")
    ax[1].set_xlabel("sim time (s)")
    ax[1].legend(fontsize=8)
    fig.suptitle(f"{s['name']}: CoG velocity and height (cf. paper Fig. 8)")
    return _save(fig, out, "fig8_cog_velocity_height.png")


def fig9(s, a, summ, out):
    t = a["t"]
    sel = t <= min(10.0, t[-1])
    fig, ax = plt.subplots(figsize=(9, 4.5))
    ax.plot(t[sel], a["com_pos"][sel, 0], label="CoG x")
    cop = np.where(np.any(a["foot_contact"][sel], axis=1), a["cop"][sel, 0], np.nan)
    ax.plot(t[sel], cop, lw=0.6, label="CoP x")
    fx = _stance_x(a, sel)
    ax.plot(t[sel], fx + analyze.SOLE_HALF_LEN_M, "k", lw=0.6, label="stance toe")
    ax.plot(t[sel], fx - analyze.SOLE_HALF_LEN_M, "k--", lw=0.6, label="stance heel")
    _finish(ax, "x (m)", "CoG, CoP and stance-foot boundaries along x, first 10 s (cf. Fig. 9)")
    return _save(fig, out, "fig9_cog_cop_support.png")


def fig10(s, a, summ, out):
    t = a["t"]
    fig, ax = plt.subplots(figsize=(9, 4.5))
    ax.plot(t, a["base_pos"][:, 0], label="torso x")
    ax.plot(t, a["foot_pos"][:, 0, 0], label="left sole x")
    ax.plot(t, a["foot_pos"][:, 1, 0], label="right sole x")
    _finish(ax, "x (m)", "Foot and body x positions (cf. Fig. 10)")
    return _save(fig, out, "fig10_foot_body_x.png")


def fig11(s, a, summ, out):
    t = a["t"]
    fig, ax = plt.subplots(figsize=(8, 4.5))
    ax.plot(t, a["com_pos"][:, 2], label="CoM z (world)")
    if summ.get("slope_fit_rate_mps") is not None:
        w0, w1 = summ["slope_fit_window_s"]
        sel = (t >= w0) & (t <= w1)
        k, c = np.polyfit(t[sel], a["com_pos"][sel, 2], 1)
        ax.plot(t[sel], k * t[sel] + c, "k--",
                label=f"fit {k * 1000:.1f} mm/s, rms residual {summ['slope_fit_residual_m'] * 1000:.1f} mm")
    _finish(ax, "m", f"Slope {s['slope_deg']} deg: CoG height (cf. Fig. 11)")
    return _save(fig, out, "fig11_slope_cog_z.png")


def fig12(s, a, summ, out):
    t = a["t"]
    sel = t <= min(10.0, t[-1])
    fig, ax = plt.subplots(figsize=(9, 4.5))
    fx = _stance_x(a, sel)
    cop = np.where(np.any(a["foot_contact"][sel], axis=1), a["cop"][sel, 0] - fx, np.nan)
    ax.plot(t[sel], cop, lw=0.6, label="CoP x - stance sole centre")
    ax.axhline(analyze.SOLE_HALF_LEN_M, color="k", label="toe")
    ax.axhline(-analyze.SOLE_HALF_LEN_M, color="k", ls="--", label="heel")
    _finish(ax, "m", f"Slope {s['slope_deg']} deg: CoP within the stance foot (cf. Fig. 12)")
    return _save(fig, out, "fig12_slope_cop_in_foot.png")


def fig13_15(s, a, summ, out):
    """Four walking cycles from the start of the fastest flat reference segment (the paper:
    7.8-9.2 s at 1 m/s), cut at the telemetry's stance switches: CoG vx and z, left knee
    velocity and torque, total energy. Simulation only: the optimiser's curves are not here."""
    segs = analyze._flat_segments(s["velocity_profile"], s["duration_s"])
    st = summ["step_speeds"]
    if not segs or not st:
        return None
    ts, te, v = max(segs, key=lambda x: x[2])
    starts = [r[0] for r in st if r[0] >= ts]
    if len(starts) < 5:
        return None
    t0, t1 = starts[0], starts[4]
    t = a["t"]
    sel = (t >= t0) & (t < t1)
    fig, ax = plt.subplots(5, 1, figsize=(8, 10), sharex=True)
    series = [(a["com_vel"][sel, 0], "CoG vx (m/s)"), (a["com_pos"][sel, 2], "CoG z (m)"),
              (a["qd"][sel, 3], "l_knee qd (rad/s)"), (a["tau"][sel, 3], "l_knee tau (N m)"),
              (a["energy"][sel], "KE + PE (J)")]
    for axi, (y, lab) in zip(ax, series):
        axi.plot(t[sel], y)
        axi.set_ylabel(lab, fontsize=8)
        for x in starts[:5]:
            axi.axvline(x, color="0.7", lw=0.6)
    ax[-1].set_xlabel("sim time (s)")
    fig.suptitle(f"Four cycles at {v} m/s reference, {t0:.2f}-{t1:.2f} s (simulation side of Fig. 13-15)")
    return _save(fig, out, "fig13_15_four_cycles.png")


def make_all(s, a, summ, out):
    names = [fig8(s, a, summ, out), fig9(s, a, summ, out), fig10(s, a, summ, out)]
    f = fig13_15(s, a, summ, out)
    if f:
        names.append(f)
    if s["slope_deg"] != 0:
        names += [fig11(s, a, summ, out), fig12(s, a, summ, out)]
    return names
