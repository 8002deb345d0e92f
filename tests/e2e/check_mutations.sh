#!/usr/bin/env bash
# Mutation check: hil-fw with a deliberate defect must fail exactly the scenarios meant to catch
# it (docs/scenarios.md, "Mutation matrix"). Seven scenarios of the rwp library, five mutants of
# the firmware with its 30 deg fall cut-off:
#   sign       the duty's sign flipped      -> every balance scenario fails; the timing one and the
#                                               negative ones (which must fall anyway) pass
#   half_gain  the duty halved              -> the noisy-encoder scenario (bound 3 deg) fails, and
#                                               from 5 deg it swings to 30 deg: the cut-off trips
#   late       answers 3 ms late            -> only the timing scenario (response p99 2.5 ms) fails
#   no_trip    the cut-off left out         -> only the fall scenario (motor off for 2 s) fails
#   no_saturation  Q15 without a clamp: a duty of +1 or more wraps to about -1 -> every scenario
#                  that drives the motor to its rail (as measured: see docs/scenarios.md)
#   check_mutations.sh HIL_RIG SOURCE_DIR ARTIFACT_DIR
set -euo pipefail
rig=$1 src=$2 art=$3/mutations
rm -rf "$art"
mkdir -p "$art/suite"
for s in lqr_5deg dut_timing fault_sensor_noise fault_duty_clamp fault_link_delay fault_duty_inverted \
  trip_on_fall; do
  cp "$src/config/scenarios/rwp/$s.toml" "$art/suite/"
done
fw="hil-fw --device {tty} --plant rwp --trip-deg 30"
declare -A expect=(
  [sign]="fault_duty_clamp fault_link_delay fault_sensor_noise lqr_5deg"
  [half_gain]="fault_sensor_noise lqr_5deg"
  [late]="dut_timing"
  [no_trip]="trip_on_fall"
  [no_saturation]="fault_duty_clamp fault_link_delay fault_sensor_noise lqr_5deg"
)
declare -A cmd=(
  [sign]="$fw --defect sign"
  [half_gain]="$fw --defect half_gain"
  [late]="$fw --inject-delay-us 3000"
  [no_trip]="$fw --defect no_trip"
  [no_saturation]="$fw --defect no_saturation"
)
status=0
for m in sign half_gain late no_trip no_saturation; do
  rc=0
  "$rig" test "$art/suite" --out "$art/$m" --name "mutant-$m" --dut-cmd "${cmd[$m]}" >"$art/$m.log" 2>&1 || rc=$?
  # A run the rig could not judge (exit 3: the shared host overloaded it, docs/scenarios.md "When
  # the rig does not judge") says nothing about the mutant: it runs once more, alone, and its
  # second exit code counts (seen in CI on 2026-12-25: 1.19 % late cycles > 1 %).
  : >"$art/$m.retried"
  python3 -c "
import json, sys
for r in json.load(open(sys.argv[1]))['runs']:
    if r['verdict']['exit_code'] == 3:
        print(r['file'], r['scenario'])" "$art/$m/suite.json" |
    while read -r file name; do
      again=0
      "$rig" --scenario "$file" --dut-cmd "${cmd[$m]}" </dev/null >"$art/$m-$name.retry.log" 2>&1 || again=$?
      echo "RETRY: mutant $m, $name not judged (exit 3); once more: exit $again"
      echo "$name $again" >>"$art/$m.retried"
    done
  failed=$(python3 -c "
import json, sys
again = dict(line.split() for line in open(sys.argv[2]) if line.strip())
s = json.load(open(sys.argv[1]))
codes = {r['scenario']: int(again.get(r['scenario'], r['verdict']['exit_code'])) for r in s['runs']}
print(' '.join(sorted(n for n, c in codes.items() if c != 0)))" "$art/$m/suite.json" "$art/$m.retried")
  if awk '$2 != 0 && $2 != 1' "$art/$m.retried" | grep -q .; then
    echo "FAIL: mutant $m: a scenario the rig could not judge twice: $(cat "$art/$m.retried")" >&2
    status=1
  fi
  echo "mutant $m: exit $rc, failed: ${failed:-none}"
  if [ "$failed" != "${expect[$m]}" ] || [ "$rc" -ne 1 ]; then
    echo "FAIL: mutant $m should fail exactly: ${expect[$m]} (exit 1)" >&2
    cat "$art/$m.log" >&2
    status=1
  fi
done
exit $status
