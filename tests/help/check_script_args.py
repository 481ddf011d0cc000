#!/usr/bin/python3
"""The argument forms of scripts/{build,test,main,setup}.sh: each refused form exits 2 with
one stderr line before anything runs; each accepted form gets past the parsing, which shows
as reaching a stub (check_help.stub_env: apt-get, sudo, cmake... exit 97), so nothing is
installed or built.

usage: /usr/bin/python3 tests/help/check_script_args.py SOURCE_DIR
Exit 0 all pass, 1 otherwise.
"""
import os
import subprocess
import sys
import tempfile

from check_help import STUB_RC, stub_env

# (script, arguments, expected exit); LIST is the committed package list.
CASES = (
    ("build.sh", ["extra"], 2),
    ("build.sh", [], STUB_RC),
    ("test.sh", ["-R", "help"], 2),
    ("test.sh", ["help"], 2),
    ("test.sh", ["--", "-R", "help"], STUB_RC),
    ("main.sh", ["a.json", "out", "third"], 2),
    ("main.sh", ["--", "a.json", "out"], STUB_RC),
    ("main.sh", [], STUB_RC),
    ("setup.sh", ["LIST", "second"], 2),
    ("setup.sh", ["no-such-package-list.txt"], 2),
    ("setup.sh", ["--", "LIST"], STUB_RC),
)


def main(argv):
    if len(argv) > 1 and argv[1] in ("-h", "--help"):
        print(__doc__)
        return 0
    if len(argv) != 2:
        print(__doc__, file=sys.stderr)
        return 2
    top = argv[1]
    package_list = os.path.join(top, "scripts", "debian-packages.txt")
    bad = 0
    with tempfile.TemporaryDirectory(prefix="check_script_args.") as scratch:
        env = stub_env(scratch)
        for script, args, want in CASES:
            args = [package_list if a == "LIST" else a for a in args]
            r = subprocess.run([os.path.join(top, "scripts", script)] + args, env=env,
                               capture_output=True, text=True, timeout=30,
                               stdin=subprocess.DEVNULL)
            lines = [l for l in r.stderr.splitlines() if l.strip()]
            ok = r.returncode == want and (want != 2 or len(lines) == 1)
            bad += not ok
            print("%-4s scripts/%s %s: exit %d (want %d), stderr %r"
                  % ("ok" if ok else "FAIL", script, " ".join(args), r.returncode, want,
                     r.stderr.strip()[:160]))
    print("check_script_args: %d cases, %d failed" % (len(CASES), bad))
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
