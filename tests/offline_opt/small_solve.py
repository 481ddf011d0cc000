"""Shared by the check_*.py tests: one offline_opt solve of a small config, in a folder."""
import json
import os
import subprocess
import sys


def load(cfg_path):
    """The config, without its header output and the accuracy check (not what is tested)."""
    with open(cfg_path) as f:
        cfg = json.load(f)
    cfg.pop("header_out", None)
    cfg["accuracy_check"] = False
    return cfg


def solve(exe, cfg, out):
    """Writes cfg to out/config.json and solves it; exits with offline_opt's error line."""
    os.makedirs(out, exist_ok=True)
    path = os.path.join(out, "config.json")
    with open(path, "w") as f:
        json.dump(cfg, f)
    r = subprocess.run([exe, path, "--out", out], capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit(f"offline_opt exited {r.returncode}: {r.stderr.strip()[-300:]}")
