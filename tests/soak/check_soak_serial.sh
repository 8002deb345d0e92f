#!/usr/bin/env bash
# hil-soak over a serial link: the rig on one end of a null-modem cable between two ptys
# (tests/e2e/pty_wire.py null-modem), the firmware on the other, as a board on a USB-UART would be.
# A 20 s soak must pass, and the rig's report must show the serial device and frames both ways.
#   check_soak_serial.sh HIL_SOAK SOURCE_DIR ARTIFACT_DIR
set -euo pipefail
soak=$1 src=$2 art=$3/soak-serial
rm -rf "$art"
mkdir -p "$art"
python3 "$src/tests/e2e/pty_wire.py" null-modem >"$art/bridge.txt" &
bridge=$!
trap 'kill $bridge 2>/dev/null || true' EXIT
for _ in $(seq 50); do [ -s "$art/bridge.txt" ] && break; sleep 0.1; done
read -r rig_end fw_end <"$art/bridge.txt"
bindir=$(dirname "$soak")
cat >"$art/soak.toml" <<TOML
[run]
duration_s = 20
sample_interval_s = 2
link = "serial"
device = "$rig_end"
dut_cmd = "$bindir/hil-fw --device $fw_end --plant rwp --rig-timeout 3600"
rig_args = ["--plant", "rwp", "--initial-angle-deg", "3"]
[analysis]
warmup_s = 5
interval_s = 10
[thresholds]
link_bad_frames_max = 0
dut_alive_fraction_min = 0.5
require_clean_exit = true
TOML
rc=0
"$soak" run --config "$art/soak.toml" --out "$art/run" >"$art/soak.log" 2>&1 || rc=$?
cat "$art/run/soak-report.md" 2>/dev/null | head -40 || true
python3 - "$art/run/rig.json" "$rig_end" "$rc" <<'PY' || { tail -30 "$art/soak.log"; exit 1; }
import json, sys
r = json.load(open(sys.argv[1]))
rc = int(sys.argv[3])
# A soak fails when the rig did not exit 0; a rig on an overloaded host (a sanitizer build beside
# other tests) exits 3, not judged (docs/scenarios.md): that is not about the serial link.
overloaded = r.get("real_time", {}).get("kept") is False and r["verdict"]["exit_code"] == 3
assert rc == 0 or (rc == 1 and overloaded), f"the serial soak exited {rc}, rig verdict {r['verdict']}"
rig, link = r["rig"], r["link"]
assert rig["link"] == "serial" and rig["link_path"] == sys.argv[2], rig
assert link["frames_received"] > 1000 and link["frames_sent"] > 10000, link
print("serial soak: rig on", rig["link_path"], "received", link["frames_received"], "frames")
PY
