#!/usr/bin/env bash
# The main job: setup, build, then run the current headline scenario headless and
# say where its outputs are. Today: the simulated Cosmos standing for 5 s under a joint
# PD hold (sim_bridge + pd_hold, separate processes over LCM multicast, lockstep),
# rendered to MP4. Later issues make it the paper's level-walking scenario.
set -euo pipefail
top="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${COSMOS_BUILD:-$top/build}"
out="${1:-$top/out/stand}"
"$top/scripts/build.sh"
mkdir -p "$out"

url="udpm://239.255.76.67:7667?ttl=0"
prefix="MAIN_"
"$build/sim_bridge/pd_hold" --lcm-url "$url" --prefix "$prefix" &
hold=$!
trap 'kill $hold 2>/dev/null || true' EXIT
"$build/sim_bridge/sim_bridge" --lcm-url "$url" --prefix "$prefix" --duration 5 \
  --video "$out/stand.mp4" --summary "$out/summary.json"
echo
echo "main: outputs in $out:"
ls -l "$out"
