#!/bin/sh
# The CAN scenarios inside the guest (docs/can.md). Prints "=== name: PASS|FAIL" per scenario and
# exits non-zero if any failed. Output files go to /share/out-<flavour>/.
flavour=$1
out=/share/out-$flavour
S=/share
failed=0
# busybox sh prefers its own applets: iproute2's ip (it sets CAN bitrates) by its full path.
ip() { /usr/bin/ip "$@"; }
cd /tmp
# 1 kHz plant and 500 Hz sensor frames: the TCG guest (and the SJA1000 emulation) cannot carry
# 10 kHz / 1 kHz on a loaded 2-core host. The firmware still runs its 200 Hz control loop.
# SCHED_FIFO below the PREEMPT_RT kernel's IRQ/softirq threads (50): a rig or firmware catching
# up above them would starve the CAN receive path itself. The guest's vCPUs stall for up to
# seconds when the host is busy: --overrun-policy skip freezes the plant during a stall (instead
# of running it uncontrolled to catch up) and --on-dut-silent hold keeps the last duty meanwhile.
rt="--wait-for-dut 10 --no-telemetry --quiet --priority 20 --overrun-policy skip --on-dut-silent hold"
cfg="--plant-config $S/rwp_qemu.toml --sensor-rate-hz 500 --telemetry-rate-hz 500 --initial-angle-deg 5 $rt"
# hil-fw configures its controller from the same preset (and declares its port-table hash, which
# the rig checks): there is no config/plants/ beside the binaries in the guest.
fw="$S/hil-fw --priority 10 --plant-config $S/rwp_qemu.toml"
balanced="balance.last_time_above_threshold_s<2 balance.max_abs_angle_window_deg<0.5 balance.plant_time_s>=5.99 interrupted==0"
# The injectors start once the rig's plant runs (its log says so), not after a fixed sleep: rig
# start-up (heap reserve, mlockall) takes a guest-dependent time, and frames sent before the rig's
# socket exists are not counted, while one the rig takes for the DUT's starts the plant early.
wait_started() {  # rig log file
  i=0
  while ! grep -q "event plant_started" "$1" 2>/dev/null; do
    i=$((i+1)); [ $i -gt 300 ] && { echo "HIL guest: rig in $1 never started its plant"; return 1; }
    sleep 0.1
  done
}
result() {  # name rc
  if [ "$2" -eq 0 ]; then echo "=== $1: PASS"; else echo "=== $1: FAIL"; failed=1; fi
}

# 1. vcan0, classic CAN: rig + firmware close the loop; candump -l records the bus meanwhile.
ip link add dev vcan0 type vcan && ip link set vcan0 up
mkdir -p $out/s1_candump
(cd $out/s1_candump && exec candump -r 4194304 -l vcan0) &
dump_pid=$!
sleep 1
$S/hil-rig --link can --can-iface vcan0 --can-bitrate 500000 --duration 6 $cfg --can-log $out/s1_rig_can.log \
  --dut-cmd "$fw --link can --can-iface {tty}" --report-json $out/s1.json > $out/s1_rig.log 2>&1
rc=$?
sleep 1
kill -INT $dump_pid; wait $dump_pid
grep -E "CAN bus load|warn" $out/s1_rig.log
[ $rc -eq 0 ] && $S/hil-can-check json $out/s1.json $balanced link.frames_bad==0 dut_latency.count\>900 \
  can.log_queue_drops==0 can.error_frames==0
r1=$?
[ $rc -eq 0 ] || cat $out/s1_rig.log
result "vcan0 closed loop (classic CAN)" $r1
# 4. the candump -l capture agrees frame by frame with the rig's own --can-log.
$S/hil-can-check logs $out/s1_candump/candump-*.log $out/s1_rig_can.log 0x100
result "candump -l == rig --can-log" $?

# 2. two emulated SJA1000 controllers (kvaser_pci) on one qemu CAN bus: rig on can0, DUT on can1.
ok=1
for i in can0 can1; do
  ip link set $i type can bitrate 500000 restart-ms 100 && ip link set $i txqueuelen 100 && ip link set $i up || ok=0
done
ip -details link show can0 | grep -E "bitrate|state" | head -2
if [ $ok -eq 1 ]; then
  $S/hil-rig --link can --can-iface can0 --can-bitrate 500000 --duration 6 $cfg \
    --dut-cmd "$fw --link can --can-iface can1" --report-json $out/s2.json > $out/s2_rig.log 2>&1
  rc=$?
  grep -E "CAN bus load|warn" $out/s2_rig.log
  [ $rc -eq 0 ] && $S/hil-can-check json $out/s2.json $balanced link.frames_bad==0 dut_latency.count\>900 can.bus_off==0
  r2=$?
  [ $rc -eq 0 ] || cat $out/s2_rig.log
else
  echo "HIL guest: cannot configure can0/can1 (kvaser_pci missing?)"; r2=1
fi
result "can0 <-> can1 SJA1000 at 500 kbit/s" $r2

# 3. error handling on vcan1 in CAN FD mode: unknown IDs, wrong lengths, garbage payloads and a
#    cangen flood from a third sender while the loop runs.
ip link add dev vcan1 type vcan && ip link set vcan1 mtu 72 && ip link set vcan1 up
(
  wait_started $out/s3_rig.log || exit 1
  sleep 1
  i=0; while [ $i -lt 10 ]; do cansend vcan1 11C#0102030405060708; i=$((i+1)); done   # reserved ID
  i=0; while [ $i -lt 10 ]; do cansend vcan1 10C#0102; i=$((i+1)); done               # actuator, 2 bytes
  i=0; while [ $i -lt 5 ]; do cansend vcan1 119#0101000000000000; i=$((i+1)); done   # heartbeat v1
  i=0; while [ $i -lt 5 ]; do cansend vcan1 119#0200000000000000; i=$((i+1)); done   # DUT heartbeat, role rig
  i=0; while [ $i -lt 10 ]; do cansend vcan1 10C#FFFFFF7F00400000; i=$((i+1)); done   # actuator, seq never sent
  cangen vcan1 -I 11F -L r -D r -g 1 -n 200              # reserved in-block ID: 200 unknown IDs
  cangen vcan1 -e -I r -L r -D r -g 1 -n 1500            # random extended IDs: the kernel filter drops them
) &
inj=$!
$S/hil-rig --link can --can-iface vcan1 --can-fd --can-bitrate 1000000 --can-data-bitrate 4000000 --duration 10 $cfg \
  --dut-cmd "$fw --link can --can-iface {tty} --can-fd" --report-json $out/s3.json > $out/s3_rig.log 2>&1
rc=$?
wait $inj
grep -E "CAN bus load|warn" $out/s3_rig.log
# Balanced = settled for the whole second half (the injections disturb the first half: the flood
# stalls the emulated CPUs).
[ $rc -eq 0 ] && $S/hil-can-check json $out/s3.json balance.last_time_above_threshold_s\<5 \
  balance.max_abs_angle_window_deg\<0.5 balance.plant_time_s\>=9.99 interrupted==0 dut_latency.count\>900 \
  can.decode.unknown_id==210 can.decode.length_errors==10 can.decode.version_errors==5 \
  can.decode.value_errors==5 can.implausible_seq==10 can.decode.incomplete==0 link.frames_bad==240 can.fd==1
r3=$?
[ $rc -eq 0 ] || cat $out/s3_rig.log
result "errors + cangen flood (CAN FD, vcan1)" $r3

# 5. bus-off and interface down/up on vcan2 while the loop runs. vcan has no controller, so the
#    bus-off and restart notifications are injected as the error frames a controller driver sends
#    (CAN_ERR_FLAG | CAN_ERR_BUSOFF, then CAN_ERR_RESTARTED): the rig decodes and counts them and
#    stops, then resumes, sending. Then the interface really goes down for 0.3 s and comes back up:
#    the rig's socket gets ENETDOWN, the link is reported down, and it resumes once the interface
#    is up again (checked every 100 ms). The loop keeps running throughout. Balance is not judged:
#    the DUT shares vcan2 and is cut off too, and ~0.4 s without control is 2.6 time constants
#    of the pendulum's unstable pole (6.4 rad/s): it falls, also with a firmware that
#    differentiates over the real sample spacing (tried). What is judged is that the DUT's answers
#    resume.
ip link add dev vcan2 type vcan && ip link set vcan2 up
(
  wait_started $out/s5_rig.log || exit 1
  sleep 3
  cansend vcan2 20000040#0000000000000000     # error frame: bus-off
  sleep 0.2
  cansend vcan2 20000100#0000000000000000     # error frame: controller restarted
  sleep 2
  ip link set vcan2 down; sleep 0.3; ip link set vcan2 up
) &
inj=$!
$S/hil-rig --link can --can-iface vcan2 --can-bitrate 500000 --duration 12 $cfg \
  --dut-cmd "$fw --link can --can-iface {tty}" --report-json $out/s5.json > $out/s5_rig.log 2>&1
rc=$?
wait $inj
grep -E "warn|bus-off|down|up" $out/s5_rig.log | head -20
# Exit 1 is the fall (the rig's default criterion); what is judged here is the recovery.
[ $rc -le 1 ] && $S/hil-can-check json $out/s5.json interrupted==0 balance.plant_time_s\>=11.99 \
  can.bus_off==1 can.restarts==1 can.error_frames==2 can.netdown\>=1 link.hangups\>=2 \
  link.reconnects\>=2 dut_latency.count\>1500
r5=$?
[ $rc -le 1 ] || cat $out/s5_rig.log
result "bus-off + interface down/up (vcan2)" $r5

# 6. the cart-pendulum (cart_qemu.toml, 1 kHz) over vcan3, classic CAN, from 3 deg. Its firmware
#    controls at 100 Hz (10 ms, the paper's rate), so 500 Hz sensor frames give it 5 per period.
#    Judged as the e2e test does over a pty: balanced within 0.4 deg (the threshold reaches the
#    report), no end stop hit (cart travel or pendulum stops), a clean link, the DUT never silent.
ip link add dev vcan3 type vcan && ip link set vcan3 up
$S/hil-rig --plant cart_pendulum --plant-config $S/cart_qemu.toml --sensor-rate-hz 500 --telemetry-rate-hz 500 \
  --initial-angle-deg 3 --balance-threshold 0.4 $rt --link can --can-iface vcan3 --can-bitrate 500000 \
  --can-dut-rate-hz 100 --duration 6 \
  --dut-cmd "$S/hil-fw --priority 10 --plant cart_pendulum --plant-config $S/cart_qemu.toml --link can --can-iface {tty}" \
  --report-json $out/s6.json > $out/s6_rig.log 2>&1
rc=$?
grep -E "CAN bus load|warn" $out/s6_rig.log
[ $rc -eq 0 ] && $S/hil-can-check json $out/s6.json balance.threshold==0.4 balance.max_abs\>2.9 \
  balance.last_time_above_threshold_s\<2 balance.max_abs_window\<0.4 balance.plant_time_s\>=5.99 interrupted==0 \
  plant_quantities.end_stop_hits.max_abs==0 link.frames_bad==0 event_counts.dut_silent==0 \
  dut_plant.refused==0 dut_latency.count\>450 can.error_frames==0
r6=$?
[ $r6 -eq 0 ] || cat $out/s6_rig.log
result "cart-pendulum closed loop (classic CAN, vcan3)" $r6

# 7. the two-wheeled robot (robot_qemu.toml: motor 2, 1 kHz) over vcan4 in CAN FD mode, from
#    5 deg, with the corrected controller (lqr, 10 ms): its 9 sensor channels go in one 64-byte FD
#    message per frame (classic CAN would take 9). Balanced within the robot's own threshold
#    (1 deg, its encoders' quantum: the default, not passed), a clean link, the DUT never silent.
#    8 s: in the guest it settles below 1 deg after 1.2..1.5 s (0.8 s over a pty on the host), then
#    holds a lean cycle of up to ~0.5 deg, judged over the second half (4..8 s). Its plant is the
#    costliest (~0.51 ms of each 1 ms cycle in the guest): fewer than 5 % skipped periods, or the
#    plant ran slower than the firmware's clock (a robot that falls for that reason says so here).
ip link add dev vcan4 type vcan && ip link set vcan4 mtu 72 && ip link set vcan4 up
$S/hil-rig --plant two_wheeled_robot --plant-config $S/robot_qemu.toml --sensor-rate-hz 500 --telemetry-rate-hz 500 \
  --initial-angle-deg 5 $rt --link can --can-iface vcan4 --can-fd --can-bitrate 1000000 --can-data-bitrate 4000000 \
  --can-dut-rate-hz 100 --duration 8 \
  --dut-cmd "$S/hil-fw --priority 10 --plant two_wheeled_robot --controller lqr --plant-config $S/robot_qemu.toml --link can --can-iface {tty} --can-fd" \
  --report-json $out/s7.json > $out/s7_rig.log 2>&1
rc=$?
grep -E "CAN bus load|warn" $out/s7_rig.log
[ $rc -eq 0 ] && $S/hil-can-check json $out/s7.json balance.threshold==1 balance.max_abs\>4.9 \
  balance.last_time_above_threshold_s\<3 balance.max_abs_window\<1 balance.plant_time_s\>=7.99 interrupted==0 \
  link.frames_bad==0 event_counts.dut_silent==0 dut_plant.refused==0 dut_latency.count\>600 can.fd==1 \
  can.error_frames==0 loop.skipped_periods\<400
r7=$?
[ $r7 -eq 0 ] || cat $out/s7_rig.log
result "two-wheeled robot closed loop (CAN FD, vcan4)" $r7

exit $failed
