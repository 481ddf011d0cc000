#!/usr/bin/python3
"""Stall witness: one SCHED_FIFO thread of nothing, pinned to one CPU, that sleeps 0.5 ms in
a loop and records every wake-up that comes more than --min-ms late. Run one per CPU next to
a real-time scenario: if the witnesses on every CPU are late at the same moment as sim_bridge
and rt_control, nothing in this machine ran then (the hypervisor did not run the VM); if only
our processes were late, the cause is ours.

usage: stall_witness.py --cpu N --priority P --out FILE [--min-ms 2] [--seconds S]
FILE: one line per stall, "start_unix_us duration_us" (CLOCK_REALTIME, as LCM log stamps).
Stops on SIGINT/SIGTERM or after --seconds. Exit 0, or 2 on bad arguments or set-up failure.
"""
import argparse
import gc
import os
import signal
import sys
import time

import atomic_file


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--cpu", type=int, required=True)
    ap.add_argument("--priority", type=int, required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--min-ms", type=float, default=2.0)
    ap.add_argument("--seconds", type=float, default=3600.0)
    a = ap.parse_args()
    try:
        os.sched_setaffinity(0, {a.cpu})
        if a.priority > 0:
            os.sched_setscheduler(0, os.SCHED_FIFO, os.sched_param(a.priority))
    except (OSError, ValueError) as e:
        print(f"stall_witness: cannot pin to CPU {a.cpu} at SCHED_FIFO {a.priority}: {e}",
              file=sys.stderr)
        sys.exit(2)
    stop = []
    for sg in (signal.SIGINT, signal.SIGTERM):
        signal.signal(sg, lambda *_: stop.append(1))
    gc.disable()
    stalls = []
    period, limit = 0.0005, a.min_ms * 1e-3
    end = time.monotonic() + a.seconds
    prev = time.monotonic()
    while not stop and prev < end:
        time.sleep(period)
        now = time.monotonic()
        late = now - prev - period
        if late > limit:
            stalls.append((time.time() - late, late))
        prev = now
    atomic_file.write_text(a.out, "".join(f"{int(t * 1e6)} {int(d * 1e6)}\n" for t, d in stalls))


if __name__ == "__main__":
    main()
