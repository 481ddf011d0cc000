#!/usr/bin/python3
"""PNG analogues of the paper's Figs. 3-6 from an offline_opt output directory.

usage: /usr/bin/python3 offline_opt/scripts/plot_gaits.py DIR [GAIT] [--ablations ABLDIR] [--library]
  DIR/report.json and DIR/<gait>.json are written by `offline_opt CONFIG --out DIR`.
  GAIT defaults to the first gait of the report. With --ablations, Fig. 6 overlays the
  ablation gaits of ABLDIR (a: criterion, b: no criterion, c: b + periodicity) on a
  time axis rescaled to [0, 1] per step, as in the paper.
Writes DIR/fig3_foot.png, fig4_cog.png, fig5_joints.png, fig6_energy.png; with --library
also DIR/library_feet.png: both soles' x (and the CoG x) over time for every gait of the
report, to see at a glance that the feet alternate (no staggered stance).
"""
import json
import os
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def load(d, name):
    with open(os.path.join(d, name + ".json")) as f:
        return json.load(f)


def col(nodes, key, i=None):
    return [n[key] if i is None else n[key][i] for n in nodes]


def step_lines(ax, nodes):
    seen = set()
    for n in nodes:
        if n["step"] not in seen:
            seen.add(n["step"])
            ax.axvline(n["t"], color="0.8", lw=0.8)


def fig3(nodes, out):
    t = col(nodes, "t")
    f, ax = plt.subplots(2, 2, figsize=(10, 6), sharex=True)
    for j, (lab, i) in enumerate((("x", 0), ("z", 2))):
        ax[0][j].plot(t, col(nodes, "lsole", i), "k.-")
        ax[0][j].set_ylabel("left sole %s (m)" % lab)
        ax[1][j].plot(t, col(nodes, "lsole_v", i), "b.-")
        ax[1][j].set_ylabel("left sole v%s (m/s)" % lab)
        ax[1][j].set_xlabel("t (s)")
        for a in (ax[0][j], ax[1][j]):
            step_lines(a, nodes)
    f.suptitle("Fig. 3 analogue: left foot position and velocity")
    f.tight_layout()
    f.savefig(os.path.join(out, "fig3_foot.png"), dpi=110)


def fig4(nodes, out):
    t = col(nodes, "t")
    f, ax = plt.subplots(2, 2, figsize=(10, 6), sharex=True)
    for j, (lab, i) in enumerate((("x", 0), ("z", 2))):
        ax[0][j].plot(t, col(nodes, "com", i), "k.-")
        ax[0][j].set_ylabel("CoG %s (m)" % lab)
        ax[1][j].plot(t, col(nodes, "vcom", i), "b.-")
        ax[1][j].set_ylabel("CoG v%s (m/s)" % lab)
        ax[1][j].set_xlabel("t (s)")
        for a in (ax[0][j], ax[1][j]):
            step_lines(a, nodes)
    f.suptitle("Fig. 4 analogue: centre of gravity position and velocity")
    f.tight_layout()
    f.savefig(os.path.join(out, "fig4_cog.png"), dpi=110)


def fig5(nodes, out):
    t = col(nodes, "t")
    names = (("hip pitch", 8, 2), ("knee", 9, 3), ("ankle", 10, 4))
    f, ax = plt.subplots(2, 3, figsize=(12, 6), sharex=True)
    for j, (lab, qi, ui) in enumerate(names):
        ax[0][j].plot(t, col(nodes, "qd", qi), "k.-")
        ax[0][j].set_title("left " + lab)
        ax[0][j].set_ylabel("velocity (rad/s)")
        ax[1][j].plot(t, col(nodes, "u", ui), "r.-")
        ax[1][j].set_ylabel("torque (N m)")
        ax[1][j].set_xlabel("t (s)")
        for a in (ax[0][j], ax[1][j]):
            step_lines(a, nodes)
    f.suptitle("Fig. 5 analogue: left-leg joint velocities and torques")
    f.tight_layout()
    f.savefig(os.path.join(out, "fig5_joints.png"), dpi=110)


def rescaled(nodes):
    """Time rescaled to [0, 1] per step, steps side by side (paper Fig. 6)."""
    by = {}
    for n in nodes:
        by.setdefault(n["step"], []).append(n)
    x, e = [], []
    for s in sorted(by):
        ns = by[s]
        t0, t1 = ns[0]["t"], ns[-1]["t"]
        for n in ns:
            x.append(s + (n["t"] - t0) / (t1 - t0))
            e.append(n["energy"])
    return x, e


def fig6(d, gait, abl, out):
    f, ax = plt.subplots(figsize=(9, 4.5))
    runs = [(d, gait, "k-", gait)]
    if abl:
        rep = json.load(open(os.path.join(abl, "report.json")))
        styles = ["k-", "b:", "c:"]
        runs = [(abl, g["name"], styles[i % 3], g["name"]) for i, g in enumerate(rep["gaits"])]
    for dd, name, st, lab in runs:
        x, e = rescaled(load(dd, name)["nodes"])
        ax.plot(x, e, st, marker=".", label=lab)
    ax.set_xlabel("step + normalised time in step")
    ax.set_ylabel("energy KE + PE (J)")
    ax.legend()
    ax.set_title("Fig. 6 analogue: energy with and without the stability criterion")
    f.tight_layout()
    f.savefig(os.path.join(out, "fig6_energy.png"), dpi=110)


def library_feet(d, rep, out):
    gaits = [g["name"] for g in rep["gaits"]]
    cols = 4
    rows = (len(gaits) + cols - 1) // cols
    f, axs = plt.subplots(rows, cols, figsize=(3.2 * cols, 2.2 * rows), squeeze=False)
    for ax, name in zip(axs.flat, gaits):
        nodes = load(d, name)["nodes"]
        t = col(nodes, "t")
        ax.plot(t, col(nodes, "lsole", 0), "b", label="left sole")
        ax.plot(t, col(nodes, "rsole", 0), "r", label="right sole")
        ax.plot(t, col(nodes, "com", 0), "k--", lw=0.8, label="CoG")
        step_lines(ax, nodes)
        ax.set_title(name, fontsize=9)
        ax.tick_params(labelsize=7)
    for ax in list(axs.flat)[len(gaits):]:
        ax.axis("off")
    axs[0][0].legend(fontsize=6)
    f.supxlabel("t (s)")
    f.supylabel("x (m)")
    f.tight_layout()
    f.savefig(os.path.join(out, "library_feet.png"), dpi=100)
    plt.close(f)


def main(argv):
    if len(argv) >= 2 and argv[1] in ("-h", "--help"):
        print(__doc__)
        return 0
    if len(argv) < 2:
        print(__doc__, file=sys.stderr)
        return 2
    d = argv[1]
    abl = None
    lib = False
    rest = []
    i = 2
    while i < len(argv):
        if argv[i] == "--ablations" and i + 1 < len(argv):
            abl = argv[i + 1]
            i += 2
        elif argv[i] == "--library":
            lib = True
            i += 1
        else:
            rest.append(argv[i])
            i += 1
    try:
        rep = json.load(open(os.path.join(d, "report.json")))
        gait = rest[0] if rest else rep["gaits"][0]["name"]
        nodes = load(d, gait)["nodes"]
    except (OSError, ValueError, KeyError, IndexError) as e:
        print("plot_gaits: cannot read %s: %s" % (d, e), file=sys.stderr)
        return 2
    fig3(nodes, d)
    fig4(nodes, d)
    fig5(nodes, d)
    fig6(d, gait, abl, d)
    if lib:
        library_feet(d, rep, d)
        print("plot_gaits: wrote library_feet.png in " + d)
    print("plot_gaits: wrote fig3_foot.png fig4_cog.png fig5_joints.png fig6_energy.png in " + d)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
