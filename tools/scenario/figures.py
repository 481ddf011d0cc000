#!/usr/bin/python3
"""PNG figures of one run (matplotlib, Agg): analogues of the paper's Fig. 8-12."""
import os

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import analyze  # noqa: E402
import atomic_file  # noqa: E402
import scenario as scen  # noqa: E402


def _save(fig, out, name):
    tmp = os.path.join(out, f".{name}.tmp.png")
    fig.savefig(tmp, dpi=110)
    plt.close(fig)
    atomic_file.commit(tmp, os.path.join(out, name))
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


def _ovs_panel(ax, ser, key, ylabel):
    """One signal of Fig. 13-15: simulation, optimiser and the controller's gait over the window."""
    sim, (w0, w1) = ser["sim"], ser["window_s"]
    sel = (sim["t"] >= -1e-9) & (sim["t"] <= w1 - w0 + 1e-9)
    ax.plot(sim["t"][sel], sim[key][sel], color="C0", lw=1.0, label="simulation")
    if "opt" in ser:
        o = ser["opt"]
        for k in sorted(set(o["step"].tolist())):
            m = o["step"] == k
            ax.plot(o["t"][m], o[key][m], "o-", color="C1", ms=2.5, lw=0.9,
                    label="optimiser" if k == 0 else None)
    if "hdr" in ser and key in ser["hdr"]:
        h = ser["hdr"]
        for k in sorted(set(h["step"].tolist())):
            m = h["step"] == k
            ax.plot(h["t"][m], h[key][m], "--", color="C2", lw=0.9,
                    label="controller's gait (header)" if k == 0 else None)
    for b0, _b1 in ser["sim_bounds"]:
        ax.axvline(b0, color="0.75", lw=0.6)
    ax.set_ylabel(ylabel, fontsize=8)


def _ovs_title(s, ser, what):
    return (f"{s['name']}: {what} over four steps at {ser['speed']} m/s "
            f"(sim {ser['window_s'][0]:.2f}-{ser['window_s'][1]:.2f} s; cf. paper)")


def _ovs_two(s, ser, out, panels, what, fig_no, name):
    """Two stacked signals of Fig. 13 or 14: panels = [(key, ylabel), (key, ylabel)]."""
    fig, ax = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
    for axi, (key, ylabel) in zip(ax, panels):
        _ovs_panel(axi, ser, key, ylabel)
    ax[0].legend(fontsize=7)
    ax[1].set_xlabel("time from the window start (s); grey: simulated step starts")
    fig.suptitle(_ovs_title(s, ser, what) + f" Fig. {fig_no}", fontsize=9)
    return _save(fig, out, name)


def fig13(s, ser, out):
    return _ovs_two(s, ser, out, [("cog_vx", "CoG x velocity (m/s)"), ("cog_z", "CoG z (m)")],
                    "CoG x velocity and height", 13, "fig13_opt_vs_sim_cog.png")


def fig14(s, ser, out):
    return _ovs_two(s, ser, out, [("knee_qd", "left knee velocity (rad/s)"),
                                  ("knee_tau", "left knee torque (N m)")],
                    "left knee velocity and torque", 14, "fig14_opt_vs_sim_knee.png")


def fig15(s, ser, blk, out):
    """Total energy (each gait minus its own mean over the window: PE references differ) and
    the energy change per step."""
    fig, ax = plt.subplots(2, 1, figsize=(8, 6))
    sim, (w0, w1) = ser["sim"], ser["window_s"]
    sel = (sim["t"] >= -1e-9) & (sim["t"] <= w1 - w0 + 1e-9)
    ax[0].plot(sim["t"][sel], sim["energy"][sel] - np.mean(sim["energy"][sel]), color="C0",
               lw=1.0, label="simulation")
    if "opt" in ser:
        o = ser["opt"]
        ax[0].plot(o["t"], o["energy"] - np.mean(o["energy"]), "o-", color="C1", ms=2.5, lw=0.9,
                   label="optimiser")
    for b0, _b1 in ser["sim_bounds"]:
        ax[0].axvline(b0, color="0.75", lw=0.6)
    ax[0].set_ylabel("KE + PE - mean (J)", fontsize=8)
    ax[0].set_xlabel("time from the window start (s)", fontsize=8)
    ax[0].legend(fontsize=7)
    k = np.arange(len(blk["sim_energy_step_change_j"]))
    ax[1].bar(k - 0.2, blk["sim_energy_step_change_j"], 0.4, color="C0", label="simulation")
    oc = (blk.get("optimiser") or {}).get("energy_step_change_j")
    if oc:
        ax[1].bar(np.arange(len(oc)) + 0.2, oc, 0.4, color="C1", label="optimiser (step 0: free start)")
    ax[1].axhline(0, color="k", lw=0.6)
    ax[1].set_xticks(k)
    ax[1].set_xlabel("step in the window", fontsize=8)
    ax[1].set_ylabel("energy change per step (J)", fontsize=8)
    ax[1].legend(fontsize=7)
    per = blk["period_tests"]["energy"].get("period_steps")
    fig.suptitle(_ovs_title(s, ser, "total energy") + f" Fig. 15; simulated period {per} step(s)",
                 fontsize=9)
    return _save(fig, out, "fig15_opt_vs_sim_energy.png")


def make_all(s, a, summ, out):
    names = [fig8(s, a, summ, out), fig9(s, a, summ, out), fig10(s, a, summ, out)]
    ser = summ.pop("_opt_vs_sim_series", None)
    if ser is not None:
        names += [fig13(s, ser, out), fig14(s, ser, out), fig15(s, ser, summ["opt_vs_sim"], out)]
    if s["slope_deg"] != 0:
        names += [fig11(s, a, summ, out), fig12(s, a, summ, out)]
    return names


if __name__ == "__main__":
    import sys as _sys

    import scenario as _scen
    _sys.exit(_scen.module_main(__file__, "the run's PNG figures"))
