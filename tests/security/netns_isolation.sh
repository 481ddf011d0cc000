#!/bin/bash
# Only the host talks to the control channels: rt_control and sim_bridge run in network
# namespace A (loopback multicast, plus a veth to namespace B, the "other machine"). From B,
# garbage CMDs, a forged STATE and an ESTOP REQUEST go to A's veth address (unicast, the
# port LCM binds on 0.0.0.0) and to the multicast group; a witness socket in A on another
# port shows B's datagrams do arrive in A. Pass: the witness heard B, and both daemons'
# rejection counters stay 0, no fault, no fall (their source-address filter, lcm_local.h,
# dropped everything from B in the kernel).
# usage: netns_isolation.sh BUILD_DIR PORT. Exit 0 pass, 1 fail, 77 skipped (ip netns not
# permitted: the reason is printed).
set -u
BUILD=$(cd "$1" && pwd); PORT=$2
TOP=$(cd "$(dirname "$0")/../.." && pwd)
PY=/usr/bin/python3
A=c15a$$; B=c15b$$; VA=c15va$$; VB=c15vb$$
WORK=$(mktemp -d)
PIDS=()
cleanup() {
  for p in "${PIDS[@]}"; do kill "$p" 2>/dev/null; done
  wait 2>/dev/null
  ip netns del "$A" 2>/dev/null; ip netns del "$B" 2>/dev/null
  rm -rf "$WORK"
}
trap cleanup EXIT
if ! err=$(ip netns add "$A" 2>&1); then
  echo "netns_isolation: SKIPPED LOUDLY: 'ip netns add' is not permitted here: $err"
  exit 77
fi
ip netns add "$B" && ip link add "$VA" type veth peer name "$VB" &&
  ip link set "$VA" netns "$A" && ip link set "$VB" netns "$B" &&
  ip -n "$A" addr add 10.215.0.1/24 dev "$VA" && ip -n "$B" addr add 10.215.0.2/24 dev "$VB" &&
  ip -n "$A" link set lo up && ip -n "$A" link set "$VA" up &&
  ip -n "$B" link set lo up && ip -n "$B" link set "$VB" up &&
  ip -n "$A" route add 224.0.0.0/4 dev lo && ip -n "$B" route add 224.0.0.0/4 dev "$VB" || {
  echo "netns_isolation: SKIPPED LOUDLY: cannot set up the veth pair between namespaces"; exit 77; }

URL="udpm://239.255.76.67:$PORT?ttl=0"; PRE=ISO_
printf '0 0\n2 0.2\n' > "$WORK/profile.txt"
ip netns exec "$A" "$PY" - "$((PORT + 1))" > "$WORK/witness.txt" <<'PYEOF' &
import socket, sys, time
s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
s.bind(("", int(sys.argv[1])))
s.settimeout(0.5)
n, end = 0, time.monotonic() + 15
while time.monotonic() < end:
    try:
        s.recv(65536)
        n += 1
        print(n, flush=True)
    except socket.timeout:
        pass
PYEOF
PIDS+=($!)
ip netns exec "$A" "$BUILD/rt_control/daemon/rt_control" --lockstep --mode stand --walk-at 1.0 \
  --profile "$WORK/profile.txt" --lcm-url "$URL" --prefix $PRE --no-mlock > "$WORK/rt_control.log" 2>&1 &
CTL=$!; PIDS+=($CTL)
sleep 0.8
ip netns exec "$A" "$BUILD/sim_bridge/sim_bridge" --model "$TOP/models/cosmos.xml" --lcm-url "$URL" \
  --prefix $PRE --duration 5 --summary "$WORK/sim_summary.json" --quiet --timeout-ms 20000 \
  > "$WORK/sim_bridge.log" 2>&1 &
SIM=$!; PIDS+=($SIM)
ip netns exec "$B" "$PY" - "$PORT" "$BUILD" > "$WORK/attacker.txt" 2>&1 <<'PYEOF' &
import os, random, socket, struct, sys, time
sys.path.insert(0, os.path.join(sys.argv[2], "lcm_types", "python"))
from cosmos import control_request_t, robot_state_t
port = int(sys.argv[1])
def pkt(ch, data, n=[0]):
    n[0] += 1
    return struct.pack(">II", 0x4C433032, n[0]) + ch.encode() + b"\0" + data
s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
s.setsockopt(socket.IPPROTO_IP, socket.IP_MULTICAST_TTL, 1)
rnd = random.Random(2)
st = robot_state_t(); st.seq, st.utime, st.imu_quat = 10 ** 6, 10 ** 9, [0.92, 0.38, 0, 0]
rq = control_request_t(); rq.mode, rq.utime = 3, 10 ** 15
sent = 0
end = time.monotonic() + 3.0
while time.monotonic() < end:
    for dst in (("10.215.0.1", port), ("239.255.76.67", port)):
        s.sendto(pkt("ISO_CMD", bytes(rnd.randrange(256) for _ in range(408))), dst)
        s.sendto(pkt("ISO_STATE", st.encode()), dst)
        s.sendto(pkt("ISO_REQUEST", rq.encode()), dst)
        sent += 3
    s.sendto(b"witness", ("10.215.0.1", port + 1))
    time.sleep(0.002)
print("sent", sent)
PYEOF
ATK=$!; PIDS+=($ATK)
wait $ATK; wait $SIM; SIMRC=$?
sleep 0.2; kill -INT $CTL; wait $CTL
fail=0
ok() { if eval "$2"; then echo "netns_isolation: ok   $1"; else echo "netns_isolation: FAIL $1"; fail=1; fi; }
echo "netns_isolation: attacker: $(cat "$WORK/attacker.txt")"
echo "netns_isolation: witness in A heard $(tail -1 "$WORK/witness.txt" 2>/dev/null || echo 0) of B's datagrams"
grep -h "rejected\|exit" "$WORK/rt_control.log" | head -3
SUM=$(cat "$WORK/sim_summary.json" 2>/dev/null)
num() { "$PY" -c "import json,sys; print(json.load(open('$WORK/sim_summary.json'))['$1'])"; }
ok "sim_bridge exit 0 ($SIMRC)" '[ "$SIMRC" = 0 ]'
ok "B's datagrams reach namespace A (witness > 0)" '[ "$(tail -1 "$WORK/witness.txt" 2>/dev/null || echo 0)" -gt 0 ]'
# B sends only garbage CMDs (they would count as rejected_decode); rejected_stale and
# rejected_duplicate also count rt_control's own late lockstep re-answers under load.
for k in rejected_decode rejected_nonfinite rejected_implausible rejected_time damping_fallbacks; do
  v=$(num $k); ok "sim_bridge $k = 0 ($v)" '[ "$v" = 0 ]'
done
z=$(num min_torso_z); ok "no fall: min torso z $z > 0.45" "$PY -c 'import sys; sys.exit(not $z > 0.45)'"
ok "rt_control dropped 0, faults 0x0" 'grep -q "dropped 0, faults 0x0" "$WORK/rt_control.log"'
ok "rt_control rejected nothing" 'grep -q "rejected: state nonfinite 0 implausible 0 old 0 jump 0 conflict 0; request reset 0 other 0" "$WORK/rt_control.log"'
[ $fail = 0 ] && echo "netns_isolation: PASS" || echo "netns_isolation: FAILED"
exit $fail
