#!/usr/bin/env bash
# The controller core on both builds gives the same actuator sequence for the same sensor frames:
# hil-fw (x86-64, glibc) drives the plant emulator in lock step (one frame, then its answer) and
# the frames are recorded; the Cortex-M image (arm-none-eabi, newlib, soft double) gets the same
# frames under qemu; the duties (Q15, as on the wire) must be equal bit for bit. A hil-fw with a
# deliberate defect must not be equal (the comparison can fail).
#   check_mcu_replay.sh BIN_DIR SOURCE_DIR ARTIFACT_DIR
set -euo pipefail
bin=$1 plants=$2/config/plants art=$3/mcu-replay
rm -rf "$art" && mkdir -p "$art"
replay=$bin/replay_dut
fw() { echo "$bin/hil-fw --device {tty} --plant $1 --plant-config $plants/$2 --controller $3 --trigger sensor --sensor-frames-per-control 1 $4"; }
mcu() { echo "$bin/hil-mcu --image $1_sensor_trigger --device {tty} --console $art/$1.console"; }
fail=0
printf '%-22s %7s %16s %s\n' image frames distinct_duties verdict
# The images are configured from the plants' default presets; the robot's record runs on the
# motor-2 preset (the first motor cannot hold it), whose sensors are the same.
# plant preset controller image initial_angle_deg control_periods min_distinct_duties (the
# paper's robot PID saturates at its 6 V most of the time)
while read -r plant preset controller image angle periods min_distinct; do
  "$replay" record "$plant" "$plants/$preset" "$angle" "$periods" "$art/$image.hil-fw.csv" \
    "$(fw "$plant" "$preset" "$controller" "")"
  "$replay" replay "$art/$image.hil-fw.csv" "$art/$image.mcu.csv" "$(mcu "$image")"
  distinct=$(awk -F, '{print $NF}' "$art/$image.hil-fw.csv" | sort -u | wc -l)
  rows=$(wc -l <"$art/$image.hil-fw.csv")
  if cmp -s "$art/$image.hil-fw.csv" "$art/$image.mcu.csv"; then
    verdict="identical"
  else
    verdict="DIFFERENT: $(diff "$art/$image.hil-fw.csv" "$art/$image.mcu.csv" | head -3 | tr '\n' ' ')"
    fail=1
  fi
  # A sequence that barely moves would prove little.
  [ "$distinct" -ge "$min_distinct" ] || { verdict="$verdict; only $distinct distinct duties"; fail=1; }
  printf '%-22s %7s %16s %s\n' "$image" "$rows" "$distinct" "$verdict"
done <<'LIST'
rwp rwp.toml lqr rwp_lqr 5 1000 500
rwp rwp.toml swing_up rwp_swing_up 180 3000 1000
cart_pendulum cart_pendulum.toml state_feedback cart_state_feedback 3 1000 400
two_wheeled_robot two_wheeled_robot_motor2.toml lqr robot_lqr 5 1000 500
two_wheeled_robot two_wheeled_robot_motor2.toml paper robot_paper 0.5 1000 30
LIST
# The same frames to a hil-fw whose duty is halved: the comparison must see it.
"$replay" replay "$art/rwp_lqr.hil-fw.csv" "$art/rwp_lqr.half_gain.csv" "$(fw rwp rwp.toml lqr "--defect half_gain")"
if cmp -s "$art/rwp_lqr.hil-fw.csv" "$art/rwp_lqr.half_gain.csv"; then
  echo "FAIL: hil-fw --defect half_gain replayed the same duties: the comparison sees nothing" >&2
  fail=1
fi
[ "$fail" -eq 0 ] || { echo "FAIL: the builds differ (files in $art)" >&2; exit 1; }
echo "PASS: every image answered the recorded frames bit for bit as hil-fw did"
