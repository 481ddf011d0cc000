#!/usr/bin/env bash
# Every test: setup (Debian packages), configure, build, then ctest.
#   scripts/test.sh [-- CTEST_ARGS...]     e.g. scripts/test.sh -- -R help
# ctest's own arguments follow "--", so a mistyped option of this script is refused (exit 2)
# before the build starts instead of reaching ctest after it.
set -euo pipefail
case "${1:-}" in
  "") ;;
  -h|--help) echo "usage: scripts/test.sh [-- CTEST_ARGS...]   (build, then ctest in ./build or \$COSMOS_BUILD)"
             exit 0 ;;
  --) shift ;;
  -*) echo "test: unknown option '$1' (see --help)" >&2; exit 2 ;;
  *) echo "test: unexpected argument '$1' (ctest's arguments follow '--'; see --help)" >&2; exit 2 ;;
esac
top="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${COSMOS_BUILD:-$top/build}"
"$top/scripts/build.sh"
cd "$build"
ctest -j "$(nproc)" --output-on-failure --timeout 900 "$@"
