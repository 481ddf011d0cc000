#!/usr/bin/python3
"""Writes the committed seed corpus of the LCM fuzz targets (tests/security/corpus/).

usage: make_seeds.py BUILD_DIR   (needs BUILD_DIR/lcm_types/python, from the build)
STATE, REQUEST and GROUND_TRUTH seeds are streams of [u16 little-endian length][datagram]
(see fuzz_rtcd_rx.c); CMD seeds are one datagram each.
"""
import math
import os
import struct
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(sys.argv[1], "lcm_types", "python"))
from cosmos import control_request_t, joint_cmd_t, robot_state_t, sim_ground_truth_t  # noqa: E402

STAND = [0, 0, -0.35, 0.70, -0.35, 0, 0, -0.35, 0.70, -0.35]


def frame(msgs):
    return b"".join(struct.pack("<H", len(m)) + m for m in msgs)


def state(seq, tilt=0.0, nan=False):
    s = robot_state_t()
    s.seq, s.utime, s.sim_time = seq, seq * 1000, seq * 1e-3
    s.q = list(STAND)
    s.imu_quat = [math.cos(tilt / 2), math.sin(tilt / 2), 0.0, 0.0]
    s.imu_accel = [0.0, 0.0, 9.81]
    s.ankle_force = [[0.0, 0.0, -130.0], [0.0, 0.0, -130.0]]
    if nan:
        s.qd[3] = float("nan")
    return s.encode()


def write(kind, name, data):
    d = os.path.join(HERE, "corpus", kind)
    os.makedirs(d, exist_ok=True)
    with open(os.path.join(d, name), "wb") as f:
        f.write(data)


def main():
    ok = [state(k) for k in range(1, 6)]
    write("state", "stream_ok", frame(ok))
    write("state", "forged_tilt", frame(ok[:3] + [state(4, tilt=math.pi / 4)] + ok[3:]))
    write("state", "replay", frame(ok + ok[:2]))
    write("state", "repeat_and_conflict", frame(ok[:2] + [ok[1], state(2, tilt=0.001)]))
    write("state", "truncated_nan", frame([ok[0], ok[1][:-3], state(2, nan=True)]))
    for mode in range(5):
        r = control_request_t()
        r.utime, r.mode, r.v_target = 10 + mode, mode, 0.3
        write("request", f"mode{mode}", frame([r.encode()]))
    r = control_request_t()
    r.mode, r.v_target = 2, 1e12
    write("request", "huge_v", frame([r.encode(), r.encode()[:-1]]))
    g = sim_ground_truth_t()
    g.seq, g.base_quat = 3, [1.0, 0.0, 0.0, 0.0]
    write("gt", "one", frame([g.encode()]))
    c = joint_cmd_t()
    c.seq, c.q_des, c.kp, c.kd = 7, list(STAND), [800.0] * 10, [10.0] * 10
    write("cmd", "hold", c.encode())
    c.tau_ff = [1e12] * 10
    write("cmd", "huge_tau", c.encode())
    write("cmd", "short", c.encode()[:20])


if __name__ == "__main__":
    main()
