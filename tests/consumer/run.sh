#!/usr/bin/env bash
# The installed tree as an outside project sees it: `cmake --install BUILD --prefix TMP`,
# the installed sim_bridge's default model (its install's, also once the install is moved),
# then tests/consumer built twice against TMP, with find_package(cosmos) and with
# pkg-config, and each binary run.
#   tests/consumer/run.sh BUILD_DIR WORK_DIR        Exit: 0 ok, non-zero on any failure.
set -euo pipefail
if [ "${1:-}" = "--help" ] || [ "$#" -ne 2 ]; then
  echo "usage: tests/consumer/run.sh BUILD_DIR WORK_DIR"
  [ "${1:-}" = "--help" ] && exit 0 || exit 2
fi
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
build="$1"
work="$2"
rm -rf "$work"
mkdir -p "$work"
prefix="$work/prefix"
cmake --install "$build" --prefix "$prefix" > "$work/install.log"
for f in lib/cmake/cosmos/cosmosConfig.cmake include/cosmos/cosmos_gaitlib.h \
         include/cosmos/rtc/rtc.h bin/rt_control bin/sim_bridge bin/offline_opt \
         share/cosmos/models/cosmos.xml; do
  [ -e "$prefix/$f" ] || { echo "consumer: $prefix/$f not installed" >&2; exit 1; }
done
echo "consumer: installed $(wc -l < "$work/install.log") files into $prefix"

# sim_bridge without --model uses PREFIX/share/cosmos/models/cosmos.xml, found relative to
# the executable: --help names it, in place and after the whole install is moved (so no
# compiled-in path, the source tree's or the prefix's, is what it found), and a short real
# time run (no controller: it damps) loads it.
default_model() {  # PREFIX: the default model PREFIX/bin/sim_bridge --help names
  "$1/bin/sim_bridge" --help | sed -n 's/^ *--model FILE .*(default: \(.*\))$/\1/p'
}
moved="$work/moved"
for p in "$prefix" "$moved"; do
  [ "$p" = "$prefix" ] || mv "$prefix" "$moved"
  want="$(cd "$p" && pwd -P)/share/cosmos/models/cosmos.xml"
  got="$(default_model "$p")"
  if [ "$got" != "$want" ]; then
    echo "consumer: $p/bin/sim_bridge's default model is '$got', not '$want'" >&2
    exit 1
  fi
  echo "consumer: $p/bin/sim_bridge's default model: $got"
done
"$moved/bin/sim_bridge" --realtime --duration 0.05 --quiet --lcm-url memq:// \
  --summary "$work/sim_summary.json"
grep -q '"result": "ok"' "$work/sim_summary.json" ||
  { echo "consumer: the installed sim_bridge's run did not end ok: $work/sim_summary.json" >&2; exit 1; }
echo "consumer: the moved install's sim_bridge ran 0.05 s on its own model"
mv "$moved" "$prefix"

# 1. CMake: find_package(cosmos) and the namespaced targets.
cmake -S "$here" -B "$work/cmake-build" -G Ninja -DCMAKE_PREFIX_PATH="$prefix" > "$work/cmake.log"
cmake --build "$work/cmake-build" > "$work/cmake-build.log"
"$work/cmake-build/cosmos_consumer"

# 2. pkg-config.
libdir="$(dirname "$(find "$prefix" -name cosmos.pc -print -quit)")"
export PKG_CONFIG_PATH="$libdir${PKG_CONFIG_PATH:+:$PKG_CONFIG_PATH}"
flags="$(pkg-config --cflags --libs cosmos)"
echo "consumer: pkg-config --cflags --libs cosmos: $flags"
# shellcheck disable=SC2086
cc -std=c11 -o "$work/cosmos_consumer_pc" "$here/consumer.c" $flags
"$work/cosmos_consumer_pc"
echo "consumer: OK (find_package and pkg-config builds both ran)"
