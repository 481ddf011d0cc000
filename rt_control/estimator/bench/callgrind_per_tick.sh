#!/usr/bin/env bash
# Instructions per rtc_inekf_step, counted by callgrind (deterministic, unlike
# wall time on a shared machine). Usage: callgrind_per_tick.sh <rtc_inekf_bench> [ticks]
set -euo pipefail
if [ "${1:-}" = "--help" ] || [ "${1:-}" = "-h" ]; then
  echo "usage: callgrind_per_tick.sh path/to/rtc_inekf_bench [ticks]"
  exit 0
fi
bench="${1:?usage: callgrind_per_tick.sh path/to/rtc_inekf_bench [ticks]}"
ticks="${2:-20000}"
command -v valgrind >/dev/null || { echo "callgrind_per_tick: valgrind not found (Debian package valgrind)" >&2; exit 1; }
out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT
for cfg in walk walk-nobias double; do
  valgrind --tool=callgrind --toggle-collect=rtc_inekf_step --callgrind-out-file="$out/cg.$cfg" \
    "$bench" --config "$cfg" --ticks "$ticks" --warmup 0 --quiet 2>/dev/null
  ir="$(awk '/^summary:/ {print $2}' "$out/cg.$cfg")"
  awk -v ir="$ir" -v n="$ticks" -v c="$cfg" 'BEGIN { printf "callgrind %-12s %d ticks: %.0f instructions per rtc_inekf_step\n", c, n, ir / n }'
done
