#!/usr/bin/env bash
# Every test: setup (Debian packages), configure, build, then ctest.
set -euo pipefail
if [ "${1:-}" = "--help" ] || [ "${1:-}" = "-h" ]; then
  echo "usage: scripts/test.sh [CTEST_ARGS...]   (build, then ctest in ./build or \$COSMOS_BUILD)"
  exit 0
fi
top="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${COSMOS_BUILD:-$top/build}"
"$top/scripts/build.sh"
cd "$build"
ctest -j "$(nproc)" --output-on-failure --timeout 900 "$@"
