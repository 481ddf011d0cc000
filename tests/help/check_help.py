#!/usr/bin/python3
"""`--help` on every program and script outside offline_opt/: exit 0 and "usage" on stdout.

usage: /usr/bin/python3 tests/help/check_help.py SOURCE_DIR PROGRAM...
PROGRAMs are the built binaries (CMake passes them); the scripts are found here, run by
their own shebang line: tools/scenario/*.py|*.sh, rt_control/estimator/bench/*.py|*.sh,
scripts/*.sh, tests/consumer/run.sh. Exit 0 all pass, 1 otherwise.
"""
import glob
import os
import subprocess
import sys

SCRIPTS = ("tools/scenario/*.py", "tools/scenario/*.sh", "rt_control/estimator/bench/*.py",
           "rt_control/estimator/bench/*.sh", "scripts/*.sh", "tests/consumer/run.sh")


def main(argv):
    if len(argv) > 1 and argv[1] in ("-h", "--help"):
        print(__doc__)
        return 0
    if len(argv) < 3:
        print(__doc__, file=sys.stderr)
        return 2
    top = argv[1]
    progs = list(argv[2:])
    for pat in SCRIPTS:
        progs += sorted(glob.glob(os.path.join(top, pat)))
    bad = []
    for p in progs:
        name = os.path.relpath(p, top) if p.startswith(top) else os.path.basename(p)
        try:
            r = subprocess.run([p, "--help"], capture_output=True, text=True, timeout=30,
                               stdin=subprocess.DEVNULL)
            ok = r.returncode == 0 and "usage" in r.stdout.lower()
            why = "exit %d, %s" % (r.returncode, "usage on stdout" if "usage" in r.stdout.lower()
                                    else "no usage on stdout")
        except (OSError, subprocess.TimeoutExpired) as e:
            ok, why = False, str(e)
        print("%-4s %-50s %s" % ("ok" if ok else "FAIL", name, why))
        if not ok:
            bad.append(name)
    print("check_help: %d programs and scripts, %d failed%s"
          % (len(progs), len(bad), (": " + " ".join(bad)) if bad else ""))
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
