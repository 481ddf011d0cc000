#!/usr/bin/python3
"""Timing of a run from its LCM log: who is late, by how much.

The log's event timestamps are the kernel's receive times (LCM's udpm receiver reads them
with SO_TIMESTAMP; checked here: a logger stopped with SIGSTOP still logs datagrams sent
100 ms apart as 100 ms apart). On loopback a datagram is received as it is sent, so the
timestamps say when sim_bridge published each STATE and when rt_control published each CMD
and TELEMETRY, whatever the logger's own scheduling.

usage (standalone): rt_timing.py RUN_DIR [--build DIR] [--stale-ms MS]
"""
import argparse
import json
import os
import sys

import numpy as np

import lcmlog

DEFINITIONS = {
    "timing.state_interval_ms": "time between consecutive new STATE messages (kernel receive "
                                "time at the logger): the simulator's period as it really ran",
    "timing.tick_interval_ms": "time between consecutive TELEMETRY messages (one per controller "
                               "tick): the controller's period as it really ran",
    "timing.state_age_at_tick_ms": "per controller tick: its TELEMETRY time minus the time the "
                                   "STATE it used (same seq) was published; the sensor age the "
                                   "controller really acted on",
    "timing.cmd_latency_ms": "CMD time minus the time of the STATE it answers (same seq)",
    "timing.sim_lag_ms": "how far simulated time fell behind wall time: (STATE time - first STATE "
                         "time) - (sim_time - first sim_time), at the end and at most",
    "timing.witness": "stall_witness.py, one SCHED_FIFO thread per CPU above ours: its stalls "
                      "> 2 ms, and how many of our gaps > 5 ms fell in a witness stall of at least "
                      "half their length (then the vCPU itself did not run)",
    "timing.first_fault": "the first controller tick with a latched fault, with the gaps just "
                          "before it; culprit 'simulator' if no new STATE came for longer than "
                          "the stale limit before it, 'controller' if the controller did not "
                          "tick for that long, else 'other'",
}


def _pct(x):
    x = np.asarray(x, dtype=float)
    if not len(x):
        return None
    return {"p50": float(np.percentile(x, 50)), "p99": float(np.percentile(x, 99)),
            "max": float(x.max()), "n": int(len(x))}


def _counts(x, limits):
    x = np.asarray(x, dtype=float)
    return {f"over_{lim:g}ms": int(np.count_nonzero(x > lim)) for lim in limits}


def read(log, prefix, build):
    """Per channel: arrays of (log time us, seq, ...) of the first message of each seq."""
    sys.path.insert(0, os.path.join(build, "lcm_types", "python"))
    from cosmos import controller_telemetry_t, joint_cmd_t, robot_state_t
    types = {prefix + "STATE": robot_state_t, prefix + "CMD": joint_cmd_t,
             prefix + "TELEMETRY": controller_telemetry_t}
    rows = {k: [] for k in ("STATE", "CMD", "TELEMETRY")}
    for ts, ch, data in lcmlog.events(log):
        t = types.get(ch)
        if t is None:
            continue
        try:
            m = t.decode(data)
        except ValueError:
            continue
        name = ch[len(prefix):]
        if name == "STATE":
            rows[name].append((ts, m.seq, m.sim_time))
        elif name == "CMD":
            rows[name].append((ts, m.seq, 0.0))
        else:
            rows[name].append((ts, m.seq, m.faults, m.wake_latency_ns, m.deadline_misses, m.utime))
    return rows


def _first_per_seq(rows):
    seen = {}
    for r in rows:
        seen.setdefault(r[1], r)
    return [seen[k] for k in sorted(seen)]


def read_witnesses(run_dir):
    """{cpu: [(start_ms, duration_ms)]} from the run's stalls_cpuN.txt (stall_witness.py)."""
    out = {}
    for f in sorted(os.listdir(run_dir)):
        if f.startswith("stalls_cpu") and f.endswith(".txt"):
            with open(os.path.join(run_dir, f)) as fh:
                out[int(f[len("stalls_cpu"):-4])] = [(int(a) * 1e-3, int(b) * 1e-3) for a, b in
                                                     (ln.split() for ln in fh if ln.strip())]
    return out


def _gaps(t, over_ms):
    """(start, length) in ms of the gaps longer than over_ms in the time stamps t (ms)."""
    g = np.diff(t)
    return [(float(t[i]), float(g[i])) for i in np.nonzero(g > over_ms)[0]]


def explain(gaps, witnesses, period_ms=1.0):
    """Counts the gaps during which a witness (a higher-priority thread doing nothing) was
    itself stalled for at least half of the gap: the vCPU did not run then."""
    ws = [w for v in witnesses.values() for w in v]
    n = 0
    for g0, gl in gaps:
        lost = gl - period_ms
        n += any(w0 < g0 + gl and g0 < w0 + wl and wl >= 0.5 * lost for w0, wl in ws)
    return {"gaps": len(gaps), "during_a_witness_stall": n,
            "largest_ms": max((gl for _g, gl in gaps), default=None)}


def analyse(rows, stale_ms, witnesses=None):
    out = {"definitions": DEFINITIONS, "stale_limit_ms": stale_ms}
    st = _first_per_seq(rows["STATE"])
    if len(st) < 2:
        return dict(out, status="fewer than two STATE messages in the log")
    st_t = np.array([r[0] for r in st], dtype=float) * 1e-3  # ms
    st_seq = np.array([r[1] for r in st])
    st_sim = np.array([r[2] for r in st]) * 1e3
    gaps = np.diff(st_t)
    out["state_interval_ms"] = dict(_pct(gaps), **_counts(gaps, (2, 5, stale_ms)))
    out["state_resends"] = len(rows["STATE"]) - len(st)
    lag = (st_t - st_t[0]) - (st_sim - st_sim[0])
    out["sim_lag_ms"] = {"end": float(lag[-1]), "max": float(lag.max())}
    pub = dict(zip(st_seq.tolist(), st_t.tolist()))
    cmd = _first_per_seq(rows["CMD"])
    lat = [r[0] * 1e-3 - pub[r[1]] for r in cmd if r[1] in pub]
    out["cmd_latency_ms"] = _pct(lat)
    out["states_answered_fraction"] = len(lat) / len(st)
    tel = [r for r in rows["TELEMETRY"] if r[0] * 1e-3 <= st_t[-1] + 1.0]  # up to the sim's end
    if len(tel) < 2:
        return dict(out, status="ok (no telemetry)")
    tel_t = np.array([r[0] for r in tel], dtype=float) * 1e-3
    tgap = np.diff(tel_t)
    out["tick_interval_ms"] = dict(_pct(tgap), **_counts(tgap, (2, 5, stale_ms)))
    age = np.array([tel_t[i] - pub.get(r[1], np.nan) for i, r in enumerate(tel)])
    ok = np.isfinite(age)
    out["state_age_at_tick_ms"] = dict(_pct(age[ok]), **_counts(age[ok], (2, 5, stale_ms)))
    out["wake_latency_us"] = _pct([r[3] * 1e-3 for r in tel])
    out["deadline_misses"] = int(tel[-1][4])
    out["first_fault"] = _first_fault(tel, tel_t, st_t, st_sim, stale_ms)
    if witnesses is not None:
        out["witness"] = _witness_block(witnesses, st_t, tel_t)
    out["status"] = "ok"
    return out


def _witness_block(witnesses, st_t, tel_t):
    """Our gaps > 5 ms (simulator: STATE; controller: TELEMETRY) against the witnesses'."""
    t0, t1 = st_t[0], st_t[-1]
    per_cpu = {}
    for cpu, v in witnesses.items():
        d = [wl for w0, wl in v if t0 <= w0 <= t1]
        per_cpu[str(cpu)] = {"stalls_over_5ms": int(sum(x > 5 for x in d)),
                             "largest_ms": max(d, default=None)}
    tel_t = tel_t[tel_t <= t1]
    return {"per_cpu": per_cpu, "simulator_gaps_over_5ms": explain(_gaps(st_t, 5), witnesses),
            "controller_gaps_over_5ms": explain(_gaps(tel_t, 5), witnesses)}


def _first_fault(tel, tel_t, st_t, st_sim, stale_ms):
    i = next((k for k, r in enumerate(tel) if r[2]), None)
    if i is None:
        return None
    t = tel_t[i]
    before = st_t[st_t <= t]
    state_gap = float(t - before[-1]) if len(before) else None
    prev_states = before[-50:]
    max_state_gap = float(np.max(np.diff(np.append(prev_states, t)))) if len(prev_states) else None
    tick_gap = float(t - tel_t[i - 1]) if i > 0 else None
    culprit = "other"
    if max_state_gap is not None and max_state_gap > stale_ms:
        culprit = "simulator"
    elif tick_gap is not None and tick_gap > stale_ms:
        culprit = "controller"
    sim_t = float(st_sim[len(before) - 1] * 1e-3) if len(before) else None
    return {"bits": int(tel[i][2]), "sim_time_s": sim_t, "wall_ms_from_start": float(t - st_t[0]),
            "ms_since_last_state": state_gap, "largest_state_gap_before_ms": max_state_gap,
            "tick_gap_before_ms": tick_gap, "culprit": culprit}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("run_dir")
    ap.add_argument("--build", default=os.path.join(os.getcwd(), "build"))
    ap.add_argument("--stale-ms", type=float, default=5.0)
    a = ap.parse_args()
    log = os.path.join(a.run_dir, "run.lcmlog")
    prefix = None
    for _ts, ch, _d in lcmlog.events(log):
        if ch.endswith("STATE"):
            prefix = ch[:-len("STATE")]
            break
    if prefix is None:
        raise SystemExit(f"rt_timing: {log} holds no STATE")
    res = analyse(read(log, prefix, a.build), a.stale_ms, read_witnesses(a.run_dir))
    res.pop("definitions")
    print(json.dumps(res, indent=1))


if __name__ == "__main__":
    main()
