#!/usr/bin/env bash
# The optimiser's share of the paper, from one command: the 4-step 1 m/s level gait
# (configs/level_1mps.json) and the three Fig. 6 ablations (configs/ablations.json),
# solved cold, then PNG analogues of Figs. 3-6 and the ablation numbers.
#   offline_opt/scripts/paper_figures.sh [OUT_DIR]     (default out/paper_figures)
# Uses the build in $COSMOS_BUILD (default ./build) and builds it (scripts/build.sh, which
# also installs the Debian packages) only if offline_opt is not there. About 40 s of
# solving on two cores. Exit: 0 when every gait converged and every figure was written.
set -euo pipefail
if [ "${1:-}" = "-h" ] || [ "${1:-}" = "--help" ]; then
  sed -n '2,8s/^# \{0,1\}//p' "${BASH_SOURCE[0]}"
  exit 0
fi
top="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
build="${COSMOS_BUILD:-$top/build}"
out="${1:-$top/out/paper_figures}"
exe="$build/offline_opt/app/offline_opt"
[ -x "$exe" ] || COSMOS_BUILD="$build" "$top/scripts/build.sh"
mkdir -p "$out"
"$exe" "$top/offline_opt/configs/level_1mps.json" --out "$out/level_1mps"
"$exe" "$top/offline_opt/configs/ablations.json" --out "$out/ablations"
/usr/bin/python3 "$top/offline_opt/scripts/plot_gaits.py" "$out/level_1mps" --ablations "$out/ablations"
/usr/bin/python3 "$top/offline_opt/scripts/ablation_numbers.py" "$out/ablations" > "$out/ablations/numbers.md.tmp"
mv "$out/ablations/numbers.md.tmp" "$out/ablations/numbers.md"
for f in fig3_foot fig4_cog fig5_joints fig6_energy; do
  if [ ! -s "$out/level_1mps/$f.png" ]; then
    echo "paper_figures: $out/level_1mps/$f.png was not written" >&2
    exit 1
  fi
done
echo "paper_figures: Figs. 3-6: $out/level_1mps/fig{3_foot,4_cog,5_joints,6_energy}.png"
echo "paper_figures: reports: $out/level_1mps/report.json $out/ablations/report.json"
echo "paper_figures: ablation numbers (Fig. 6 claims): $out/ablations/numbers.md"
