#!/usr/bin/python3
"""ctest checks of the scenario runner (real processes over udpm LCM, lockstep).

usage: run_checks.py CHECK RUNNER BUILD SCENARIO OUTDIR PORT
  pass         the runner exits 0 (all the scenario's pass criteria hold)
  pass_ovs     pass, and it writes the optimisation-against-simulation block and Fig. 13-15,
               and the simulated energy has period one (period_ok)
  xfail        EXPECTED FAILURE: the runner must exit 1 (criteria fail, run itself fine);
               prints the failed criteria; an unexpected pass fails the test so the mark
               gets removed
  determinism  two runs give identical summary.json simulation fields (PORT and PORT+1)
  video        the run writes run.mp4 with frames (ffprobe) and passes
  interrupt    SIGINT mid-run: runner exits 2 and no process it started is left
  interrupt_realtime  the same for a --realtime run (its stall witnesses too)
  killed       rt_control SIGKILLed mid-run: runner exits 2, summary.json and sim_summary.json
               say "result": "interrupted" with the sim time reached, and --analyze-only
               re-analyses the partial log (exit 2, still "interrupted")
  realtime     --realtime run (SCHED_FIFO): completes (exit 0 or 1; falling is not a test
               failure on this shared VM) and summary.json holds the timing block with one
               STATE per simulated ms and the stall witnesses' verdict
"""
import json
import os
import signal
import subprocess
import sys
import time

check, runner, build, scen, out, port = sys.argv[1:7]
port = int(port)
sys.path.insert(0, os.path.dirname(runner))
import analyze  # noqa: E402
import opt_vs_sim  # noqa: E402


def run(out_dir, p, video=False, extra=()):
    args = [sys.executable, runner, scen, "--out", out_dir, "--build", build, "--port", str(p),
            "--quiet"] + ([] if video else ["--no-video"]) + list(extra)
    r = subprocess.run(args, capture_output=True, text=True, timeout=600)
    sys.stdout.write(r.stdout)
    sys.stdout.write(r.stderr)
    return r.returncode


def summary(d):
    with open(os.path.join(d, "summary.json")) as f:
        return json.load(f)


def period_ok(s):
    """Fig. 15: the period of the simulated total energy. The energy-waveform test ran over
    >= 4 plateau steps with non-zero lag-1 differences, the summary's period is the one its
    lag-2 / lag-1 ratio gives, and that period is 1: the gaits' steps are mirror images
    (mirror_steps) and the controller walks them alike, left and right, so the simulation
    repeats the optimiser's one-step cycle. (The paper's simulation has period two, which
    docs/results.md reports as not reproduced; steps alternating 0.338 / 0.354 s gave it.)"""
    e = (s.get("opt_vs_sim") or {}).get("period_tests", {}).get("energy", {})
    d1, d2 = e.get("lag1_rms"), e.get("lag2_rms")
    if (e.get("steps") or 0) < 4 or not d1 or d2 is None:
        print(f"period: no energy-waveform test over >= 4 steps: {e}")
        return False
    ratio = d2 / d1
    implied = 2 if ratio < opt_vs_sim.PERIOD_RATIO else 1
    print(f"period: {e['steps']} steps, lag-2 / lag-1 RMS {ratio:.3f} (period two below "
          f"{opt_vs_sim.PERIOD_RATIO}), summary sim_period_steps {s.get('sim_period_steps')}")
    return s.get("sim_period_steps") == implied == 1


def main():
    if check == "pass":
        return 0 if run(out, port) == 0 else 1
    if check == "pass_ovs":
        if run(out, port) != 0:
            return 1
        # Fig. 13-15: the optimisation-against-simulation block and its three figures.
        s = summary(out)
        ovs, figs = s["opt_vs_sim"], s["files"]["figures"]
        want = ["fig13_opt_vs_sim_cog.png", "fig14_opt_vs_sim_knee.png", "fig15_opt_vs_sim_energy.png"]
        ok = (ovs.get("status") == "ok" and ovs["optimiser"]["status"] == "ok"
              and ovs["controller_gait"]["status"] == "ok"
              and all(f in figs and os.path.getsize(os.path.join(out, f)) > 0 for f in want))
        print(f"opt_vs_sim: status {ovs.get('status')}, window {ovs.get('window_s')}, figures {figs}")
        return 0 if ok and period_ok(s) else 1
    if check == "xfail":
        rc = run(out, port, extra=["--no-figures"])
        if rc == 1:
            s = summary(out)
            print("EXPECTED FAILURE (known controller limitation, see docs/results.md): "
                  + " | ".join(s["failed_criteria"]))
            return 0
        print(f"xfail: runner exit {rc}: " + ("the scenario PASSES now: remove the expected-failure "
                                               "mark in tests/scenario/CMakeLists.txt" if rc == 0 else "the run broke"))
        return 1
    if check == "determinism":
        a, b = os.path.join(out, "a"), os.path.join(out, "b")
        if run(a, port, extra=["--no-figures"]) == 2 or run(b, port + 1, extra=["--no-figures"]) == 2:
            return 1
        sa, sb = summary(a), summary(b)
        skip = set(analyze.WALL_CLOCK_FIELDS) | {"files"}
        diff = [k for k in sorted(set(sa) | set(sb)) if k not in skip and sa.get(k) != sb.get(k)]
        print(f"determinism: {len(sa) - len(skip)} simulation fields compared, differing: {diff or 'none'}")
        print(f"determinism: steps {sa['steps']}, final x {sa['final_x_m']!r} / {sb['final_x_m']!r}")
        return 1 if diff else 0
    if check == "video":
        if run(out, port, video=True) != 0:
            return 1
        mp4 = os.path.join(out, "run.mp4")
        r = subprocess.run(["ffprobe", "-v", "error", "-count_frames", "-select_streams", "v:0",
                            "-show_entries", "stream=nb_read_frames", "-of", "csv=p=0", mp4],
                           capture_output=True, text=True)
        frames = int(r.stdout.strip() or 0)
        print(f"video: {mp4}: {frames} frames")
        return 0 if frames >= 60 else 1
    if check in ("interrupt", "interrupt_realtime"):
        rt = ["--realtime"] if check == "interrupt_realtime" else []
        log = os.path.join(out, "run.lcmlog")
        if os.path.exists(log):
            os.remove(log)
        p = subprocess.Popen([sys.executable, runner, scen, "--out", out, "--build", build, "--port",
                              str(port), "--no-video", "--quiet"] + rt, stderr=subprocess.PIPE, text=True)
        # Mid-run = once the log has data. A fixed 3 s wait missed the whole run on a quiet
        # machine (lockstep Case 1 took < 3 s there: runner exit 0).
        t_end = time.monotonic() + 60
        while time.monotonic() < t_end and p.poll() is None and not (
                os.path.exists(log) and os.path.getsize(log) > 0):
            time.sleep(0.05)
        time.sleep(0.3)
        p.send_signal(signal.SIGINT)
        _o, err = p.communicate(timeout=30)
        print(err.strip())
        # Our children carry the channel prefix (sim_bridge, rt_control, logger) or the
        # output folder (the real-time stall witnesses) on their command lines.
        marks = [f"SCN{p.pid}_".encode(), os.path.abspath(out).encode()]
        left = []
        for pid in os.listdir("/proc"):
            try:
                with open(f"/proc/{pid}/cmdline", "rb") as f:
                    cmd = f.read()
                if any(m in cmd for m in marks) and int(pid) != os.getpid():
                    left.append(pid)
            except (OSError, ValueError):
                pass
        print(f"{check}: runner exit {p.returncode}, processes left: {left}")
        return 0 if p.returncode == 2 and not left and "interrupted" in err else 1
    if check == "killed":
        log = os.path.join(out, "run.lcmlog")
        for f in ("run.lcmlog", "summary.json", "sim_summary.json"):
            if os.path.exists(os.path.join(out, f)):
                os.remove(os.path.join(out, f))
        p = subprocess.Popen([sys.executable, runner, scen, "--out", out, "--build", build, "--port",
                              str(port), "--no-video", "--quiet"], stderr=subprocess.PIPE, text=True)
        t_end = time.monotonic() + 60
        while time.monotonic() < t_end and p.poll() is None and not (
                os.path.exists(log) and os.path.getsize(log) > 2_000_000):
            time.sleep(0.05)
        mark, victim = f"SCN{p.pid}_".encode(), None
        for pid in os.listdir("/proc"):
            try:
                with open(f"/proc/{pid}/cmdline", "rb") as f:
                    cmd = f.read()
                if mark in cmd and cmd.split(b"\0")[0].endswith(b"rt_control"):
                    victim = int(pid)
            except (OSError, ValueError):
                pass
        if victim is None:
            print("killed: no rt_control of this run found")
            return 1
        os.kill(victim, signal.SIGKILL)
        _o, err = p.communicate(timeout=120)
        print(err.strip())
        s, sim = summary(out), json.load(open(os.path.join(out, "sim_summary.json")))
        print(f"killed: runner exit {p.returncode}, summary result {s.get('result')} at "
              f"{s.get('sim_time_s')} s, sim_summary result {sim.get('result')} at {sim.get('sim_time')} s")
        ok = (p.returncode == 2 and s.get("result") == "interrupted" and (s.get("sim_time_s") or 0) > 0
              and sim.get("result") == "interrupted")
        r = subprocess.run([sys.executable, runner, scen, "--out", out, "--build", build,
                            "--analyze-only", "--quiet", "--no-figures"], capture_output=True, text=True,
                           timeout=300)
        print(r.stdout + r.stderr)
        s2 = summary(out)
        print(f"killed: --analyze-only exit {r.returncode}, result {s2.get('result')}, "
              f"sim time {s2.get('sim_time_s')} s")
        return 0 if ok and r.returncode == 2 and s2.get("result") == "interrupted" else 1
    if check == "realtime":
        rc = run(out, port, extra=["--realtime", "--no-figures"])
        if rc == 2:
            return 1
        s = summary(out)
        t = s.get("timing", {})
        n = (t.get("state_interval_ms") or {}).get("n", 0)
        want = round(s["sim_time_s"] * 1000)
        print(f"realtime: exit {rc}, fell {s['fell']}, timing {t.get('status')}, STATE intervals {n} "
              f"(want {want}), p99 {t.get('state_interval_ms', {}).get('p99')} ms, ticks p99 "
              f"{t.get('tick_interval_ms', {}).get('p99')} ms, witness {t.get('witness')}")
        return 0 if t.get("status") == "ok" and n == want and "witness" in t else 1
    print(f"unknown check {check}")
    return 2


sys.exit(main())
