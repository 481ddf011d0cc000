#!/usr/bin/env bash
# Every test: setup (Debian packages), configure, build, then ctest.
set -euo pipefail
top="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${COSMOS_BUILD:-$top/build}"
"$top/scripts/build.sh"
cd "$build"
ctest -j "$(nproc)" --output-on-failure --timeout 900 "$@"
