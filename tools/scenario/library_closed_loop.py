#!/usr/bin/env python3
"""Walks gait libraries with the same controller, in process, and compares them (issue 14
item 9: does the energy criterion buy stability the robot can measure?).

Each library header is compiled into its own build tree (CMake option
COSMOS_GAITLIB_HEADER; only the in-process loop rtc_sim_loop is built there), then walked
by `rtc_sim_loop`, rtc_core and MuJoCo in one process in lockstep, with the InEKF
velocity:
  - Case 1's profile (0 -> 1 m/s, 1 m/s plateau, back to 0): plateau speed error, RMS of
    the simulation minus the gait it looks up (Figs. 13-14), step times;
  - 17 s up a 5 deg slope at 0.2 m/s (Case 2's ground);
  - the largest forward and sideways torso push survived while walking at 0.5 m/s
    (scenarios/variants/walk05_base.json's profile, push 0.1 s long at 10 s of scenario
    time), by bisection of the impulse.

usage: library_closed_loop.py [--lib NAME=HEADER ...] [--exe NAME=RTC_SIM_LOOP ...]
                              [--set NAME:PARAM=VALUE ...] [--work DIR] --out FILE.json
                              [--iters N] [--max-impulse N_S] [--jobs N]
--exe walks a loop already built (e.g. build/sim_bridge/inproc/rtc_sim_loop: the committed
library); --lib builds one per header under --work (names sharing a header share the
build). --set gives library NAME's runs a controller parameter (rtc_sim_loop --set).
Writes FILE.json (and FILE.md, the table) atomically; progress on stderr.
"""
import argparse
import json
import os
import re
import shutil
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import atomic_file  # noqa: E402
import push_sweep  # noqa: E402

TOP = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
PUSH_S = 0.1  # rtc_sim_loop's push duration: --push-x N is N newtons for 0.1 s
push_times = push_sweep.push_times


def fail(msg):
    print(f"library_closed_loop: {msg}", file=sys.stderr)
    sys.exit(2)


def progress(msg):
    print(f"library_closed_loop: {msg}", file=sys.stderr, flush=True)


def build_tree(name, header, work, jobs):
    """Configures and builds rtc_sim_loop against header; returns the executable."""
    b = os.path.join(work, name)
    cfg = ["cmake", "-S", TOP, "-B", b, "-G", "Ninja", "-DCMAKE_BUILD_TYPE=RelWithDebInfo",
           f"-DCOSMOS_GAITLIB_HEADER={os.path.abspath(header)}"]
    if shutil.which("ccache"):
        cfg += ["-DCMAKE_C_COMPILER_LAUNCHER=ccache", "-DCMAKE_CXX_COMPILER_LAUNCHER=ccache"]
    for cmd in (cfg, ["cmake", "--build", b, "-j", str(jobs), "--target", "rtc_sim_loop"]):
        r = subprocess.run(cmd, capture_output=True, text=True)
        if r.returncode != 0:
            tail = (r.stdout + r.stderr).strip().splitlines()[-3:]
            fail(f"{name}: {' '.join(cmd[:2])} failed: {' / '.join(tail)}")
    return os.path.join(b, "sim_bridge", "inproc", "rtc_sim_loop")


def run(cmd, args):
    """cmd: rtc_sim_loop and the library's --set arguments."""
    r = subprocess.run(cmd + args, capture_output=True, text=True)
    if r.returncode != 0:
        fail(f"{' '.join(cmd)} {' '.join(args)} exited {r.returncode}: {r.stderr.strip()[:200]}")
    return r.stdout


def num(pattern, text):
    m = re.search(pattern, text)
    return float(m.group(1)) if m else None


def case1(cmd):
    out = run(cmd, ["--case1", "--estimator"])
    fell = "FELL" in out
    line = next((l for l in out.splitlines() if l.startswith("plateau vs gait")), "")
    ok = "(ok," in line and not fell
    r = {"fell": fell, "compared": ok}
    if ok:
        r.update({
            "plateau_vx_mean_mps": num(r"plateau vx mean ([-0-9.]+)", line),
            "rms_cog_vx_mps": num(r"CoG vx ([0-9.]+)", line),
            "rms_cog_z_m": num(r"CoG z ([0-9.]+)", line),
            "rms_knee_qd_radps": num(r"knee qd ([0-9.]+)", line),
            "rms_knee_tau_nm": num(r"knee tau ([0-9.]+)", line),
            "gait_step_time_s": num(r"step time gait ([0-9.]+)", line),
            "step_time_left_s": num(r"left ([0-9.]+)", line),
            "step_time_right_s": num(r"right ([0-9.]+)", line),
        })
        r["plateau_error_mps"] = abs(r["plateau_vx_mean_mps"] - 1.0)
    r["estimator_rmse_mps"] = num(r"rms ([0-9.]+) max", out)
    return r


def slope(cmd):
    out = run(cmd, ["--stand", "1", "--step", "2", "--walk", "17", "--v", "0.2", "--slope", "5",
                    "--estimator"])
    walk = next((l for l in out.splitlines() if l.startswith("walk")), "")
    return {"fell": "FELL" in walk or not walk, "vx_mean_mps": num(r"vx_mean=([-+0-9.]+)", walk)}


def survived_share(cmd, axis, impulse, times):
    """Share of the push times at which the walk survives the impulse."""
    ok = 0
    for t in times:
        out = run(cmd, ["--walk05", "--estimator", f"--push-{axis}", f"{impulse / PUSH_S:.4f}",
                        "--push-at", f"{t}"])
        ok += "FELL" not in out
    return ok / len(times)


def largest_push(cmd, axis, hi, iters, times):
    """Bisection on [0, hi] N s for the largest impulse survived at half the push times or
    more (at all of them when there is one), and the bracket."""
    shares = {}

    def survives(x):
        shares[x] = survived_share(cmd, axis, x, times)
        return shares[x] >= 0.5 if len(times) > 1 else shares[x] == 1.0

    n = len(times)
    if survives(hi):
        return {"largest_survived_ns": hi, "bracket_ns": [hi, None], "runs": n, "push_times_s": times,
                "share_survived": {f"{hi:g}": shares[hi]}}
    # Survival need not be monotonic in the impulse: push_sweep's bisection also re-checks
    # 25, 50 and 75 % of the result.
    lo, hi, trials, check = push_sweep.bisect_largest(lambda x, _tag: survives(x), hi, iters)
    mono = all(ok for _, ok in check) if lo > 0 else None
    return {"largest_survived_ns": lo, "bracket_ns": [lo, hi], "runs": n * (1 + len(trials) + len(check)),
            "fractions_survived": mono, "push_times_s": times,
            "share_survived": {f"{x:g}": s for x, s in sorted(shares.items())}}


def fmt(v, spec=".3f"):
    return "—" if v is None else format(v, spec)


def table(results):
    k = max((len(r.get("push_x", {}).get("push_times_s", [0])) for r in results.values()), default=1)
    when = "at 10 s" if k == 1 else f"at half or more of {k} push times over a stride"
    L = ["| library | Case 1 | plateau error (m/s) | rms sim − gait: CoG vx (m/s), CoG z (m), knee q̇ "
         "(rad/s), knee τ (N·m) | steps L / R vs gait (s) | 5° slope at 0.2 m/s | largest push "
         f"survived at 0.5 m/s {when}, forward / sideways (N·s) |", "|---|---|---|---|---|---|---|"]
    for name, r in results.items():
        c, s, px, py = r["case1"], r["slope"], r["push_x"], r["push_y"]
        if c["compared"]:
            c1 = "walks"
            err = fmt(c["plateau_error_mps"])
            rms = ", ".join([fmt(c["rms_cog_vx_mps"]), fmt(c["rms_cog_z_m"], ".4f"),
                             fmt(c["rms_knee_qd_radps"], ".2f"), fmt(c["rms_knee_tau_nm"], ".2f")])
            st = f"{fmt(c['step_time_left_s'])} / {fmt(c['step_time_right_s'])} vs {fmt(c['gait_step_time_s'], '.4f')}"
        else:
            c1, err, rms, st = ("falls" if c["fell"] else "no plateau window"), "—", "—", "—"
        sl = "falls" if s["fell"] else f"walks ({fmt(s['vx_mean_mps'])} m/s mean)"
        def push(p):
            flag = "" if p.get("fractions_survived") in (True, None) else " (a smaller one falls)"
            return f"{p['largest_survived_ns']:.1f}{flag}"
        pushes = f"{push(px)} / {push(py)}"
        label = name + (f" ({', '.join(r['set'])})" if r.get("set") else "")
        L.append(f"| {label} | {c1} | {err} | {rms} | {st} | {sl} | {pushes} |")
    return L


class Parser(argparse.ArgumentParser):
    def error(self, message):  # one line and exit 2, as every boundary here
        fail(f"{message} (see --help)")


def main():
    ap = Parser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--lib", action="append", default=[], help="NAME=HEADER (cosmos_gaitlib.h)")
    ap.add_argument("--exe", action="append", default=[], help="NAME=RTC_SIM_LOOP, already built")
    ap.add_argument("--set", action="append", default=[], dest="sets",
                    help="NAME:PARAM=VALUE, a controller parameter for library NAME's runs")
    ap.add_argument("--work", help="folder for the build trees (with --lib)")
    ap.add_argument("--out", required=True, help="result JSON (FILE.md beside it: the table)")
    ap.add_argument("--iters", type=int, default=6, help="bisection steps per push axis")
    ap.add_argument("--max-impulse", type=float, default=30.0, help="bisection's upper end, N s")
    ap.add_argument("--push-times", type=int, default=1,
                    help="push times per impulse: 1 = at 10 s; K > 1 = K spread over a stride from "
                         "10 s, an impulse counting as survived at half of them or more")
    ap.add_argument("--jobs", type=int, default=2)
    a = ap.parse_args()
    libs = []  # (name, header or None, exe or None)
    for e in a.exe + a.lib:
        is_exe = len(libs) < len(a.exe)
        name, sep, path = e.partition("=")
        if not sep or not re.fullmatch(r"[A-Za-z0-9_.-]+", name):
            fail(f"--{'exe' if is_exe else 'lib'} wants NAME=PATH with NAME of letters, digits, _ . -: '{e}'")
        if is_exe and not (os.path.isfile(path) and os.access(path, os.X_OK)):
            fail(f"--exe {name}: '{path}' is not an executable")
        if not is_exe and (os.path.basename(path) != "cosmos_gaitlib.h" or not os.path.isfile(path)):
            fail(f"--lib {name}: '{path}' is not an existing cosmos_gaitlib.h")
        libs.append((name, None if is_exe else path, path if is_exe else None))
    if not libs:
        fail("name at least one library (--lib or --exe)")
    if a.lib and not a.work:
        fail("--lib needs --work DIR for its build trees")
    if len({n for n, _, _ in libs}) != len(libs):
        fail("library names must differ")
    if not (1 <= a.iters <= 20) or not (a.max_impulse > 0) or not (1 <= a.push_times <= 32):
        fail("--iters must be in 1..20, --max-impulse positive and --push-times in 1..32")
    sets = {n: [] for n, _, _ in libs}
    for e in a.sets:
        name, sep, kv = e.partition(":")
        if not sep or name not in sets or not re.fullmatch(r"[A-Za-z_][A-Za-z0-9_]*=[-+0-9.eE]+", kv):
            fail(f"--set wants NAME:PARAM=NUMBER with NAME a library named by --lib or --exe: '{e}'")
        sets[name].append(kv)
    results, built = {}, {}
    for i, (name, hdr, exe) in enumerate(libs):
        if hdr and os.path.abspath(hdr) in built:
            exe = built[os.path.abspath(hdr)]
        elif hdr:
            progress(f"[{i + 1}/{len(libs)} {name}] building rtc_sim_loop against {hdr}")
            exe = built[os.path.abspath(hdr)] = build_tree(name, hdr, a.work, a.jobs)
        progress(f"[{i + 1}/{len(libs)} {name}] Case 1, 5 deg slope")
        cmd = [exe] + [arg for kv in sets[name] for arg in ("--set", kv)]
        r = {"header": os.path.abspath(hdr) if hdr else None, "exe": os.path.abspath(exe),
             "set": sets[name],
             "case1": case1(cmd), "slope": slope(cmd)}
        for axis in ("x", "y"):
            progress(f"[{i + 1}/{len(libs)} {name}] push bisection along {axis}")
            r[f"push_{axis}"] = largest_push(cmd, axis, a.max_impulse, a.iters, push_times(a.push_times))
        results[name] = r
        progress(f"[{i + 1}/{len(libs)} {name}] done: " + table({name: r})[-1])
    doc = {"tool": "tools/scenario/library_closed_loop.py",
           "definitions": {
               "case1": "rtc_sim_loop --case1 --estimator: plateau_error = |mean CoG vx over the "
                        "compared plateau steps - 1 m/s|; rms_* over 4 plateau steps against the "
                        "gait the controller looks up (gait_compare.hpp)",
               "slope": "rtc_sim_loop --stand 1 --step 2 --walk 17 --v 0.2 --slope 5 --estimator",
               "push": "rtc_sim_loop --walk05 --estimator --push-x/-y F for 0.1 s at each of "
                       "push_times_s (scenario time); impulse = 0.1 F; survived: at half the push "
                       "times or more (all, with one); bisection on [0, max_impulse]; "
                       "fractions_survived: 25, 50 and 75 % of the result survived too; "
                       "share_survived: per impulse tried, the share of push times survived"},
           "iters": a.iters, "max_impulse_ns": a.max_impulse, "push_times": a.push_times,
           "libraries": results}
    for path, text in ((a.out, json.dumps(doc, indent=1) + "\n"),
                       (os.path.splitext(a.out)[0] + ".md", "\n".join(table(results)) + "\n")):
        os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
        try:
            atomic_file.write_text(path, text)
        except OSError as e:
            fail(f"cannot write {path}: {e}")
    print("\n".join(table(results)))


if __name__ == "__main__":
    main()
