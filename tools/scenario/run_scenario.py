#!/usr/bin/python3
"""Runs one scenario: scn_logger (an lcm-logger that does not drop) + sim_bridge + rt_control as separate processes over udpm
LCM (lockstep by default), then analyses the LCM log into DIR/summary.json and figures.

usage: tools/scenario/run_scenario.py SCENARIO.json --out DIR [--build DIR] [--realtime
       [--rt-priority P] [--stale-ms MS]] [--no-video] [--port N] [--no-figures] [--quiet]
Exit: 0 pass, 1 a pass criterion failed (each printed), 2 bad input, a run failure or an
interrupted run (summary.json then says "result": "interrupted" with the sim time reached;
--analyze-only re-analyses the partial log).
Children run from an argv list (never a shell), so any --out path works.
"""
import argparse
import json
import math
import os
import signal
import socket
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import analyze  # noqa: E402
import atomic_file  # noqa: E402
import lcmlog  # noqa: E402
import opt_vs_sim  # noqa: E402
import rt_timing  # noqa: E402
import scenario as scen  # noqa: E402

TOP = os.path.dirname(os.path.dirname(HERE))
DEFAULT_PORTS = range(7870, 7900)  # scenario range 7850-7899; tests pass their own --port
MCAST = "239.255.76.67"
# rt_control's own default is 5 ms (a real robot's limit). Here the hypervisor stops a vCPU
# for 10-30 ms about once a second (stall_witness.py sees it in a SCHED_FIFO thread doing
# nothing), so a 5 ms limit latches damping within seconds; 50 ms clears those stalls.
REALTIME_STALE_MS = 50
REALTIME_PRIORITY = 80     # SCHED_FIFO (root may use it here; docs/results.md has the figures)


class RunError(Exception):
    pass


class Interrupted(RunError):
    """A signal, or a child that died during the run: the log is partial."""

    def __init__(self, msg, wall):
        super().__init__(msg)
        self.wall = wall


def die(msg, code=2):
    print(f"run_scenario: {msg}", file=sys.stderr)
    sys.exit(code)


def port_is_free(port):
    """True if nobody holds the UDP port (LCM's sockets use SO_REUSEADDR, so a plain bind
    without it fails while one is open)."""
    s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    try:
        s.bind(("", port))
        return True
    except OSError:
        return False
    finally:
        s.close()


def pick_port(requested):
    if requested:
        return requested
    for p in DEFAULT_PORTS:
        if port_is_free(p):
            return p
    raise RunError(f"no free UDP port in {DEFAULT_PORTS.start}-{DEFAULT_PORTS.stop - 1}")


def sim_args(s, a, url, prefix, out):
    args = [os.path.join(a.build, "sim_bridge", "sim_bridge"), "--model",
            os.path.join(TOP, "models", "cosmos.xml"), "--lcm-url", url, "--prefix", prefix,
            "--duration", repr(s["duration_s"]), "--slope", repr(s["slope_deg"]),
            "--mass-scale", repr(s["mass_scale"]), "--latency-ms", repr(s["latency_ms"]),
            "--seed", str(s["seed"]), "--gyro-noise", repr(s["sensor_noise"]["gyro_std"]),
            "--accel-noise", repr(s["sensor_noise"]["accel_std"]),
            "--enc-noise", repr(s["sensor_noise"]["encoder_std"]),
            "--summary", os.path.join(out, "sim_summary.json"), "--timeout-ms", "10000"]
    for p in s["pushes"]:
        f = p["force_n"]
        args += ["--push", f"{p['t_s']!r},{f[0]!r},{f[1]!r},{f[2]!r},{p['duration_s']!r}"]
    if a.realtime:
        args.append("--realtime")
    if not a.no_video:
        args += ["--video", os.path.join(out, "run.mp4")]
    return args


def ctl_args(s, a, url, prefix, profile):
    args = [os.path.join(a.build, "rt_control", "daemon", "rt_control"),
            "--realtime" if a.realtime else "--lockstep", "--mode", "stand",
            "--walk-at", repr(s["stand_s"]), "--profile", profile, "--lcm-url", url,
            "--prefix", prefix, "--telemetry-every", "1"]
    if a.realtime:
        args += ["--stale-ms", str(a.stale_ms)]
        if a.rt_priority > 0:  # SCHED_FIFO and mlockall, one below the simulator
            args += ["--priority", str(a.rt_priority - 1)]
        else:
            args.append("--no-mlock")
    else:
        args.append("--no-mlock")
    return args


def fifo(priority):
    """preexec_fn putting a child under SCHED_FIFO at `priority` (None: leave it alone)."""
    if priority <= 0:
        return None

    def setup():
        os.sched_setscheduler(0, os.SCHED_FIFO, os.sched_param(priority))
    return setup


class Procs:
    """Children in their own process groups; stop() ends each group it started."""

    def __init__(self, out):
        self.out = out
        self.p = {}

    def start(self, name, args, priority=0):
        err = open(os.path.join(self.out, f"{name}.log"), "w")
        try:
            self.p[name] = subprocess.Popen(args, stdout=err, stderr=subprocess.STDOUT,
                                            start_new_session=True, preexec_fn=fifo(priority))
        except (OSError, subprocess.SubprocessError) as e:
            raise RunError(f"cannot start {name} (SCHED_FIFO {priority}): {e}; "
                           "try --rt-priority 0") from e
        finally:
            err.close()

    def stop(self, name, grace=3.0):
        pr = self.p.get(name)
        if pr is None or pr.poll() is not None:
            return
        try:
            os.killpg(pr.pid, signal.SIGINT)
            pr.wait(grace)
        except subprocess.TimeoutExpired:
            os.killpg(pr.pid, signal.SIGKILL)
            pr.wait()
        except ProcessLookupError:
            pass

    def stop_all(self):
        for name in reversed(list(self.p)):
            self.stop(name)


def progress(follower, prefix, gt_type, state, duration, t_wall0, quiet):
    """Prints sim time / duration, speed and torso height from the newest ground truth."""
    last = None
    for _ts, ch, data in follower.poll():
        if ch == prefix + "GROUND_TRUTH":
            last = data
    if last is None:
        return
    g = gt_type.decode(last)
    state["t"] = g.sim_time
    if quiet:
        return
    h = g.base_pos[2] - g.base_pos[0] * math.tan(g.slope)
    wall = time.monotonic() - t_wall0
    print(f"\r  sim {g.sim_time:6.2f}/{duration:.1f} s  wall {wall:6.1f} s  "
          f"vx {g.com_vel[0]:+.2f} m/s  torso z {h:.3f} m   ", end="", file=sys.stderr, flush=True)


def start_witnesses(procs, out, rt_priority):
    """Real time: a stall witness per CPU (stall_witness.py), above our processes, so the
    analysis can tell a stall of the whole vCPU from a late process of ours."""
    for f in os.listdir(out):
        if f.startswith("stalls_cpu"):
            os.remove(os.path.join(out, f))
    prio = min(rt_priority + 5, 98) if rt_priority > 0 else 0
    for cpu in sorted(os.sched_getaffinity(0)):
        procs.start(f"witness{cpu}", [sys.executable, os.path.join(HERE, "stall_witness.py"),
                                      "--cpu", str(cpu), "--priority", str(prio), "--out",
                                      os.path.join(out, f"stalls_cpu{cpu}.txt")])


def run_processes(s, a, out, url, prefix):
    profile = os.path.join(out, "profile.txt")
    atomic_file.write_text(profile, "# t_s v_mps (from the scenario's velocity_profile)\n" +
                 "".join(f"{t!r} {v!r}\n" for t, v in s["velocity_profile"]))
    log = os.path.join(out, "run.lcmlog")
    if os.path.exists(log):
        os.remove(log)
    _st, gt_type, _tel = analyze.load_types(a.build)
    procs = Procs(out)
    stop = {"sig": None}

    def on_sig(signum, _frame):
        stop["sig"] = signum
    old = {sg: signal.signal(sg, on_sig) for sg in (signal.SIGINT, signal.SIGTERM)}
    t0 = time.monotonic()
    try:
        rt = a.rt_priority if a.realtime else 0
        procs.start("logger", [os.path.join(a.build, "tools", "scenario", "scn_logger"),
                               "--lcm-url", f"{url}&recv_buf_size=4194304", "--channel",
                               prefix + ".*", log], max(rt - 2, 0))
        # Under SCHED_FIFO from the start: rt_control's own --priority sets only its main
        # thread, after LCM has started its receive thread, which then stays SCHED_OTHER
        # and, on this loaded machine, handed STATE over up to ~90 ms late (measured).
        procs.start("rt_control", ctl_args(s, a, url, prefix, profile), max(rt - 1, 0))
        time.sleep(0.8)  # logger subscribed, rt_control primed its receive pool
        for n in ("logger", "rt_control"):
            if procs.p[n].poll() is not None:
                raise RunError(f"{n} exited at start: see {out}/{n}.log")
        if a.realtime:
            start_witnesses(procs, out, a.rt_priority)
        procs.start("sim_bridge", sim_args(s, a, url, prefix, out), rt)
        follower, state = lcmlog.Follower(log), {}
        while procs.p["sim_bridge"].poll() is None:
            if stop["sig"] is not None:
                raise Interrupted(f"interrupted by signal {stop['sig']}", time.monotonic() - t0)
            if procs.p["rt_control"].poll() is not None:
                raise Interrupted(f"rt_control exited during the run (exit "
                                  f"{procs.p['rt_control'].returncode}): see {out}/rt_control.log",
                                  time.monotonic() - t0)
            progress(follower, prefix, gt_type, state, s["duration_s"], t0, a.quiet)
            time.sleep(1.0)
        wall = time.monotonic() - t0
        if not a.quiet:
            print(file=sys.stderr)
        rc = procs.p["sim_bridge"].returncode
        if rc < 0 or sim_result(out) == "interrupted":
            raise Interrupted(f"sim_bridge ended by signal {-rc if rc < 0 else '(SIGINT/SIGTERM)'}: "
                              f"see {out}/sim_bridge.log", wall)
        if rc != 0:
            raise RunError(f"sim_bridge exit {rc}: see {out}/sim_bridge.log")
        # On a loaded machine the logger can lag the simulator by seconds: wait until the
        # log holds the last ground truth, so the analysis never sees a truncated run.
        t_end, deadline = s["duration_s"] - 0.01, time.monotonic() + 30.0
        while state.get("t", -1.0) < t_end and time.monotonic() < deadline:
            time.sleep(0.2)
            progress(follower, prefix, gt_type, state, s["duration_s"], t0, True)
        if state.get("t", -1.0) < t_end:
            raise RunError(f"the LCM log ends at {state.get('t', -1.0):.3f} s of "
                           f"{s['duration_s']} s: scn_logger fell behind ({out}/run.lcmlog)")
        time.sleep(0.3)  # the logger's 100 ms flush
        return wall
    finally:
        procs.stop_all()
        for sg, h in old.items():
            signal.signal(sg, h)


class OneLineParser(argparse.ArgumentParser):
    """Command-line errors as one line on stderr and exit 2 (argparse prints usage too)."""

    def error(self, message):
        die(f"{message} (see --help)")


def main():
    ap = OneLineParser(description="Run one Cosmos scenario and analyse it.")
    ap.add_argument("scenario")
    ap.add_argument("--out", required=True)
    ap.add_argument("--build", default=os.path.join(os.getcwd(), "build"))
    ap.add_argument("--realtime", action="store_true", help="real time instead of lockstep")
    ap.add_argument("--rt-priority", type=int, default=REALTIME_PRIORITY,
                    help="real time: SCHED_FIFO priority of sim_bridge (rt_control one below, "
                         f"the logger two below); 0 = normal scheduling (default {REALTIME_PRIORITY})")
    ap.add_argument("--stale-ms", type=int, default=REALTIME_STALE_MS,
                    help=f"real time: rt_control's stale-sensor limit (default {REALTIME_STALE_MS})")
    ap.add_argument("--no-video", action="store_true")
    ap.add_argument("--no-figures", action="store_true")
    ap.add_argument("--port", type=int, default=0, help="udpm port (default: a free one)")
    ap.add_argument("--quiet", action="store_true")
    ap.add_argument("--analyze-only", action="store_true",
                    help="re-analyse DIR/run.lcmlog of an earlier run (wall time kept from its summary)")
    a = ap.parse_args()
    if not 0 <= a.rt_priority <= 98 or a.rt_priority in (1, 2):
        die(f"--rt-priority {a.rt_priority}: expected 0 (normal scheduling) or 3..98")
    if not 1 <= a.stale_ms <= 10000:
        die(f"--stale-ms {a.stale_ms}: expected 1..10000")
    if a.port and not 1024 <= a.port <= 65534:
        die(f"--port {a.port}: expected 1024..65534")
    try:
        s = scen.load(a.scenario)
    except scen.ScenarioError as e:
        die(str(e))
    a.build = os.path.abspath(a.build)
    for b in ("sim_bridge/sim_bridge", "rt_control/daemon/rt_control", "lcm_types/python/cosmos",
              "tools/scenario/scn_logger"):
        if not os.path.exists(os.path.join(a.build, b)):
            die(f"{os.path.join(a.build, b)} missing: build first (cmake --build {a.build})")
    try:
        os.makedirs(a.out, exist_ok=True)
        probe = os.path.join(a.out, f".write_test{os.getpid()}")
        open(probe, "w").close()
        os.remove(probe)
    except OSError as e:
        die(f"--out {a.out}: cannot write there: {e.strerror}")
    out = os.path.abspath(a.out)
    if a.realtime and not a.no_video and not a.analyze_only:
        # sim_bridge renders in its loop; here a software-GL frame stalled it 50-90 ms
        # (measured: 215 STATE gaps > 50 ms in 15 s, 2 of 456 gaps > 5 ms explained by the VM).
        print("run_scenario: real time: no video (in-loop rendering stops the simulator "
              "50-90 ms a frame here); render a lockstep run instead", file=sys.stderr)
        a.no_video = True
    if a.analyze_only:
        try:
            prefix, wall = earlier_run(out)
            a.no_video = not os.path.exists(os.path.join(out, "run.mp4"))
            summ = summarise(s, a, out, prefix, wall,
                             interrupted="sim_summary.json says interrupted"
                             if sim_result(out) == "interrupted" else None)
        except (RunError, lcmlog.LogError, opt_vs_sim.GaitError, OSError, ValueError) as e:
            die(str(e))
        report(s, summ, out)
        sys.exit(2 if summ["result"] == "interrupted" else 1 if summ["failed_criteria"] else 0)
    try:
        port = pick_port(a.port)
        url = f"udpm://{MCAST}:{port}?ttl=0"
        prefix = f"SCN{os.getpid()}_"
        print(f"run_scenario: {a.scenario} on {url} prefix {prefix} "
              f"({'real time' if a.realtime else 'lockstep'}, {s['duration_s']} s) -> {out}",
              file=sys.stderr)
        wall = run_processes(s, a, out, url, prefix)
        summ = summarise(s, a, out, prefix, wall)
    except Interrupted as e:
        interrupted(s, a, out, str(e), e.wall)
    except (RunError, lcmlog.LogError, opt_vs_sim.GaitError) as e:
        die(str(e))
    report(s, summ, out)
    sys.exit(1 if summ["failed_criteria"] else 0)


def sim_result(out):
    """sim_bridge's "result" in out/sim_summary.json, or None."""
    try:
        with open(os.path.join(out, "sim_summary.json")) as f:
            return json.load(f).get("result")
    except (OSError, ValueError):
        return None


def interrupted(s, a, out, why, wall):
    """Writes summary.json for a partial run ("result": "interrupted", its sim time) and
    exits 2. The partial log is analysed if it can be; --analyze-only can redo it."""
    a.no_figures = True  # a partial run: numbers only (--analyze-only can add figures)
    try:
        summ = summarise(s, a, out, f"SCN{os.getpid()}_", wall, interrupted=why)
        report(s, summ, out)
    except Exception as e:  # noqa: BLE001 (a partial log may break any analysis step)
        t = None
        try:
            with open(os.path.join(out, "sim_summary.json")) as f:
                t = json.load(f).get("sim_time")
        except (OSError, ValueError):
            pass
        atomic_file.write_text(os.path.join(out, "summary.json"), json.dumps(
            {"result": "interrupted", "interrupted": why, "sim_time_s": t, "wall_time_s": wall,
             "analysis_error": str(e), "name": s["name"], "passed": False}, indent=1) + "\n")
    die(f"{why}; partial run in {out}/summary.json (\"result\": \"interrupted\")")


def safety(out, tel):
    """Rejected-message counters of both daemons and MuJoCo's warnings."""
    sim = {}
    try:
        with open(os.path.join(out, "sim_summary.json")) as f:
            sim = json.load(f)
    except (OSError, ValueError):
        pass
    keys = ("cmds_ok", "rejected_decode", "rejected_nonfinite", "rejected_implausible",
            "rejected_stale", "rejected_duplicate", "rejected_time", "damping_fallbacks",
            "cmd_timeouts", "mujoco_warnings", "mujoco_warning")
    last = tel[-1] if tel else None
    ctl = {k: getattr(last, k) for k in (
        "rx_dropped", "state_nonfinite", "state_implausible", "state_old", "state_jump",
        "state_conflict", "request_reset_dropped", "request_rejected", "local_resets",
        "faults")} if last is not None else {}
    return {"sim_bridge": {k: sim.get(k) for k in keys}, "rt_control": ctl,
            "sim_result": sim.get("result")}


def earlier_run(out):
    """(channel prefix, wall time) of the run recorded in out/."""
    for _ts, ch, _d in lcmlog.events(os.path.join(out, "run.lcmlog")):
        if ch.endswith("GROUND_TRUTH"):
            prefix = ch[: -len("GROUND_TRUTH")]
            break
    else:
        raise RunError(f"{out}/run.lcmlog holds no ground truth")
    with open(os.path.join(out, "summary.json")) as f:
        return prefix, json.load(f)["wall_time_s"]


def summarise(s, a, out, prefix, wall, interrupted=None):
    states, gts, tel, bad = analyze.read_log(os.path.join(out, "run.lcmlog"), prefix, a.build)
    if not gts:
        raise RunError("the LCM log holds no ground truth: nothing to analyse")
    arr = analyze.arrays(states, gts, tel)
    summ = {"scenario": os.path.abspath(a.scenario), "name": s["name"],
            "mode": "realtime" if a.realtime else "lockstep"}
    summ.update(analyze.analyze(s, arr, tel))
    ovs, series = opt_vs_sim.compare(s, arr, summ, TOP, a.build)
    summ["opt_vs_sim"] = ovs
    summ["sim_period_steps"] = opt_vs_sim.sim_period(ovs)
    summ["definitions"] = dict(summ["definitions"], **opt_vs_sim.DEFINITIONS)
    summ["wall_time_s"] = wall
    summ["realtime_factor"] = summ["sim_time_s"] / wall if wall > 0 else None
    summ["log_undecodable_messages"] = bad
    if a.realtime:
        summ["timing"] = rt_timing.analyse(rt_timing.read(os.path.join(out, "run.lcmlog"), prefix,
                                                          a.build), a.stale_ms,
                                           rt_timing.read_witnesses(out))
        summ["realtime_setup"] = {"sched_fifo_priority_sim": a.rt_priority or None,
                                  "stale_ms": a.stale_ms}
    summ["failed_criteria"] = analyze.check_pass(s, summ)
    summ["passed"] = not summ["failed_criteria"] and not interrupted
    summ["safety"] = safety(out, tel)
    warn = summ["safety"]["sim_bridge"].get("mujoco_warnings") or 0
    summ["mujoco_warnings"] = warn
    if interrupted is None and summ["sim_time_s"] < s["duration_s"] - 0.01:
        interrupted = f"the log ends at {summ['sim_time_s']:.3f} s of {s['duration_s']} s"
    summ["result"] = "interrupted" if interrupted else "completed"
    if interrupted:
        summ["interrupted"] = interrupted
    summ["verdict"] = ("interrupted" if interrupted else "pass" if summ["passed"] else "fail") + \
        (f" with {warn} MuJoCo warning(s)" if warn else "")
    summ["files"] = {"lcm_log": "run.lcmlog", "video": None if a.no_video else "run.mp4"}
    if not a.no_figures:
        import figures
        summ["_opt_vs_sim_series"] = series
        summ["files"]["figures"] = figures.make_all(s, arr, summ, out)
    atomic_file.write_text(os.path.join(out, "summary.json"), json.dumps(summ, indent=1, sort_keys=True) + "\n")
    return summ


def report(s, summ, out):
    fmt = lambda v: "n/a" if v is None else (f"{v:.3f}" if isinstance(v, float) else str(v))  # noqa: E731
    print(f"run_scenario: fell {summ['fell']}, steps {summ['steps']}, plateau error "
          f"{fmt(summ['plateau_speed_error_mps'])} m/s, tracking rmse "
          f"{fmt(summ['speed_tracking_rmse_mps'])} m/s, CoM z range {summ['com_z_range_m']}, "
          f"max step speed {fmt(summ['max_step_speed_mps'])} m/s, RTF {fmt(summ['realtime_factor'])}")
    print(f"run_scenario: outputs in {out}: summary.json, run.lcmlog"
          + (", run.mp4" if summ["files"]["video"] else "")
          + (", " + ", ".join(summ["files"].get("figures", [])) if summ["files"].get("figures") else ""))
    for f in summ["failed_criteria"]:
        print(f"run_scenario: FAIL {f}")
    if summ.get("mujoco_warnings"):
        print(f"run_scenario: WARNING MuJoCo warnings: {summ['mujoco_warnings']} "
              f"(per kind: {summ['safety']['sim_bridge'].get('mujoco_warning')})")
    if summ.get("result") == "interrupted":
        print(f"run_scenario: INTERRUPTED at sim time {summ['sim_time_s']:.3f} s: {summ['interrupted']}")
    elif not summ["failed_criteria"]:
        print(f"run_scenario: PASS ({len(s['pass'])} criteria)"
              + (f" with {summ['mujoco_warnings']} MuJoCo warning(s)" if summ.get("mujoco_warnings") else ""))


if __name__ == "__main__":
    main()
