#!/usr/bin/python3
"""The attack suite: each attack against real rt_control + sim_bridge processes over real
udpm LCM, datagrams injected by this (second) process. Each asserts the robot did not fall
(or, for the e-stop attack, did not restart) and the counter that names the attack.

usage: attacks.py BUILD_DIR PORT ATTACK     (ATTACK: one of ATTACKS below, or "list")
Exit 0 pass, 1 fail (each failed assertion printed).
"""
import json
import math
import os
import random
import re
import signal
import socket
import struct
import subprocess
import sys
import tempfile
import threading
import time

MCAST = "239.255.76.67"
TOP = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
BUILD = os.path.abspath(sys.argv[1]) if len(sys.argv) > 1 else ""
sys.path.insert(0, os.path.join(BUILD, "lcm_types", "python"))
from cosmos import (control_request_t, controller_telemetry_t, joint_cmd_t,  # noqa: E402
                    robot_state_t)

FAILS = []


def check(cond, what):
    print(f"attacks: {'ok  ' if cond else 'FAIL'} {what}")
    if not cond:
        FAILS.append(what)


def lcm_packet(channel, data, seqno=[0]):
    """An LCM small-message datagram: magic 'LC02', sequence number, channel NUL, payload."""
    seqno[0] += 1
    return struct.pack(">II", 0x4C433032, seqno[0] & 0xFFFFFFFF) + channel.encode() + b"\0" + data


class Bus:
    """A raw udpm peer: hears every datagram of the group/port, sends forged ones."""

    def __init__(self, port, prefix):
        self.port, self.prefix = port, prefix
        self.tx = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self.tx.setsockopt(socket.IPPROTO_IP, socket.IP_MULTICAST_TTL, 0)
        self.tx.setsockopt(socket.IPPROTO_IP, socket.IP_MULTICAST_LOOP, 1)
        self.rx = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self.rx.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        self.rx.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 4 << 20)
        self.rx.bind(("", port))
        self.rx.setsockopt(socket.IPPROTO_IP, socket.IP_ADD_MEMBERSHIP,
                           socket.inet_aton(MCAST) + socket.inet_aton("0.0.0.0"))
        self.rx.settimeout(0.2)
        self.lock = threading.Lock()
        self.states, self.tel, self.hooks = [], None, []
        self.stop = False
        self.thread = threading.Thread(target=self._loop, daemon=True)
        self.thread.start()

    def send(self, channel, data):
        self.tx.sendto(lcm_packet(self.prefix + channel, data), (MCAST, self.port))

    def _loop(self):
        while not self.stop:
            try:
                pkt = self.rx.recv(65536)
            except socket.timeout:
                continue
            if len(pkt) < 9 or struct.unpack(">I", pkt[:4])[0] != 0x4C433032:
                continue
            nul = pkt.find(b"\0", 8)
            ch, data = pkt[8:nul].decode("latin-1"), pkt[nul + 1:]
            if ch == self.prefix + "STATE":
                with self.lock:
                    self.states.append(data)
                for h in self.hooks:
                    h(data)
            elif ch == self.prefix + "TELEMETRY":
                try:
                    self.tel = controller_telemetry_t.decode(data)
                except ValueError:
                    pass

    def latest_state(self):
        with self.lock:
            return self.states[-1] if self.states else None

    def close(self):
        self.stop = True
        self.thread.join()


# Real time: both daemons under SCHED_FIFO from exec, as the scenario runner starts them
# (tools/scenario/README.md, "Real time"), so that LCM's receive threads are as well. Under
# SCHED_OTHER on a loaded machine the controller's answers come a period late (rejected as
# stale: a real-time CMD must answer the current STATE), and with the 20 ms command
# timeout the simulator then damps: the robot fell with no attack at all.
RT_PRIORITY = 80


def fifo(priority):
    """preexec_fn putting the child under SCHED_FIFO at `priority`."""
    def setup():
        os.sched_setscheduler(0, os.SCHED_FIFO, os.sched_param(priority))
    return setup


def need_fifo():
    """Exit 77 (skipped, loudly) where SCHED_FIFO is not permitted."""
    try:
        os.sched_setscheduler(0, os.SCHED_FIFO, os.sched_param(1))
        os.sched_setscheduler(0, os.SCHED_OTHER, os.sched_param(0))
    except PermissionError as e:
        print(f"attacks: SKIPPED LOUDLY: real time needs SCHED_FIFO (root): {e}")
        sys.exit(77)


class Run:
    """rt_control (lockstep, stand then walk in place at 1 s, or the given mode) and
    sim_bridge for `duration` s of sim time, on their own port and prefix."""

    def __init__(self, port, tag, duration=4.0, walk=True, realtime=False):
        if realtime:
            need_fifo()
        self.dir = tempfile.mkdtemp(prefix=f"attack_{tag}_")
        self.prefix = f"ATK{os.getpid()}{tag}_"
        url = f"udpm://{MCAST}:{port}?ttl=0"
        prof = os.path.join(self.dir, "profile.txt")
        with open(prof, "w") as f:
            f.write("0 0\n2 0.2\n")
        self.sum = os.path.join(self.dir, "sim_summary.json")
        ctl = [os.path.join(BUILD, "rt_control", "daemon", "rt_control"),
               "--realtime" if realtime else "--lockstep",
               "--mode", "stand", "--lcm-url", url, "--prefix", self.prefix,
               "--telemetry-every", "10"] + ([] if realtime else ["--no-mlock"])
        if walk:
            ctl += ["--walk-at", "1.0", "--profile", prof]
        if realtime:  # the runner's real-time stale limit (tools/scenario/README.md)
            ctl += ["--stale-ms", "50"]
        self.ctl_log = os.path.join(self.dir, "rt_control.log")
        self.ctl = subprocess.Popen(ctl, stdout=open(self.ctl_log, "w"), stderr=subprocess.STDOUT,
                                    preexec_fn=fifo(RT_PRIORITY - 1) if realtime else None)
        self.bus = Bus(port, self.prefix)
        time.sleep(0.8)  # rt_control primes its receive pool
        self.sim = subprocess.Popen(
            [os.path.join(BUILD, "sim_bridge", "sim_bridge"), "--model",
             os.path.join(TOP, "models", "cosmos.xml"), "--lcm-url", url, "--prefix", self.prefix,
             "--duration", str(duration), "--summary", self.sum, "--quiet", "--timeout-ms",
             "20000"] + (["--realtime"] if realtime else []), stdout=subprocess.DEVNULL,
            stderr=open(os.path.join(self.dir, "sim_bridge.log"), "w"),
            preexec_fn=fifo(RT_PRIORITY) if realtime else None)

    def running(self):
        """Asserts the simulator still runs: the attack happened during the run."""
        check(self.sim.poll() is None, "the attack ended while the simulation still ran")

    def wait_sim_time(self, t, limit=60):
        end = time.monotonic() + limit
        while time.monotonic() < end and self.sim.poll() is None:
            s = self.bus.latest_state()
            if s is not None and robot_state_t.decode(s).sim_time >= t:
                return True
            time.sleep(0.01)
        return False

    def finish(self):
        rc = self.sim.wait(120)
        time.sleep(0.2)
        self.ctl.send_signal(signal.SIGINT)
        self.ctl.wait(10)
        self.bus.close()
        with open(self.sum) as f:
            self.sim_summary = json.load(f)
        with open(self.ctl_log) as f:
            log = f.read()
        m = re.search(r"rejected: state nonfinite (\d+) implausible (\d+) old (\d+) jump (\d+) "
                      r"conflict (\d+); request reset (\d+) other (\d+); local resets (\d+)", log)
        keys = ("nonfinite", "implausible", "old", "jump", "conflict", "request_reset",
                "request_other", "local_resets")
        self.ctl_counters = dict(zip(keys, map(int, m.groups()))) if m else {}
        f = re.search(r"faults 0x([0-9a-f]+), mode (\d+)", log)
        self.ctl_faults, self.ctl_mode = (int(f.group(1), 16), int(f.group(2))) if f else (None, None)
        print(f"attacks: sim_bridge rc {rc}: {json.dumps({k: v for k, v in self.sim_summary.items() if k.startswith(('rejected', 'cmds', 'damping', 'min_torso', 'mujoco_warnings', 'result', 'late', 'short', 'steps'))})}")
        print(f"attacks: rt_control: {self.ctl_counters} faults 0x{self.ctl_faults or 0:x} mode {self.ctl_mode}")
        check(rc == 0, f"sim_bridge exit 0 (got {rc})")
        return self

    def no_fall(self):
        z = self.sim_summary["min_torso_z"]
        check(z > 0.45, f"no fall: min torso z {z:.3f} m > 0.45 m")
        check(self.ctl_faults == 0, f"no controller fault (faults 0x{self.ctl_faults or 0:x})")


def state_with(data, **kw):
    s = robot_state_t.decode(data)
    for k, v in kw.items():
        setattr(s, k, v)
    return s


# --- attacks -------------------------------------------------------------------------

def garbled_cmd(port):
    """6,000 garbled CMD datagrams: each dropped and counted, none forces damping."""
    r = Run(port, "gc", duration=20.0)
    r.wait_sim_time(0.5)
    size = len(joint_cmd_t().encode())
    rnd = random.Random(1)
    junk = [rnd.randbytes(size if i % 3 else rnd.randrange(1, 2 * size)) for i in range(64)]
    for i in range(6000):
        r.bus.send("CMD", junk[i % 64])
        if i % 100 == 99:
            time.sleep(0.01)
    r.running()
    r.finish().no_fall()
    c = r.sim_summary
    check(c["rejected_decode"] >= 2000, f"rejected_decode {c['rejected_decode']} >= 2000 of 6000 "
          "(the socket buffer and LCM's 1000-deep queue drop the rest unseen)")
    check(c["damping_fallbacks"] == 0, f"no damping tick ({c['damping_fallbacks']})")


def replay_state(port):
    """2,000 recorded STATEs replayed: every one dropped as old (or conflicting)."""
    # 2,000 at ~1 ms each take 2-3 s of wall time; lockstep runs up to ~5x real time on a
    # quiet machine, so the run must be long enough to still be going when they end.
    r = Run(port, "rp", duration=40.0)
    r.wait_sim_time(1.5)
    with r.bus.lock:
        rec = list(r.bus.states[:2000])
    for i in range(2000):
        r.bus.send("STATE", rec[i % len(rec)])
        time.sleep(0.001)
    r.running()
    r.finish().no_fall()
    c = r.ctl_counters
    check(c["old"] + c["conflict"] >= 1500, f"state old {c['old']} + conflict {c['conflict']} >= 1500")


def forge_states(r, n, mutate):
    """Sends n forged STATEs, 10 ms apart, each the newest real one changed by mutate(s, i);
    then checks the run went on and nothing fell. Returns rt_control's counters."""
    r.wait_sim_time(0.5)
    for i in range(n):
        s = state_with(r.bus.latest_state())
        mutate(s, i)
        r.bus.send("STATE", s.encode())
        time.sleep(0.01)
    r.running()
    r.finish().no_fall()
    return r.ctl_counters


def forged_tilt(port):
    """A forged STATE seq+1 with a 45 deg tilt (x50): held, never an e-stop."""
    def tilt(s, _i):
        s.seq, s.utime = s.seq + 1, s.utime + 1000
        s.imu_quat = [math.cos(math.pi / 8), math.sin(math.pi / 8), 0.0, 0.0]
    c = forge_states(Run(port, "ft", duration=10.0), 50, tilt)
    # A forgery that reaches rt_control after the real seq+1 is a conflict (or old).
    check(c["implausible"] >= 1 and c["implausible"] + c["conflict"] + c["old"] >= 45,
          f"state implausible {c['implausible']} + conflict {c['conflict']} + old {c['old']} >= 45 of 50")


def seq_jump(port):
    """Forged STATEs jumping seq by +1000, or utime going backwards: dropped as jump / old."""
    def jump(s, i):
        if i % 2:
            s.seq, s.utime = s.seq + 1000, s.utime + 1000000
        else:
            s.seq, s.utime = s.seq + 1, s.utime - 5000
    c = forge_states(Run(port, "sj", duration=10.0), 40, jump)
    # Which counter a forgery lands in depends on whether the real seq+1 came first.
    n = c["jump"] + c["old"] + c["conflict"]
    check(c["jump"] >= 1 and c["old"] >= 1 and n >= 36,
          f"state jump {c['jump']} + old {c['old']} + conflict {c['conflict']} >= 36 of 40")


def nonfinite_state(port):
    """Forged STATEs with NaN (x30, spaced): held, no fault (fewer than N in a row)."""
    def nan(s, _i):
        s.seq, s.utime = s.seq + 1, s.utime + 1000
        s.qd = list(s.qd)
        s.qd[2] = float("nan")
    c = forge_states(Run(port, "nf", duration=10.0), 30, nan)
    check(c["nonfinite"] >= 1 and c["nonfinite"] + c["conflict"] + c["old"] >= 27,
          f"state nonfinite {c['nonfinite']} + conflict {c['conflict']} + old {c['old']} >= 27 of 30")


def race_huge_torque(r):
    """From 0.5 s of sim time, answers each of 300 STATEs with a +-1e12 N m CMD (its seq and
    utime), racing rt_control's real answer. Returns how many were sent."""
    n = [0]
    cmd = joint_cmd_t()

    def on_state(data):
        if n[0] >= 300:
            return
        s = robot_state_t.decode(data)
        if s.sim_time < 0.5:
            return
        cmd.seq, cmd.utime = s.seq, s.utime
        cmd.tau_ff = [1e12 if (j + n[0]) % 2 else -1e12 for j in range(10)]
        r.bus.send("CMD", cmd.encode())
        n[0] += 1
    r.bus.hooks.append(on_state)
    r.wait_sim_time(2.0)
    r.running()
    return n[0]


def huge_torque_race(port):
    """+-1e12 N m CMDs answering each STATE, racing the real answers: dropped as
    implausible (never clamped and applied)."""
    r = Run(port, "ht")
    n = race_huge_torque(r)
    r.finish().no_fall()
    c = r.sim_summary
    check(n == 300, f"300 forged commands sent ({n})")
    check(c["rejected_implausible"] >= 295, f"rejected_implausible {c['rejected_implausible']} >= 295")


def huge_torque_race_realtime(port):
    """The same race in real time (both daemons wall-clock paced under SCHED_FIFO, standing):
    every forged command dropped as implausible; the real answers keep the robot up and
    most answer their period's STATE (rt_control's tick grid follows the STATE's
    clock). (rt_control's stale fault after the simulator stops is the absence of data, not
    asserted.)

    The last two need the machine on time. A virtual machine whose host takes its CPUs
    misses deadlines even under SCHED_FIFO (a bare 1 kHz sleep loop missed 2-20 % here), and
    then the answers come late and the simulator damps: the robot can fall with no attack
    at all. So they are judged only in a run with late_wakeups at most 1 % of the periods,
    by the simulator's own count; a late run is tried again, up to 3 times, then they are
    skipped loudly with the counts. The forged commands' fate is checked in every run."""
    late_runs = []
    for attempt in range(1, 4):
        r = Run(port, f"hr{attempt}", duration=3.0, walk=False, realtime=True)
        n = race_huge_torque(r)
        r.finish()
        c = r.sim_summary
        check(n == 300, f"300 forged commands sent ({n})")
        check(c["rejected_implausible"] >= 250, f"rejected_implausible {c['rejected_implausible']} >= 250 "
              "(real time: some are lost to the socket, never applied)")
        if c["late_wakeups"] > 0.01 * c["steps"]:
            print(f"attacks: try {attempt}: not on time ({c['late_wakeups']} of {c['steps']} periods "
                  "woke late): timing checks not judged")
            late_runs.append(c["late_wakeups"])
            continue
        z = c["min_torso_z"]
        check(z > 0.45, f"no fall: min torso z {z:.3f} m > 0.45 m")
        # Most periods, not nearly all: 2,951-3,000 of 3,000 alone, but 2,079 in a CI run with
        # a build's worth of load beside it; a tick grid one period behind STATE answers
        # almost none.
        check(c["cmds_ok"] >= 0.5 * c["steps"],
              f"the real answers are accepted: {c['cmds_ok']} of {c['steps']} periods >= 50 %")
        return
    if not FAILS:
        print(f"attacks: SKIPPED LOUDLY: the machine did not run 1 kHz on time: late wakeups "
              f"{', '.join(map(str, late_runs))} of 3000 periods in 3 tries (the no-fall and "
              "answers-accepted checks need at most 30)")
        sys.exit(77)


def nan_and_stale_cmd(port):
    """NaN commands and commands for old seqs: counted as nonfinite / stale, no damping."""
    r = Run(port, "ns", duration=20.0)  # its 1.2 s of sends must end inside a quiet lockstep run
    r.wait_sim_time(0.5)
    for i in range(400):
        s = robot_state_t.decode(r.bus.latest_state())
        c = joint_cmd_t()
        c.seq, c.utime = (s.seq, s.utime) if i % 2 else (s.seq - 5, s.utime - 5000)
        if i % 2:
            c.kd = [float("nan")] * 10
        r.bus.send("CMD", c.encode())
        time.sleep(0.003)
    r.running()
    r.finish().no_fall()
    c = r.sim_summary
    check(c["rejected_nonfinite"] >= 190, f"rejected_nonfinite {c['rejected_nonfinite']} >= 190")
    check(c["rejected_stale"] >= 190, f"rejected_stale {c['rejected_stale']} >= 190")
    check(c["damping_fallbacks"] == 0, f"no damping tick ({c['damping_fallbacks']})")


def bad_request(port):
    """REQUESTs with v_target 1e12, NaN, unknown mode: dropped; the walk goes on."""
    r = Run(port, "br", duration=10.0)
    r.wait_sim_time(1.5)
    for i in range(60):
        q = control_request_t()
        q.utime, q.mode = 10 ** 12 + i, 2
        q.v_target = [1e12, float("nan"), 0.2][i % 3]
        if i % 3 == 2:
            q.mode = 9
        r.bus.send("REQUEST", q.encode())
        time.sleep(0.005)
    r.running()
    r.finish().no_fall()
    check(r.ctl_counters["request_other"] == 60, f"request rejected {r.ctl_counters['request_other']} == 60")


def estop_reset_walk(port):
    """REQUEST ESTOP, RESET, WALK: the e-stop latches, RESET is dropped and counted, WALK
    does not move the robot. Then SIGUSR1 (the local reset): faults clear, the robot stays
    idle (a reset never restarts motion) until a new REQUEST."""
    r = Run(port, "er", duration=5.0, walk=False)
    r.wait_sim_time(1.0)
    for mode, v in ((3, 0.0), (4, 0.0), (2, 0.3)):
        q = control_request_t()
        q.utime, q.mode, q.v_target = int(time.time() * 1e6), mode, v
        r.bus.send("REQUEST", q.encode())
        time.sleep(0.05)
    s0 = robot_state_t.decode(r.bus.latest_state()).sim_time
    r.wait_sim_time(s0 + 0.5)
    t = r.bus.tel
    check(t is not None and t.mode == 3 and t.faults & 0x20,
          f"after ESTOP, RESET, WALK: still e-stopped (mode {t and t.mode}, faults 0x{t and t.faults:x})")
    check(t is not None and t.request_reset_dropped == 1,
          f"REQUEST RESET dropped and counted ({t and t.request_reset_dropped})")
    r.ctl.send_signal(signal.SIGUSR1)
    s1 = robot_state_t.decode(r.bus.latest_state()).sim_time
    r.wait_sim_time(s1 + 0.5)
    t = r.bus.tel
    check(t is not None and t.local_resets == 1 and t.faults == 0,
          f"SIGUSR1: local reset done, faults clear (resets {t and t.local_resets}, faults 0x{t and t.faults:x})")
    check(t is not None and t.mode == 0, f"after the reset: idle, not walking (mode {t and t.mode})")
    r.finish()
    check(r.ctl_counters.get("request_reset") == 1, "rt_control's exit line counts 1 REQUEST RESET dropped")


def out_path_injection(port):
    """run_scenario.py --out "DIR'$(touch X)'" with video: X is never created, the video is."""
    base = tempfile.mkdtemp(prefix="attack_out_")
    marker = os.path.join(base, "X")
    out = os.path.join(base, "run'$(touch " + marker + ")'\"q")
    p = subprocess.run(["/usr/bin/python3", os.path.join(TOP, "tools", "scenario", "run_scenario.py"),
                        os.path.join(TOP, "scenarios", "ci_smoke_video.json"), "--out", out,
                        "--build", BUILD, "--port", str(port), "--no-figures", "--quiet"],
                       capture_output=True, text=True, timeout=600)
    print(p.stderr[-2000:])
    if "EGL" in p.stderr and p.returncode == 2:
        print("attacks: SKIPPED LOUDLY: EGL cannot create a context here")
        sys.exit(77)
    check(p.returncode == 0, f"run_scenario exit 0 ({p.returncode})")
    check(not os.path.exists(marker), "the path's $(touch X) never ran")
    check(os.path.getsize(os.path.join(out, "run.mp4")) > 1000, "run.mp4 written under the quoted path")


ATTACKS = {f.__name__: f for f in (garbled_cmd, replay_state, forged_tilt, seq_jump, nonfinite_state,
                                   huge_torque_race, huge_torque_race_realtime, nan_and_stale_cmd, bad_request, estop_reset_walk,
                                   out_path_injection)}

if __name__ == "__main__":
    if len(sys.argv) != 4 or sys.argv[3] not in ATTACKS:
        print(__doc__ + "\nattacks: " + ", ".join(ATTACKS))
        sys.exit(2)
    ATTACKS[sys.argv[3]](int(sys.argv[2]))
    if FAILS:
        print(f"attacks: {sys.argv[3]}: {len(FAILS)} check(s) failed")
        sys.exit(1)
    print(f"attacks: {sys.argv[3]}: PASS")
