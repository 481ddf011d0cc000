#!/bin/bash
# The source filter (rt_control/lcm_local) lets through what this host sends to itself
# when the looped multicast carries source 0.0.0.0, and still nothing from another machine
# that carries 0.0.0.0. The kernel gives a multicast datagram a source address of at most
# link scope; a host whose only IPv4 address is lo's 127.0.0.1 (scope host) sends it from
# 0.0.0.0 (the CAN test VM, a fresh network namespace, a robot computer whose LAN
# interface has no address yet).
#   L: only lo, 224.0.0.0/4 dev lo: LCM (udpm, filter on) must hear itself (the copy
#      arrives on lo).
#   A: lo and a veth to B, neither with an IPv4 address, 224.0.0.0/4 via the veth: LCM
#      must hear itself (the copy the stack loops back on the veth).
#   B -> A: limited broadcasts from B's address-less veth (source 0.0.0.0, which the kernel
#      accepts for 255.255.255.255): a witness in A hears them, the filtered socket none.
# usage: lcm_local_loopback.sh BUILD_DIR PORT. Exit 0 pass, 1 fail, 77 skipped (ip netns
# not permitted: the reason is printed).
set -u
BUILD=$(cd "$1" && pwd); PORT=$2
CHECK=$BUILD/tests/security/lcm_local_check
PY=/usr/bin/python3
L=c15l$$; A=c15x$$; B=c15y$$; VA=c15xa$$; VB=c15yb$$
WORK=$(mktemp -d)
cleanup() {
  ip netns del "$L" 2>/dev/null; ip netns del "$A" 2>/dev/null; ip netns del "$B" 2>/dev/null
  rm -rf "$WORK"
}
trap cleanup EXIT
if ! err=$(ip netns add "$L" 2>&1); then
  echo "lcm_local_loopback: SKIPPED LOUDLY: 'ip netns add' is not permitted here: $err"
  exit 77
fi
ip -n "$L" link set lo up && ip -n "$L" route add 224.0.0.0/4 dev lo &&
  ip netns add "$A" && ip netns add "$B" && ip link add "$VA" type veth peer name "$VB" &&
  ip link set "$VA" netns "$A" && ip link set "$VB" netns "$B" &&
  ip -n "$A" link set lo up && ip -n "$A" link set "$VA" up &&
  ip -n "$B" link set lo up && ip -n "$B" link set "$VB" up &&
  ip -n "$A" route add 224.0.0.0/4 dev "$VA" || {
  echo "lcm_local_loopback: SKIPPED LOUDLY: cannot set up the namespaces"; exit 77; }

URL="udpm://239.255.76.67:$PORT?ttl=0"
fail=0
ok() { if eval "$2"; then echo "lcm_local_loopback: ok   $1"; else echo "lcm_local_loopback: FAIL $1"; fail=1; fi; }

out=$(ip netns exec "$L" "$CHECK" lcm "$URL" 2>&1); rc=$?
echo "$out"
ok "only lo: LCM hears itself through the filter" '[ $rc = 0 ]'
out=$(ip netns exec "$A" "$CHECK" lcm "$URL" 2>&1); rc=$?
echo "$out"
ok "veth without an address: LCM hears itself through the filter" '[ $rc = 0 ]'

BPORT=$((PORT + 1))
ip netns exec "$A" "$CHECK" count "$BPORT" 3 > "$WORK/filtered.txt" 2>&1 & F=$!
ip netns exec "$A" "$PY" - "$BPORT" > "$WORK/witness.txt" <<'PYEOF' &
import socket, sys, time
s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
s.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
s.bind(("", int(sys.argv[1])))
s.settimeout(0.2)
n, src, end = 0, set(), time.monotonic() + 3
while time.monotonic() < end:
    try:
        src.add(s.recvfrom(2048)[1][0])
        n += 1
    except socket.timeout:
        pass
print(n, ",".join(sorted(src)) or "-")
PYEOF
W=$!
sleep 0.5
ip netns exec "$B" "$PY" - "$BPORT" "$VB" <<'PYEOF'
import socket, sys, time
s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
s.setsockopt(socket.SOL_SOCKET, socket.SO_BROADCAST, 1)
s.setsockopt(socket.SOL_SOCKET, socket.SO_BINDTODEVICE, sys.argv[2].encode())
end = time.monotonic() + 1.5
while time.monotonic() < end:
    s.sendto(b"from B", ("255.255.255.255", int(sys.argv[1])))
    time.sleep(0.01)
PYEOF
wait $F $W
read -r wn wsrc < "$WORK/witness.txt"; fn=$(cat "$WORK/filtered.txt")
echo "lcm_local_loopback: B's broadcasts: witness in A heard ${wn:-?} (source ${wsrc:-?}), the filtered socket ${fn:-?}"
ok "B's broadcasts from 0.0.0.0 reach A (witness > 0)" '[ "${wn:-0}" -gt 0 ] && [ "${wsrc:-}" = 0.0.0.0 ]'
ok "the filtered socket dropped them all" '[ "$fn" = 0 ]'
[ $fail = 0 ] && echo "lcm_local_loopback: PASS" || echo "lcm_local_loopback: FAILED"
exit $fail
