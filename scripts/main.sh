#!/usr/bin/env bash
# The main job: setup, build, then run the paper's Case 1 (scenarios/level_walk.json: 20 s
# level walking, 0 -> 1 m/s -> 0) through the scenario runner: sim_bridge + rt_control +
# the LCM logger as separate processes over LCM multicast, lockstep, headless MP4.
# It prints where the video, figures, summary and LCM log are.
#   scripts/main.sh [--] [SCENARIO.json] [OUT_DIR]
# Exit: 0 when the run completed (the pass/fail verdict of the scenario's criteria is
# printed loudly either way), non-zero when the run itself broke.
set -euo pipefail
# An option other than --help, or a third argument, is a usage error (exit 2) before anything
# runs; "--" ends the options, for a path that starts with '-'.
pos=()
opts=1
for a in "$@"; do
  if [ "$opts" -eq 1 ]; then
    case "$a" in
      -h|--help) echo "usage: scripts/main.sh [--] [SCENARIO.json] [OUT_DIR]   (default scenarios/level_walk.json, out/<name>)"
                 exit 0 ;;
      --) opts=0; continue ;;
      -*) echo "main: unknown option '$a' (see --help)" >&2; exit 2 ;;
    esac
  fi
  pos+=("$a")
done
if [ "${#pos[@]}" -gt 2 ]; then
  echo "main: unexpected argument '${pos[2]}' (see --help)" >&2
  exit 2
fi
top="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${COSMOS_BUILD:-$top/build}"
scen="${pos[0]:-$top/scenarios/level_walk.json}"
out="${pos[1]:-$top/out/$(basename "$scen" .json)}"
"$top/scripts/build.sh"
rc=0
/usr/bin/python3 "$top/tools/scenario/run_scenario.py" "$scen" --out "$out" --build "$build" || rc=$?
echo
if [ "$rc" -eq 0 ]; then
  echo "main: $(basename "$scen"): PASSES its criteria"
elif [ "$rc" -eq 1 ]; then
  echo "main: $(basename "$scen"): run complete but it FAILS its pass criteria (listed above;"
  echo "main: docs/results.md says which paper claims are reproduced)"
else
  echo "main: the run broke (exit $rc): see the logs in $out" >&2
  exit "$rc"
fi
echo "main: video:   $out/run.mp4"
echo "main: figures: $(ls "$out"/fig*.png | tr '\n' ' ')"
echo "main: summary: $out/summary.json   LCM log: $out/run.lcmlog (lcm-logplayer, lcm-spy)"
