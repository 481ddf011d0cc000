#!/usr/bin/python3
"""lcmlog reads a log holding a truncated STATE (the right fingerprint, too few bytes):
the message is skipped and counted, never a struct.error.

usage: test_lcmlog.py TOOLS_SCENARIO_DIR BUILD_DIR
"""
import os
import struct
import sys
import tempfile

sys.path.insert(0, sys.argv[1])
sys.path.insert(0, os.path.join(sys.argv[2], "lcm_types", "python"))
import lcmlog  # noqa: E402
from cosmos import robot_state_t  # noqa: E402


def event(n, ch, data):
    c = ch.encode()
    return struct.pack(">IqqII", lcmlog.SYNC, n, n * 1000, len(c), len(data)) + c + data


s = robot_state_t()
good = s.encode()
with tempfile.TemporaryDirectory() as d:
    p = os.path.join(d, "t.lcmlog")
    with open(p, "wb") as f:
        f.write(event(0, "X_STATE", good) + event(1, "X_STATE", good[:40]) +
                event(2, "X_STATE", good[:9]) + event(3, "X_STATE", good))
    got = lcmlog.decode_channels(p, {"X_STATE": robot_state_t})
ok = len(got["X_STATE"]) == 2 and got[None] == 2
print(f"{'ok' if ok else 'FAIL'}: {len(got['X_STATE'])} decoded, {got[None]} truncated skipped and counted")
sys.exit(0 if ok else 1)
