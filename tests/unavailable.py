#!/usr/bin/python3
"""The body of a ctest whose tool is missing on this machine (cosmos_unavailable_test in
tests/CMakeLists.txt): prints REASON and exits with CODE (1 fails the test loudly, 77 skips
it where the test's SKIP_RETURN_CODE is 77). Run with an argv, never through a shell.

usage: /usr/bin/python3 tests/unavailable.py CODE REASON
"""
import sys

if __name__ == "__main__":
    if sys.argv[1:] in (["-h"], ["--help"]):
        print(__doc__)
        sys.exit(0)
    if len(sys.argv) != 3 or not sys.argv[1].isdigit():
        print(__doc__, file=sys.stderr)
        sys.exit(2)
    print(sys.argv[2])
    sys.exit(int(sys.argv[1]))
