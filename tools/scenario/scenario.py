#!/usr/bin/python3
"""Scenario files (JSON): loading and validation.

Every key is checked before anything starts: an unknown key or an invalid value raises
ScenarioError with one line that names the key.
"""
import json
import math

REQUIRED = ("duration_s", "velocity_profile")
DEFAULTS = {
    "name": "",
    "description": "",
    "slope_deg": 0.0,
    "mass_scale": 1.0,
    "pushes": [],
    "sensor_noise": {"gyro_std": 0.0, "accel_std": 0.0, "encoder_std": 0.0},
    "latency_ms": 0.0,
    "seed": 1,
    "stand_s": 1.0,
    "pass": {},
}
PASS_KEYS = {
    "no_fall": bool,
    "max_plateau_speed_error_mps": float,
    "com_z_band_m": list,
    "max_slope_fit_residual_m": float,
    "max_slope_rate_error_frac": float,
}
NOISE_KEYS = ("gyro_std", "accel_std", "encoder_std")


# Messages quote the file's keys and the path: control characters would break the line.
_ONE_LINE = {c: "?" for c in list(range(32)) + [127]}


class ScenarioError(Exception):
    def __init__(self, msg):
        super().__init__(str(msg).translate(_ONE_LINE))


def _short(v):
    r = repr(v)
    return r if len(r) <= 80 else r[:77] + "..."


def _num(name, v, lo=-math.inf, hi=math.inf):
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        raise ScenarioError(f"{name}: expected a finite number, got {_short(v)}")
    try:
        finite = math.isfinite(v)  # an int beyond a double's range cannot be converted
    except OverflowError:
        finite = False
    if not finite:
        raise ScenarioError(f"{name}: expected a finite number, got {_short(v)}")
    if not (lo <= v <= hi):
        raise ScenarioError(f"{name}: {v} is outside [{lo}, {hi}]")
    return float(v)


def validate(raw, where="scenario"):
    if not isinstance(raw, dict):
        raise ScenarioError(f"{where}: the top level must be a JSON object")
    allowed = set(REQUIRED) | set(DEFAULTS)
    for k in raw:
        if k not in allowed:
            raise ScenarioError(f"{where}: unknown key '{k}' (allowed: {', '.join(sorted(allowed))})")
    for k in REQUIRED:
        if k not in raw:
            raise ScenarioError(f"{where}: missing required key '{k}'")
    s = dict(DEFAULTS)
    s.update(raw)
    s["duration_s"] = _num("duration_s", s["duration_s"], 0.1, 600)
    prof = s["velocity_profile"]
    if not isinstance(prof, list) or not prof:
        raise ScenarioError("velocity_profile: expected a non-empty list of [t_s, v_mps]")
    last_t = -math.inf
    out = []
    for i, p in enumerate(prof):
        if not isinstance(p, list) or len(p) != 2:
            raise ScenarioError(f"velocity_profile[{i}]: expected [t_s, v_mps], got {_short(p)}")
        t = _num(f"velocity_profile[{i}][0]", p[0], 0, s["duration_s"])
        v = _num(f"velocity_profile[{i}][1]", p[1], -0.5, 1.5)
        if t <= last_t:
            raise ScenarioError(f"velocity_profile[{i}]: times must increase ({t} after {last_t})")
        last_t = t
        out.append([t, v])
    s["velocity_profile"] = out
    s["slope_deg"] = _num("slope_deg", s["slope_deg"], -15, 15)
    s["mass_scale"] = _num("mass_scale", s["mass_scale"], 0.5, 2.0)
    s["latency_ms"] = _num("latency_ms", s["latency_ms"], 0, 100)
    s["stand_s"] = _num("stand_s", s["stand_s"], 0, 60)
    if (isinstance(s["seed"], bool) or not isinstance(s["seed"], int)
            or not 0 <= s["seed"] <= 2 ** 31 - 1):  # sim_bridge's --seed range
        raise ScenarioError(f"seed: expected an integer in [0, 2147483647], got {_short(s['seed'])}")
    noise = s["sensor_noise"]
    if not isinstance(noise, dict):
        raise ScenarioError("sensor_noise: expected an object with gyro_std, accel_std, encoder_std")
    for k in noise:
        if k not in NOISE_KEYS:
            raise ScenarioError(f"sensor_noise: unknown key '{k}' (allowed: {', '.join(NOISE_KEYS)})")
    s["sensor_noise"] = {k: _num(f"sensor_noise.{k}", noise.get(k, 0.0), 0, 10) for k in NOISE_KEYS}
    if not isinstance(s["pushes"], list):
        raise ScenarioError("pushes: expected a list")
    pushes = []
    for i, p in enumerate(s["pushes"]):
        if not isinstance(p, dict):
            raise ScenarioError(f"pushes[{i}]: expected an object")
        for k in p:
            if k not in ("t_s", "force_n", "duration_s"):
                raise ScenarioError(f"pushes[{i}]: unknown key '{k}' (allowed: duration_s, force_n, t_s)")
        for k in ("t_s", "force_n", "duration_s"):
            if k not in p:
                raise ScenarioError(f"pushes[{i}]: missing key '{k}'")
        f = p["force_n"]
        if not isinstance(f, list) or len(f) != 3:
            raise ScenarioError(f"pushes[{i}].force_n: expected [fx, fy, fz]")
        pushes.append({
            "t_s": _num(f"pushes[{i}].t_s", p["t_s"], 0, s["duration_s"]),
            "force_n": [_num(f"pushes[{i}].force_n[{j}]", f[j], -2000, 2000) for j in range(3)],
            "duration_s": _num(f"pushes[{i}].duration_s", p["duration_s"], 0.001, 10),
        })
    s["pushes"] = pushes
    if not isinstance(s["pass"], dict):
        raise ScenarioError("pass: expected an object")
    for k, v in s["pass"].items():
        if k not in PASS_KEYS:
            raise ScenarioError(f"pass: unknown criterion '{k}' (allowed: {', '.join(sorted(PASS_KEYS))})")
        if PASS_KEYS[k] is float:
            _num(f"pass.{k}", v, 0, 10)
        elif PASS_KEYS[k] is bool and not isinstance(v, bool):
            raise ScenarioError(f"pass.{k}: expected true or false, got {_short(v)}")
        elif PASS_KEYS[k] is list:
            if not (isinstance(v, list) and len(v) == 2):
                raise ScenarioError(f"pass.{k}: expected [low, high] with low < high")
            lo, hi = (_num(f"pass.{k}[{j}]", v[j], -1, 1) for j in range(2))
            if not lo < hi:
                raise ScenarioError(f"pass.{k}: expected [low, high] with low < high")
    for k in ("name", "description"):
        if not isinstance(s[k], str):
            raise ScenarioError(f"{k}: expected a string, got {_short(s[k])}")
    return s


def load(path):
    try:
        with open(path, "r", encoding="utf-8") as f:
            raw = json.load(f)
    except FileNotFoundError:
        raise ScenarioError(f"{path}: no such file")
    except IsADirectoryError:
        raise ScenarioError(f"{path}: is a directory, not a scenario file")
    except UnicodeDecodeError as e:
        raise ScenarioError(f"{path}: not UTF-8 text (byte {e.start})")
    except OSError as e:
        raise ScenarioError(f"{path}: cannot read: {e.strerror}")
    except json.JSONDecodeError as e:
        raise ScenarioError(f"{path}: not valid JSON: {e.msg} at line {e.lineno} column {e.colno}")
    except RecursionError:
        raise ScenarioError(f"{path}: not a scenario: JSON nested too deeply")
    except ValueError as e:  # e.g. an integer literal longer than Python converts
        raise ScenarioError(f"{path}: not valid JSON: {e}")
    return validate(raw, where=path)


def velocity_at(profile, t):
    """Piecewise-linear velocity reference; constant before the first and after the last point."""
    if t <= profile[0][0]:
        return profile[0][1]
    for (t0, v0), (t1, v1) in zip(profile, profile[1:]):
        if t <= t1:
            return v0 + (v1 - v0) * (t - t0) / (t1 - t0)
    return profile[-1][1]


def module_main(path, what, importer="run_scenario.py"):
    """The `python3 MODULE.py` entry of the runner's modules: --help says what the module
    is for and exits 0; anything else exits 2."""
    import os
    import sys
    usage = ("usage: %s is a module of the scenario runner, not a program: %s "
             "imports it (%s). See /usr/bin/python3 tools/scenario/%s --help."
             % (os.path.basename(path), importer, what, importer))
    if sys.argv[1:] in (["--help"], ["-h"]):
        print(usage)
        return 0
    print(usage, file=sys.stderr)
    return 2


def main(argv):
    """Validates scenario files: one line per file, OK or the first error."""
    usage = "usage: /usr/bin/python3 tools/scenario/scenario.py SCENARIO.json...   (validate only)"
    if len(argv) >= 2 and argv[1] in ("-h", "--help"):
        print(usage)
        return 0
    if len(argv) < 2:
        print(usage, file=sys.stderr)
        return 2
    bad = 0
    for path in argv[1:]:
        try:
            load(path)
            print("%s: OK" % path)
        except ScenarioError as e:
            print(str(e), file=sys.stderr)
            bad = 1
    return bad


if __name__ == "__main__":
    import sys
    sys.exit(main(sys.argv))
