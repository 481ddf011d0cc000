#!/usr/bin/env bash
# The installed tree as an outside project sees it: `cmake --install BUILD --prefix TMP`,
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
