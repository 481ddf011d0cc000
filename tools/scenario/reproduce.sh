#!/usr/bin/env bash
# Re-runs every scenario reported in docs/results.md and regenerates it.
#   tools/scenario/reproduce.sh [BUILD_DIR]   (about 10 min on 2 cores; the two paper cases render video)
set -uo pipefail
top="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
build="${1:-$top/build}"
run() { /usr/bin/python3 "$top/tools/scenario/run_scenario.py" "$@" --build "$build" --quiet; }
cd "$top"
run scenarios/level_walk.json --out out/level_walk
run scenarios/slope_walk.json --out out/slope_walk
run scenarios/ci_level_short.json --out out/ci_level_short --no-video
extra=()
for f in scenarios/beyond/*.json; do
  n="$(basename "$f" .json)"
  run "$f" --out "out/beyond/$n" --no-video --no-figures
  extra+=(--extra "$n=out/beyond/$n")
done
for ax in x y; do
  /usr/bin/python3 tools/scenario/push_sweep.py scenarios/ci_level_short.json --axis $ax --out out/push \
    --t 8 --iters 5 --max-n $([ $ax = x ] && echo 400 || echo 300) --build "$build"
done
/usr/bin/python3 tools/scenario/results_md.py --level out/level_walk --slope out/slope_walk \
  --extra ci_level_short=out/ci_level_short "${extra[@]}" \
  --push out/push/push_x.json --push out/push/push_y.json --out docs/results.md
