#!/bin/sh
# PID 1 of the test VM: load the CAN modules, make four vcan buses, run the
# hardware-in-loop cases, print VMTEST lines on the serial console, power off.
/bin/busybox --install -s /bin 2>/dev/null
export PATH=/bin:/usr/bin
mount -t proc proc /proc
mount -t sysfs sysfs /sys
mount -t devtmpfs devtmpfs /dev 2>/dev/null
mkdir -p /tmp
echo "VMTEST BOOTED kernel $(uname -r), $(grep -c ^processor /proc/cpuinfo) cpus"
. /vmtest.conf
# The host's qemu line says which clock this boot runs on (run_vm_test.sh):
# vmtest=icount: the instruction-counted clock, guest time advances with guest
#   instructions: the cases' 1 kHz deadlines hold or fail by what the guest runs,
#   deterministically (the logic at 1 kHz of GUEST time, not the host's latency);
# vmtest=wallclock: plain TCG on the host's clock: only the stream case, printed
#   as a figure (WALLCLOCK lines), never judged.
CLOCK=icount
case " $(cat /proc/cmdline) " in *" vmtest=wallclock "*) CLOCK=wallclock ;; esac
echo "VMTEST INFO clock: $CLOCK"
for m in can can-raw can-dev vcan; do
  insmod /lib/modules/$m.ko || echo "VMTEST FAIL setup insmod $m.ko"
done
for i in 0 1 2 3; do
  ip link add dev vcan$i type vcan && ip link set up vcan$i || echo "VMTEST FAIL setup vcan$i"
done

# Priorities (one vCPU: see run_vm_test.sh). The emulated boards stand for
# separate microcontrollers, so they run above the driver (SCHED_FIFO 60 > 50)
# and answer every frame at once; ksoftirqd (FIFO 95) must never wait behind
# them, or frame delivery stalls; candump (FIFO 40) runs whenever the driver
# sleeps. Busybox has no chrt: "can_vmtest sched" sets the policies.
SCHED="/bin/can_vmtest sched"
for t in /proc/[0-9]*; do
  case "$(cat $t/comm 2>/dev/null)" in
    ksoftirqd/*) $SCHED fifo:95 --pid ${t#/proc/} || echo "VMTEST FAIL setup ksoftirqd priority" ;;
  esac
done
EMU="$SCHED fifo:60 -- /bin/mit_motor_emu"
CANDUMP="$SCHED fifo:40 -- /usr/bin/candump"

# The cases run in REAL TIME: absolute 1 ms deadlines, no waiting for replies,
# the driver's 3-tick miss limit; ticks that the VM wakes late are skipped and
# counted (the achieved rate is printed). Zero + enable wait for every motor's
# answer, then WARMUP lockstep ticks let TCG translate the code paths once.
REALTIME="--rate 1000 --miss-ticks 3 --lockstep-ms 0 --fifo 50"
BUSES="--bus vcan0:1,2,3 --bus vcan1:4,5,6 --bus vcan2:7,8 --bus vcan3:9,10"
DUMP="vcan0,001:7FF,002:7FF,003:7FF vcan1,004:7FF,005:7FF,006:7FF vcan2,007:7FF,008:7FF vcan3,009:7FF,00A:7FF"

# candump must not drop frames when the guest is starved of CPU: 8 MB buffer.
echo 8388608 > /proc/sys/net/core/rmem_max

# Guest time at the start of a case (under icount: ~ the guest instructions run so far).
uptime_info() { echo "VMTEST INFO guest time $(cut -d' ' -f1 /proc/uptime) s: start of $1"; }

# Waits (up to 60 s) until the four emulators have bound their sockets.
wait_ready() {
  n=0
  while [ ! -f /tmp/ready0 ] || [ ! -f /tmp/ready1 ] || [ ! -f /tmp/ready2 ] || [ ! -f /tmp/ready3 ]; do
    n=$((n + 1)); [ $n -gt 600 ] && { echo "VMTEST FAIL setup emulators not ready"; return 1; }
    usleep 100000
  done
}

# Waits until candump has written out its backlog: the log stops growing.
settle() {
  last=-1; n=0
  while [ $n -lt 120 ]; do
    size=$(wc -c < "$1"); [ "$size" = "$last" ] && break
    last=$size; n=$((n + 1)); usleep 500000
  done
}

# run_case NAME EMU1_EXTRA CHECK_EXTRA -- can_vmtest run args...
run_case() {
  name=$1; emu1=$2; check=$3; shift 4
  uptime_info "$name"
  rm -f /tmp/ready?
  $EMU --if vcan0 --ids 1,2,3 --ready-file /tmp/ready0 > /tmp/emu0.log & e0=$!
  $EMU --if vcan1 --ids 4,5,6 --ready-file /tmp/ready1 $emu1 > /tmp/emu1.log & e1=$!
  $EMU --if vcan2 --ids 7,8 --ready-file /tmp/ready2 > /tmp/emu2.log & e2=$!
  $EMU --if vcan3 --ids 9,10 --ready-file /tmp/ready3 > /tmp/emu3.log & e3=$!
  $CANDUMP -L -r 8388608 $DUMP > /tmp/dump_$name.log & d=$!
  wait_ready
  sleep 2
  can_vmtest run $name $BUSES "$@"
  settle /tmp/dump_$name.log
  kill $e0 $e1 $e2 $e3 $d
  wait $e0 $e1 $e2 $e3 $d
  cat /tmp/emu0.log /tmp/emu1.log /tmp/emu2.log /tmp/emu3.log | sed 's/^/VMTEST INFO /'
  can_vmtest check-dump $name /tmp/dump_$name.log $BUSES $check
}

if [ "$CLOCK" = wallclock ]; then
  run_case stream "" "" -- --seconds $WALL_SECONDS --warmup 200 $REALTIME 2>&1 |
    sed -E 's/^VMTEST (PASS|FAIL|INFO) /VMTEST WALLCLOCK \1 /'
  echo "VMTEST DONE"
  poweroff -f
fi

# 1. Under icount the stream case must hold 1000 Hz in guest time: every grid point
# ticked, none late, 10 motors on 4 buses, 0 lost replies (--expect-rate).
run_case stream "" "" -- --seconds $STREAM_SECONDS --warmup 200 $REALTIME --expect-rate 1000
# Motor 5 answers FE, FC and 48 warm-up commands, then 50 real-time ones. Then the
# safe state: motor 5 commanded off (FD), the other nine damped.
run_case silent "--silent-id 5 --silent-after 100" "--expect-safe --expect-off 5" -- \
  --seconds 2 --warmup 48 $REALTIME --silent-id 5
run_case malformed "" "" -- --seconds 2 --warmup 48 $REALTIME \
  --inject-at 0.3 --expect-badlen 3 --expect-unknown 3 --expect-malformed 1 \
  -- /bin/sh /inject_malformed.sh
# Bus-off on vcan1: its motors 4, 5, 6 commanded off, the other seven damped.
run_case busoff "" "--expect-safe --expect-off 4,5,6" -- --seconds 2 --warmup 48 $REALTIME \
  --inject-at 0.3 -- /usr/bin/cansend vcan1 20000040#0000000000000000
# 5. The MuJoCo robot with sim_bridge as the CAN motors, controlled by rt_control over
# vcan in lockstep (LCM carries STATE: IMU, ankle F/T; joints go over CAN): stand 2 s,
# then step in place (0.4 s steps) until ROBOT_SECONDS. TCG runs floats ~12x slower.
IFS4=vcan0,vcan1,vcan2,vcan3
if [ -n "$SIM_BRIDGE" ]; then
  uptime_info robot
  # LCM multicast stays on lo. lo's 127.0.0.1 is the guest's only IPv4 address, so the
  # looped datagrams carry source 0.0.0.0; the daemons' source filter (rt_control/lcm_local)
  # accepts them because they arrive on lo, and cases 5 and 6 run with it on.
  ip link set lo up; ip link set lo multicast on
  ip route add 224.0.0.0/4 dev lo || echo "VMTEST INFO route add failed"
  URL="udpm://239.255.76.67:7801?ttl=0"
  $CANDUMP -L -r 8388608 vcan0,001:7FF vcan1,004:7FF > /tmp/dump_robot.log & d=$!
  $RT_CONTROL --lockstep --motors can --can-if $IFS4 --mode stand --walk-at 2 \
    --lcm-url $URL --prefix VM_ --timeout-ms 60000 --telemetry-every 100 > /tmp/rtc.log 2>&1 & c=$!
  sleep 1
  t0=$(date +%s)
  $SIM_BRIDGE --model /models/cosmos.xml --motors can --can-if $IFS4 --duration $ROBOT_SECONDS \
    --lcm-url $URL --prefix VM_ --timeout-ms 60000 --gt-every 0 > /tmp/sim.log 2>&1; src=$?
  t1=$(date +%s)
  sleep 1; kill $c; wait $c; crc=$?
  settle /tmp/dump_robot.log; kill $d; wait $d
  sed 's/^/VMTEST INFO /' /tmp/sim.log /tmp/rtc.log
  zmin=$(sed -n 's/.*min_torso_z=\([0-9.]*\) m result=ok.*/\1/p' /tmp/sim.log)
  frames=$(wc -l < /tmp/dump_robot.log)
  steps=$(sed -n 's/.*stance switches in walk mode) \([0-9]*\).*/\1/p' /tmp/rtc.log)
  echo "VMTEST INFO robot: ${ROBOT_SECONDS} s sim (stand 2 s, then step in place) in $((t1 - t0)) s wall, min torso z ${zmin:-?} m, ${steps:-?} steps in place, $frames frames of motors 1 and 4 captured"
  if [ $src -eq 0 ] && [ -n "$zmin" ] && awk "BEGIN{exit !($zmin > 0.45)}" &&
     grep -q "CAN motors: faults 0x0" /tmp/rtc.log && grep -q "faults 0x0, mode 2" /tmp/rtc.log &&
     [ "${steps:-0}" -ge 10 ] && [ "$frames" -gt $((ROBOT_SECONDS * 1000)) ]; then
    echo "VMTEST PASS robot: stood 2 s and took ${steps} steps in place over vcan"
  else
    echo "VMTEST FAIL robot (sim_bridge exit $src, rt_control exit $crc, need >= 10 steps)"
  fi
fi

# 6. The rt_control daemon in REAL TIME (--realtime, SCHED_FIFO 50, 1 kHz commanded)
# with --motors can on the four emulated buses; a publisher (FIFO 45) gives it an
# upright robot's STATE (IMU, ankle F/T) at 20 Hz. In a VM at 30-60 ticks/s the daemon
# read only 40 of 1894 STATEs at 250 Hz, 44 of 160 at 20 Hz, and latched stale-sensor
# (not understood yet; LCM side). Under the instruction-counted clock it reads every
# STATE (99 of 99 measured). This case checks the CAN path (enable, streaming, replies,
# no CAN fault) and exit 0, which now also means no latched controller fault
# (rt_control exits 4 with one); the controller's mode is printed, not judged (the
# emulated motors are not a robot).
if [ -n "$STATE_PUB" ]; then
  uptime_info daemon
  URL6="udpm://239.255.76.67:7802?ttl=0"
  rm -f /tmp/ready?
  $EMU --if vcan0 --ids 1,2,3 --ready-file /tmp/ready0 > /tmp/emu0.log & e0=$!
  $EMU --if vcan1 --ids 4,5,6 --ready-file /tmp/ready1 > /tmp/emu1.log & e1=$!
  $EMU --if vcan2 --ids 7,8 --ready-file /tmp/ready2 > /tmp/emu2.log & e2=$!
  $EMU --if vcan3 --ids 9,10 --ready-file /tmp/ready3 > /tmp/emu3.log & e3=$!
  $CANDUMP -L -r 8388608 $DUMP > /tmp/dump_daemon.log & d=$!
  wait_ready
  $SCHED fifo:45 -- $STATE_PUB --lcm-url $URL6 --prefix VMRT_ --rate 20 --seconds $((DAEMON_SECONDS + 3)) > /tmp/pub.log 2>&1 & p=$!
  sleep 1
  $RT_CONTROL --realtime --priority 50 --motors can --can-if $IFS4 --mode stand --stale-ms 500 \
    --sensor-loss-exit-ms 2000 \
    --lcm-url $URL6 --prefix VMRT_ --telemetry-every 100 > /tmp/rtd.log 2>&1 & c=$!
  sleep $DAEMON_SECONDS; kill $c; wait $c; crc=$?
  settle /tmp/dump_daemon.log
  kill $e0 $e1 $e2 $e3 $d; wait $e0 $e1 $e2 $e3 $d $p
  sed 's/^/VMTEST INFO daemon /' /tmp/rtd.log /tmp/pub.log /tmp/emu0.log /tmp/emu1.log /tmp/emu2.log /tmp/emu3.log
  ticks=$(sed -n 's/.*exit [0-9]*: ticks \([0-9]*\),.*/\1/p' /tmp/rtd.log)
  tx=$(sed -n 's/.*vcan[0-9]: tx \([0-9]*\) .*/\1/p' /tmp/rtd.log | awk '{s+=$1} END{print s+0}')
  rep=$(sed -n 's/.*replies \([0-9]*\) err.*/\1/p' /tmp/rtd.log | awk '{s+=$1} END{print s+0}')
  out=$(sed -n 's/.*CAN motors: faults 0x0, zero-torque ticks [0-9]*, outstanding \([0-9]*\).*/\1/p' /tmp/rtd.log)
  frames=$(wc -l < /tmp/dump_daemon.log)
  echo "VMTEST INFO daemon: REAL TIME, 1000 Hz commanded, ${ticks:-?} ticks in ${DAEMON_SECONDS} s (about $(( ${ticks:-0} / DAEMON_SECONDS )) Hz), CAN tx $tx replies $rep outstanding at exit ${out:-?}, candump $frames command frames"
  if [ $crc -eq 0 ] && [ -n "$out" ] && [ "$out" -le 10 ] && [ "${ticks:-0}" -ge 100 ] &&
     [ "$rep" -ge $((tx - 10)) ] && [ "$frames" -ge "$tx" ]; then
    echo "VMTEST PASS daemon: rt_control --realtime --motors can, $tx commands, $rep replies, CAN faults 0x0"
  else
    echo "VMTEST FAIL daemon (rt_control exit $crc; need exit 0 (no latched fault), >= 100 ticks, CAN faults 0x0, <= 10 replies outstanding, every command captured)"
  fi
fi
uptime_info end
echo "VMTEST DONE"
poweroff -f
