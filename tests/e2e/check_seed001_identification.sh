#!/usr/bin/env bash
# Seed 001's identification experiment end to end (scripts/identify-seed001.sh): the rig runs the
# cart with the reference firmware and a PRBS for 30 s, hil-model identifies the models, and they
# must find the emulator's true poles (the thresholds below, with the figures measured).
#   check_seed001_identification.sh BIN_DIR SOURCE_DIR ARTIFACT_DIR
set -euo pipefail
bin=$1 src=$2 art=$3/seed001-identification
rm -rf "$art"
HIL_BIN=$bin "$src/scripts/identify-seed001.sh" --out "$art" </dev/null
/usr/bin/python3 - "$art" <<'PY'
import json, sys
art = sys.argv[1]
fails = []
def rows(name):
    return {r["model"]: r for r in json.load(open(f"{art}/{name}-comparison.json"))["models"]}
# From the duty (the paper's input): AIC must see the servo loop (4 poles), and place the
# pendulum's unstable pole to 0.5 % and every true pole to 6 % (measured: 0.14 %, 3.7-4.3 %).
best = json.load(open(f"{art}/duty-arx-sweep.json"))["best_by_aic"]
duty = rows("duty")
b = duty[best]
print(f"duty -> y: AIC picks {best}: unstable pole {b['unstable_pole']:.5f} (true 1.06349), "
      f"true-pole error {100 * b['pole_error']:.2f} %")
if not best.startswith("arx4"):
    fails.append(f"duty -> y: AIC picked {best}, not a 4th-order model")
if abs(b["unstable_pole"] / 1.0634925 - 1) > 0.005:
    fails.append("duty -> y: the unstable pole is off by more than 0.5 %")
if b["pole_error"] > 0.06:
    fails.append("duty -> y: a true pole is off by more than 6 %")
# From the cart position: the pendulum Gp alone, the paper's ARX221 must find its two poles to
# 0.5 % (measured 0.04 %).
x = rows("x_m")["arx221"]
print(f"x -> y: arx221 poles {x['poles']} (true 1.0635, 0.9403), "
      f"true-pole error {100 * x['pole_error']:.3f} %")
if x["pole_error"] > 0.005:
    fails.append("x -> y: arx221's poles are off by more than 0.5 %")
if fails:
    sys.exit("FAIL: " + "; ".join(fails))
print("PASS")
PY
