#!/usr/bin/env bash
# A Cortex-M firmware image in the loop: hil-rig runs a scenario with the image under qemu
# (hil-mcu, the lm3s6965evb board unless BOARD is set) as its DUT, over a pty that the rig cannot
# tell from a USB-UART. The scenario's verdict is the test's; the firmware's own console (UART1)
# is checked for what it counted.
#   check_mcu_in_the_loop.sh BIN_DIR SOURCE_DIR ARTIFACT_DIR CASE
# CASE: rwp_lqr_5deg | rwp_swing_up | cart | robot_paper_falls | rwp_m4f | link_faults | rig_silent
set -euo pipefail
bin=$1 src=$2 case=$4 art=$3/mcu-in-the-loop/$4
rm -rf "$art" && mkdir -p "$art"
lib=$src/config/scenarios
console=$art/console.log

# The newest value of a counter in the console's status lines (after the last boot line).
counter() { awk -v key="$1" '/hil-mcu: boot/ {v = ""} /hil-mcu: (status|rig_)/ {
  for (i = 1; i <= NF; ++i) { split($i, kv, "="); if (kv[1] == key) v = kv[2] } } END {print v}' "$2"; }
decode_errors() {
  local total=0
  for k in crc_errors cobs_errors length_errors unknown_type version_errors value_errors oversize; do
    total=$((total + $(counter "$k" "$1")))
  done
  echo "$total"
}
# One scenario against IMAGE (extra hil-rig options after it); the rig's exit code must be 0.
run() {
  local scenario=$1 image=$2
  shift 2
  local rc=0
  "$bin/hil-rig" --scenario "$scenario" --no-telemetry --report-json "$art/report.json" \
    --dut-cmd "hil-mcu --board ${BOARD:-lm3s6965evb} --image $image --device {tty} --console $console" \
    "$@" >"$art/rig.log" 2>&1 || rc=$?
  grep -E "balance|frames|DUT latency|verdict|criterion" "$art/rig.log" || true
  grep "hil-mcu: boot" "$console" | tail -1
  tail -1 "$console"
  [ "$rc" -eq 0 ] || { echo "FAIL: hil-rig exited $rc with $image on $(basename "$scenario")" >&2; exit 1; }
}
no_bad_frames() {
  local bad errors
  bad=$(python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['link']['frames_bad'])" "$art/report.json")
  errors=$(decode_errors "$console")
  [ "$bad" -eq 0 ] && [ "$errors" -eq 0 ] ||
    { echo "FAIL: bad frames: the rig $bad, the firmware $errors" >&2; exit 1; }
}

case $case in
  rwp_lqr_5deg)  # seed 000: below 0.5 deg within 2 s and to the end of 10 s, 0 bad frames
    run "$lib/rwp/lqr_5deg.toml" rwp_lqr
    no_bad_frames ;;
  rwp_swing_up)  # from hanging: swings up and holds from 15 s to the end
    run "$lib/rwp/swing_up.toml" rwp_swing_up
    no_bad_frames ;;
  cart)  # seed 001's nominal run on the cart image
    run "$lib/cart_pendulum/nominal_3deg.toml" cart_state_feedback
    no_bad_frames ;;
  robot_paper_falls)  # seed 002: the paper's controller falls (the scenario's must_fall)
    run "$lib/two_wheeled_robot/paper_pid_falls_motor2.toml" robot_paper
    no_bad_frames ;;
  rwp_m4f)  # the Cortex-M4F board: its CMSDK UART carries 200 sensor frames/s under qemu
    BOARD=mps2-an386 run "$lib/rwp/lqr_5deg.toml" rwp_lqr --sensor-rate-hz 200
    no_bad_frames ;;
  link_faults)  # garbage, then CRC errors: counted by the firmware, survived, still balanced
    run "$src/tests/firmware/data/mcu_garbage_and_crc.toml" rwp_lqr
    crc=$(counter crc_errors "$console") errors=$(decode_errors "$console")
    [ "$crc" -gt 0 ] && [ "$errors" -gt "$crc" ] ||
      { echo "FAIL: the firmware counted crc_errors=$crc, decode errors=$errors" >&2; exit 1; } ;;
  rig_silent)  # the rig silent for 3 s (> the firmware's 2 s): counted, survived, swings up again
    run "$src/tests/firmware/data/mcu_rig_silent.toml" rwp_swing_up
    lost=$(counter rig_lost "$console") back=$(counter rig_back "$console")
    [ "$lost" -eq 1 ] && [ "$back" -eq 1 ] ||
      { echo "FAIL: the firmware counted rig_lost=$lost rig_back=$back (want 1 and 1)" >&2; exit 1; } ;;
  *) echo "usage: check_mcu_in_the_loop.sh BIN_DIR SOURCE_DIR ARTIFACT_DIR CASE" >&2; exit 2 ;;
esac
echo "PASS: $case"
