#!/usr/bin/env bash
# Hardware-in-loop test of the CAN layer on real SocketCAN vcan in a qemu VM
# (the host kernel has no AF_CAN). Installs what it needs, fetches the Debian
# kernel that apt offers, builds a minimal initramfs (busybox, CAN modules,
# the static test programs, candump/cansend with their libraries), boots it
# under TCG and parses the VMTEST lines from the serial console.
#
# usage: run_vm_test.sh --cache DIR --emu mit_motor_emu --vmtest can_vmtest
#        [--stream-seconds S] [--wallclock-seconds S] [--timeout S]
# The judged boot runs on qemu's INSTRUCTION-COUNTED clock (-icount shift=0,
# sleep=off: 1 ns of guest time per guest instruction, idle time skipped). Guest
# time then advances with what the guest executes, not with the host's wall clock,
# so the real-time cases meet or miss their 1 ms deadlines deterministically,
# whatever the host's load. Under plain TCG a tick of 10 motors on 4 buses costs
# 2.3-2.6 ms of host CPU, so wall-clock 1 kHz cannot run here (43-430 Hz measured).
# What this checks: the driver's 1 ms schedule, its deadlines and the 3-tick
# silence rule at a true 1 kHz of GUEST time (case 1 asserts 1000 Hz achieved).
# What it does NOT check: the host's (or a robot computer's) wall-clock latency.
# A second, short boot on the wall clock (plain TCG) runs the stream case for
# --wallclock-seconds (default 3; 0 = skip) and prints its rate as a figure only.
# Cases 1-4 run in real time at 1 kHz commanded; case 5 (the MuJoCo robot) runs
# in lockstep, case 6 (the daemon) in real time.
# One vCPU: with -smp 2 the guest's TSC is unsynchronised under TCG, so it
# falls back to the HPET (clock_gettime ~1.7 us instead of 0.07 us) and
# cross-CPU wake-ups take milliseconds (measured, docs/benchmarks.md).
# Exit: 0 all cases passed, 1 failure, 77 skipped (qemu cannot start at all).
set -uo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
cache="" emu="" vmtest="" stream_seconds=10 timeout_s=840
simb="" rtc="" models="" robot_seconds=7 # case 5 (the MuJoCo robot over vcan) when given
statepub="" daemon_seconds=5               # case 6 (the daemon in real time) when given
wall_seconds=3                             # the wall-clock figure (not judged)
while [ $# -gt 0 ]; do
  case "$1" in
    --cache) cache="$2"; shift 2 ;;
    --emu) emu="$2"; shift 2 ;;
    --vmtest) vmtest="$2"; shift 2 ;;
    --stream-seconds) stream_seconds="$2"; shift 2 ;;
    --timeout) timeout_s="$2"; shift 2 ;;
    --sim-bridge) simb="$2"; shift 2 ;;
    --rt-control) rtc="$2"; shift 2 ;;
    --models) models="$2"; shift 2 ;;
    --robot-seconds) robot_seconds="$2"; shift 2 ;;
    --state-pub) statepub="$2"; shift 2 ;;
    --daemon-seconds) daemon_seconds="$2"; shift 2 ;;
    --wallclock-seconds) wall_seconds="$2"; shift 2 ;;
    *) echo "run_vm_test: unknown argument '$1'" >&2; exit 2 ;;
  esac
done
[ -n "$cache" ] && [ -x "$emu" ] && [ -x "$vmtest" ] || {
  echo "run_vm_test: need --cache DIR --emu BIN --vmtest BIN" >&2; exit 2; }
mkdir -p "$cache"
script_start=$(date +%s)

qemu="${CAN_VM_QEMU:-qemu-system-x86_64}" # override only to test the skip path
say() { echo "can_vm: $*"; }
fail() { echo "FAIL: can_vm: $*"; exit 1; }
skip() {
  echo "######################################################################"
  echo "SKIPPED: can_vm: $*"
  echo "######################################################################"
  exit 77
}

# --- packages -------------------------------------------------------------
ensure_packages() {
  local missing=()
  for p in qemu-system-x86 busybox-static cpio can-utils xz-utils zstd; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || missing+=("$p")
  done
  [ ${#missing[@]} -eq 0 ] && return 0
  say "installing ${missing[*]}"
  local sudo=""; [ "$(id -u)" -ne 0 ] && sudo="sudo -n"
  export DEBIAN_FRONTEND=noninteractive
  $sudo apt-get install -y -q --no-install-recommends "${missing[@]}" >"$cache/apt.log" 2>&1 ||
    { $sudo apt-get update -q >>"$cache/apt.log" 2>&1 &&
      $sudo apt-get install -y -q --no-install-recommends "${missing[@]}" >>"$cache/apt.log" 2>&1; } ||
    say "apt-get install failed (see $cache/apt.log)"
}

# --- kernel ---------------------------------------------------------------
# The kernel package the linux-image-amd64 metapackage depends on today.
kernel_package() {
  apt-cache depends linux-image-amd64 2>/dev/null |
    awk '/Depends: linux-image-[0-9]/ {print $2; exit}'
}

find_module() { # ROOT NAME: path of NAME.ko[.xz|.zst] under ROOT
  find "$1" -name "$2.ko" -o -name "$2.ko.xz" -o -name "$2.ko.zst" | head -n 1
}

extract_kernel() { # PKG DIR
  local pkg="$1" dir="$2" tmp="$2.tmp"
  rm -rf "$tmp"; mkdir -p "$tmp"
  (cd "$tmp" && apt-get download "$pkg" >download.log 2>&1) ||
    { apt-get update -q >/dev/null 2>&1; (cd "$tmp" && apt-get download "$pkg" >download.log 2>&1); } ||
    return 1
  dpkg -x "$tmp"/*.deb "$tmp/root" || return 1
  cp "$tmp"/root/boot/vmlinuz-* "$tmp/vmlinuz" || return 1
  mkdir -p "$tmp/modules"
  for m in can can-raw can-dev vcan; do
    local f; f="$(find_module "$tmp/root/lib/modules" "$m")"
    [ -n "$f" ] || { say "module $m not found in $pkg"; return 1; }
    case "$f" in
      *.xz) xz -dc "$f" >"$tmp/modules/$m.ko" ;;
      *.zst) zstd -qdc "$f" >"$tmp/modules/$m.ko" ;;
      *) cp "$f" "$tmp/modules/$m.ko" ;;
    esac || return 1
  done
  rm -rf "$tmp/root" "$tmp"/*.deb
  echo "$pkg" >"$tmp/package"
  rm -rf "$dir" && mv "$tmp" "$dir"
}

get_kernel() {
  local pkg; pkg="$(kernel_package)"
  [ -n "$pkg" ] || { apt-get update -q >/dev/null 2>&1; pkg="$(kernel_package)"; }
  if [ -z "$pkg" ]; then
    kdir="$(ls -d "$cache"/kernel/linux-image-* 2>/dev/null | tail -n 1)"
    [ -n "$kdir" ] || fail "apt offers no linux-image-amd64 kernel and none is cached"
    say "apt offers no kernel package; using cached $(basename "$kdir")"
    return
  fi
  kdir="$cache/kernel/$pkg"
  if [ ! -f "$kdir/package" ]; then
    say "fetching $pkg with apt-get download"
    mkdir -p "$cache/kernel"
    extract_kernel "$pkg" "$kdir" || fail "could not fetch and unpack $pkg (see $kdir.tmp)"
  fi
}

# --- initramfs ------------------------------------------------------------
copy_with_libs() { # ROOT BIN...
  local root="$1"; shift
  for b in "$@"; do
    mkdir -p "$root$(dirname "$b")"; cp -L "$b" "$root$b"
    for lib in $(ldd "$b" 2>/dev/null | grep -o '/[^ ]*'); do
      mkdir -p "$root$(dirname "$lib")"; cp -L "$lib" "$root$lib"
    done
  done
}

build_initrd() {
  local inputs key
  inputs=("$emu" "$vmtest" "$here/guest_init.sh" "$here/inject_malformed.sh" "$0"
          /bin/busybox /usr/bin/candump /usr/bin/cansend "$kdir"/modules/*.ko)
  [ -n "$simb" ] && inputs+=("$simb" "$rtc" "$models"/*.xml)
  [ -n "$statepub" ] && inputs+=("$statepub")
  key="$( (sha256sum "${inputs[@]}" | cut -c1-64
           echo "$stream_seconds $robot_seconds $daemon_seconds $wall_seconds $simb $rtc $statepub") |
         sha256sum | cut -c1-16)"
  initrd="$cache/initrd-$key.cpio.gz"
  [ -f "$initrd" ] && { say "reusing cached $(basename "$initrd")"; return; }
  local root="$cache/initrd-root.tmp"
  rm -rf "$root"; mkdir -p "$root"/{bin,usr/bin,lib/modules,proc,sys,dev,tmp}
  cp /bin/busybox "$root/bin/busybox"; ln -s busybox "$root/bin/sh"
  cp "$kdir"/modules/*.ko "$root/lib/modules/"
  cp "$emu" "$root/bin/mit_motor_emu"; cp "$vmtest" "$root/bin/can_vmtest"
  copy_with_libs "$root" /usr/bin/candump /usr/bin/cansend
  cp "$here/guest_init.sh" "$root/init"; cp "$here/inject_malformed.sh" "$root/inject_malformed.sh"
  printf 'STREAM_SECONDS=%s\nWALL_SECONDS=%s\n' "$stream_seconds" "$wall_seconds" >"$root/vmtest.conf"
  if [ -n "$simb" ]; then # case 5: dynamic programs, so their shared libraries too
    copy_with_libs "$root" "$simb" "$rtc"
    mkdir -p "$root/models"; cp "$models"/*.xml "$root/models/"
    printf 'SIM_BRIDGE=%s\nRT_CONTROL=%s\nROBOT_SECONDS=%s\n' "$simb" "$rtc" "$robot_seconds" >>"$root/vmtest.conf"
  fi
  if [ -n "$statepub" ]; then # case 6 runs rt_control too
    copy_with_libs "$root" "$statepub" "$rtc"
    printf 'STATE_PUB=%s\nRT_CONTROL=%s\nDAEMON_SECONDS=%s\n' "$statepub" "$rtc" "$daemon_seconds" >>"$root/vmtest.conf"
  fi
  chmod +x "$root/init"
  rm -f "$cache"/initrd-*.cpio.gz
  (cd "$root" && find . | cpio -o -H newc --quiet | gzip -1) >"$initrd.tmp" || fail "cpio failed"
  mv "$initrd.tmp" "$initrd"
  rm -rf "$root"
  say "built $(basename "$initrd") ($(du -h "$initrd" | cut -f1))"
}

# --- boot and judge ---------------------------------------------------------
ensure_packages
command -v "$qemu" >/dev/null ||
  skip "qemu-system-x86_64 is not installed and apt-get could not install qemu-system-x86"
for t in busybox cpio candump cansend; do
  command -v "$t" >/dev/null || [ -x "/bin/$t" ] || fail "$t missing after installing packages"
done
get_kernel
build_initrd

boot() { # TIMEOUT LOG CLOCK(icount|wallclock) QEMU-ACCEL-ARGS...
  local t="$1" lg="$2" clock="$3"; shift 3
  timeout --kill-after=10 "$t" "$qemu" "$@" -m 512 -smp 1 \
    -nographic -no-reboot -kernel "$kdir/vmlinuz" -initrd "$initrd" \
    -append "console=ttyS0 quiet panic=-1 vmtest=$clock" </dev/null >"$lg" 2>&1
}

log="$cache/vm-console.log"
say "booting $(cat "$kdir/package") under TCG with the instruction-counted clock (-icount shift=0,sleep=off; timeout ${timeout_s}s)"
start=$(date +%s)
boot "$timeout_s" "$log" icount -accel tcg -icount shift=0,sleep=off
rc=$?
elapsed=$(( $(date +%s) - start ))
tr -d '\r' <"$log" | grep -E '^VMTEST ' || true
if ! grep -q 'VMTEST BOOTED' "$log"; then
  if [ $rc -ne 0 ] && [ $rc -ne 124 ] && [ $elapsed -lt 10 ]; then
    skip "$qemu could not start (exit $rc): $(head -c 300 "$log" | tr '\n' ' ')"
  fi
  fail "the VM never reached its init (qemu exit $rc after ${elapsed}s); console log: $log"
fi
[ $rc -eq 124 ] && fail "timed out after ${timeout_s}s; console log: $log"
pass=$(tr -d '\r' <"$log" | grep -c '^VMTEST PASS ')
failed=$(tr -d '\r' <"$log" | grep -c '^VMTEST FAIL ')
grep -q 'VMTEST DONE' "$log" || fail "the VM did not finish its cases (qemu exit $rc); console log: $log"
say "VM run (icount) took ${elapsed}s of wall time"
echo "can_vm: $pass passed, $failed failed"

# The wall-clock figure: plain TCG, the stream case only, printed, never judged.
# It gets what is left of ctest's 900 s (at most 120 s): on a loaded host the judged
# boot comes first.
wall_timeout=$(( 890 - ($(date +%s) - script_start) )); [ $wall_timeout -gt 120 ] && wall_timeout=120
if [ "$wall_seconds" != 0 ] && [ $wall_timeout -lt 40 ]; then
  echo "######################################################################"
  echo "WARNING: can_vm: wall-clock run NOT done: only ${wall_timeout}s left of ctest's 900 s"
  echo "######################################################################"
elif [ "$wall_seconds" != 0 ]; then
  wlog="$cache/vm-console-wallclock.log"
  wstart=$(date +%s)
  boot "$wall_timeout" "$wlog" wallclock -accel tcg
  wrc=$?
  tr -d '\r' <"$wlog" | grep -E '^VMTEST WALLCLOCK ' || true
  if tr -d '\r' <"$wlog" | grep -q '^VMTEST WALLCLOCK INFO stream REAL TIME'; then
    say "wall-clock run (plain TCG, NOT asserted): $(tr -d '\r' <"$wlog" |
      sed -n 's/^VMTEST WALLCLOCK INFO stream REAL TIME[^:]*: \(.*\)/\1/p' | head -n 1); took $(( $(date +%s) - wstart ))s"
  else
    echo "######################################################################"
    echo "WARNING: can_vm: the wall-clock run gave no figure (qemu exit $wrc); console log: $wlog"
    echo "######################################################################"
  fi
fi
want=8; [ -n "$simb" ] && want=$((want + 1)); [ -n "$statepub" ] && want=$((want + 1))
[ "$failed" -eq 0 ] && [ "$pass" -eq $want ] || fail "expected $want PASS lines and no FAIL"
exit 0
