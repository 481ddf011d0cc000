#!/usr/bin/env bash
# Installs the Debian packages listed in scripts/debian-packages.txt that are
# missing, then cantools (PyPI only) for /usr/bin/python3. Idempotent: with
# everything present it does nothing and says so.
#   scripts/setup.sh [--] [PACKAGE_LIST]
# An option other than --help, a second argument or an unreadable list is a usage error
# (exit 2) before anything is installed; "--" ends the options.
set -euo pipefail
case "${1:-}" in
  -h|--help) echo "usage: scripts/setup.sh [--] [PACKAGE_LIST]   (default scripts/debian-packages.txt)"
             exit 0 ;;
  --) shift ;;
  -*) echo "setup: unknown option '$1' (see --help)" >&2; exit 2 ;;
esac
if [ "$#" -gt 1 ]; then
  echo "setup: unexpected argument '$2' (see --help)" >&2
  exit 2
fi
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
list="${1:-$here/debian-packages.txt}"
if [ ! -f "$list" ] || [ ! -r "$list" ]; then
  echo "setup: cannot read the package list '$list'" >&2
  exit 2
fi
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi

mapfile -t wanted < <(grep -v -E '^\s*(#|$)' "$list")
missing=()
for p in "${wanted[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed'; then
    missing+=("$p")
  fi
done
if [ "${#missing[@]}" -eq 0 ]; then
  echo "setup: all ${#wanted[@]} Debian packages present"
else
  echo "setup: installing ${#missing[@]} missing packages: ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -q
  $SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
fi

# cantools (DBC files: rt_control/can/mitcan.dbc and its test) is on PyPI only.
if /usr/bin/python3 -c 'import cantools' 2>/dev/null; then
  echo "setup: cantools present for /usr/bin/python3"
else
  echo "setup: pip install cantools for /usr/bin/python3"
  # Not fatal (PyPI may be out of reach): without it only the can_dbc test skips, loudly.
  $SUDO /usr/bin/python3 -m pip install -q --break-system-packages cantools ||
    echo "setup: WARNING: cantools not installed: ctest can_dbc will be SKIPPED" >&2
fi
