#!/usr/bin/python3
"""`--help` on every program and script outside offline_opt/: exit 0 and "usage" on stdout.
With --bad-flag: an unknown flag instead, on the PROGRAMs and scripts/*.sh, which must exit
2 with one line on stderr (a usage error), nothing run. The scripts run with stub apt-get,
sudo, dpkg-query, cmake, ctest and ninja first on PATH (each exits 97) and a scratch
COSMOS_BUILD, so one that let the flag through fails fast without installing or building.
(The other scripts are left out: they are Python/argparse tools, checked by their own tests.)

usage: /usr/bin/python3 tests/help/check_help.py [--bad-flag] SOURCE_DIR PROGRAM...
PROGRAMs are the built binaries (CMake passes them); the scripts are found here, run by
their own shebang line: tools/scenario/*.py|*.sh, rt_control/estimator/bench/*.py|*.sh,
scripts/*.sh, tests/consumer/run.sh. Exit 0 all pass, 1 otherwise.
"""
import glob
import os
import subprocess
import sys
import tempfile

SCRIPTS = ("tools/scenario/*.py", "tools/scenario/*.sh", "rt_control/estimator/bench/*.py",
           "rt_control/estimator/bench/*.sh", "scripts/*.sh", "tests/consumer/run.sh")


BAD_FLAG = "--no-such-flag-x"
# What scripts/*.sh would reach first if they ran: stubbed in --bad-flag mode.
STUBBED = ("apt-get", "sudo", "dpkg-query", "cmake", "ctest", "ninja")
STUB_RC = 97


def stub_env(scratch):
    """The environment for a script that must refuse its arguments before running anything."""
    stubs = os.path.join(scratch, "bin")
    os.makedirs(stubs)
    for name in STUBBED:
        path = os.path.join(stubs, name)
        with open(path, "w") as f:
            f.write("#!/bin/sh\necho \"check_help: stub %s reached\" >&2\nexit %d\n" % (name, STUB_RC))
        os.chmod(path, 0o755)
    env = dict(os.environ, PATH=stubs + os.pathsep + os.environ.get("PATH", ""),
               COSMOS_BUILD=os.path.join(scratch, "build"))
    return env


def check(p, bad_flag, env=None):
    """(ok, why) for one program."""
    args = [p, BAD_FLAG] if bad_flag else [p, "--help"]
    try:
        r = subprocess.run(args, capture_output=True, text=True, timeout=30,
                           stdin=subprocess.DEVNULL, env=env)
    except (OSError, subprocess.TimeoutExpired) as e:
        return False, str(e)
    if bad_flag:
        lines = [l for l in r.stderr.splitlines() if l.strip()]
        ok = r.returncode == 2 and len(lines) == 1
        return ok, "exit %d, stderr %r" % (r.returncode, r.stderr.strip()[:160])
    ok = r.returncode == 0 and "usage" in r.stdout.lower()
    return ok, "exit %d, %s" % (r.returncode, "usage on stdout" if "usage" in r.stdout.lower()
                                 else "no usage on stdout")


def main(argv):
    if len(argv) > 1 and argv[1] in ("-h", "--help"):
        print(__doc__)
        return 0
    bad_flag = len(argv) > 1 and argv[1] == "--bad-flag"
    if bad_flag:
        argv = argv[:1] + argv[2:]
    if len(argv) < 3:
        print(__doc__, file=sys.stderr)
        return 2
    top = argv[1]
    progs = list(argv[2:])
    for pat in ("scripts/*.sh",) if bad_flag else SCRIPTS:
        progs += sorted(glob.glob(os.path.join(top, pat)))
    scratch = tempfile.TemporaryDirectory(prefix="check_help.")
    env = stub_env(scratch.name) if bad_flag else None
    bad = []
    for p in progs:
        name = os.path.relpath(p, top) if p.startswith(top) else os.path.basename(p)
        ok, why = check(p, bad_flag, env)
        print("%-4s %-50s %s" % ("ok" if ok else "FAIL", name, why))
        if not ok:
            bad.append(name)
    print("check_help: %d programs and scripts, %d failed%s"
          % (len(progs), len(bad), (": " + " ".join(bad)) if bad else ""))
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
