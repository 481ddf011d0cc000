#!/usr/bin/env bash
# Setup (Debian packages), configure and build into ./build (or $COSMOS_BUILD).
set -euo pipefail
# It takes no arguments: anything else is a usage error (exit 2) before anything runs.
for a in "$@"; do
  case "$a" in
    -h|--help) echo "usage: scripts/build.sh   (setup, configure and build into ./build or \$COSMOS_BUILD)"
               exit 0 ;;
    -*) echo "build: unknown option '$a' (see --help)" >&2; exit 2 ;;
    *) echo "build: unexpected argument '$a' (see --help)" >&2; exit 2 ;;
  esac
done
top="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${COSMOS_BUILD:-$top/build}"
"$top/scripts/setup.sh"
cmake -S "$top" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo
cmake --build "$build" -j "$(nproc)"
