#!/usr/bin/env bash
# Seed 001's identification experiment end to end (scripts/identify-seed001.sh): the rig runs the
# cart with the reference firmware and a PRBS for 30 s, hil-model identifies the models, and the
# model AIC picks must match the emulator's true linearisation: its unstable pole (the inverted
# pendulum, z = 1.0635) to 0.5 %, every pole to 3 %, the frequency response over 0.1-10 Hz to 5 %.
#   check_seed001_identification.sh BIN_DIR SOURCE_DIR ARTIFACT_DIR
set -euo pipefail
bin=$1 src=$2 art=$3/seed001-identification
rm -rf "$art"
HIL_BIN=$bin "$src/scripts/identify-seed001.sh" --out "$art" </dev/null
/usr/bin/python3 - "$art" <<'PY'
import json, sys
art = sys.argv[1]
c = json.load(open(f"{art}/comparison.json"))
best = json.load(open(f"{art}/arx-sweep.json"))["best_by_aic"]
rows = {r["model"]: r for r in c["models"]}
for name in ("arx221", "armax2211", "armax3311", best):
    if name not in rows:
        sys.exit(f"FAIL: no comparison row for {name}")
b = rows[best]
print(f"best by AIC: {best}: unstable pole {b['unstable_pole']:.5f} (true 1.06349), nearest-pole "
      f"error {100 * b['pole_error']:.2f} %, frequency response error {100 * b['freq_error']:.2f} %")
fails = []
if abs(b["unstable_pole"] / 1.0634925 - 1) > 0.005:
    fails.append("the unstable pole is off by more than 0.5 %")
if b["pole_error"] > 0.03:
    fails.append("a pole is off by more than 3 %")
if b["freq_error"] > 0.05:
    fails.append("the frequency response is off by more than 5 %")
if fails:
    sys.exit("FAIL: " + "; ".join(fails))
print("PASS")
PY
