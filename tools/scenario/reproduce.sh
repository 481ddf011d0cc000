#!/usr/bin/env bash
# Re-runs every scenario reported in docs/results.md and regenerates it.
#   nice -n 10 tools/scenario/reproduce.sh [BUILD_DIR]
# About 80-100 min on the shared 2 cores (the push sweeps are ~150 runs, the optimiser's solves
# 1-5 min); the two paper cases render video. The real-time runs put sim_bridge, rt_control
# and the logger under SCHED_FIFO (the runner does it; nice does not apply to them) and take
# their duration in wall time.
set -uo pipefail
if [ "${1:-}" = "--help" ] || [ "${1:-}" = "-h" ]; then
  echo "usage: tools/scenario/reproduce.sh [BUILD_DIR]   (re-runs docs/results.md's scenarios and solves, ~80-100 min)"
  exit 0
fi
top="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
build="${1:-$top/build}"
run() { /usr/bin/python3 "$top/tools/scenario/run_scenario.py" "$@" --build "$build" --quiet; }
cd "$top"
run scenarios/level_walk.json --out out/level_walk
run scenarios/slope_walk.json --out out/slope_walk
run scenarios/ci_level_short.json --out out/ci_level_short --no-video
extra=()
for f in scenarios/variants/*.json; do
  n="$(basename "$f" .json)"
  figs=--no-figures
  [ "$n" = walk05_base ] && figs=  # its Fig. 13-15 stand in while Case 1 falls
  run "$f" --out "out/variants/$n" --no-video $figs
  extra+=(--extra "$n=out/variants/$n")
done
# Real time: the runner's default (SCHED_FIFO, 50 ms stale limit), the controller's own 5 ms
# limit, and normal scheduling (SCHED_OTHER, for comparison).
rt=()
run scenarios/variants/walk05_base.json --out out/rt/walk05_fifo_stale50 --realtime
run scenarios/variants/walk05_base.json --out out/rt/walk05_fifo_stale5 --realtime --stale-ms 5
run scenarios/variants/walk05_base.json --out out/rt/walk05_other_stale50 --realtime --rt-priority 0
run scenarios/level_walk.json --out out/rt/level_walk_fifo_stale50 --realtime
for n in walk05_fifo_stale50 walk05_fifo_stale5 walk05_other_stale50 level_walk_fifo_stale50; do
  rt+=(--rt "$n=out/rt/$n")
done
# Largest push survived while walking at 0.5 m/s (the issue's "beyond the paper"), at 8
# push times over a stride from 10 s (survived at half or more; at one time survival is all
# or nothing with the phase the push lands in).
for ax in x y; do
  /usr/bin/python3 tools/scenario/push_sweep.py scenarios/variants/walk05_base.json --axis $ax \
    --out out/push05 --t 10 --iters 6 --push-times 8 --max-n $([ $ax = x ] && echo 200 || echo 150) \
    --build "$build"
done
# Sec. 5.1: the 1 m/s gait and the three Fig. 6 ablations, solved cold (the Fig. 6 rows;
# the Figs. 3-5 rows read the stored library, offline_opt/results/library).
COSMOS_BUILD="$build" offline_opt/scripts/paper_figures.sh out/paper_figures
# Does the energy criterion buy stability the robot can measure? Ablations (b) and (c)
# solved as whole libraries (~5-10 min each; the committed library's torso band and
# mirrored steps), walked beside the committed library (this build's loop) by the same
# controller, in process; the committed library also with the gait's own lateral foothold
# (k_lat_gait 1).
loop="$build/sim_bridge/inproc/rtc_sim_loop"
libs=(--exe "committed=$loop" --exe "committed_lateral=$loop" --set committed_lateral:k_lat_gait=1)
for n in ablation_b ablation_c; do
  (cd offline_opt/configs && "$build/offline_opt/app/offline_opt" "library_$n.json" \
    --out "$top/out/library_$n/solutions")
  h="$top/out/library_$n/cosmos_gaitlib.h"
  if [ -f "$h" ]; then libs+=(--lib "$n=$h"); else echo "reproduce: library $n not solved" >&2; fi
done
# Pushes at 8 times over a stride: survival depends on the phase the push lands at
# (committed library, 15 N s sideways: 6 of 8 push times fall).
/usr/bin/python3 tools/scenario/library_closed_loop.py "${libs[@]}" --work out/library_closed_loop/build \
  --out out/library_closed_loop/result.json --push-times 8
/usr/bin/python3 tools/scenario/results_md.py --level out/level_walk --slope out/slope_walk \
  --extra ci_level_short=out/ci_level_short "${extra[@]}" "${rt[@]}" \
  --push out/push05/push_x.json --push out/push05/push_y.json \
  --ablations out/paper_figures/ablations --closed-loop out/library_closed_loop/result.json \
  --out docs/results.md
