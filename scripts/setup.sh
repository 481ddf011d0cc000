#!/usr/bin/env bash
# Installs the Debian packages listed in scripts/debian-packages.txt that are
# missing, then cantools (PyPI only) for /usr/bin/python3. Idempotent: with
# everything present it does nothing and says so.
#   scripts/setup.sh [PACKAGE_LIST]
set -euo pipefail
if [ "${1:-}" = "--help" ] || [ "${1:-}" = "-h" ]; then
  echo "usage: scripts/setup.sh [PACKAGE_LIST]   (default scripts/debian-packages.txt)"
  exit 0
fi
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
list="${1:-$here/debian-packages.txt}"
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
