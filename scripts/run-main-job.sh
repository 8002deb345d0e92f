#!/usr/bin/env bash
# README command 1: the rig against the reference firmware, with the monitor.
# hil-monitor starts first and waits; hil-rig starts hil-fw on the far side of a pty, waits for the
# monitor to match, runs the reaction-wheel pendulum from 5 degrees for DURATION seconds (default
# 10) and prints its report; the monitor prints its own (telemetry rate, sequence gaps, latency).
# Reports as JSON land in out/.
set -euo pipefail
cd "$(dirname "$0")/.."
duration=${1:-10}
scripts/install-deps.sh
scripts/build.sh
mkdir -p out
dds=config/dds-loopback.xml
# --start-timeout: a rig that never publishes cannot leave the monitor (and this script) waiting.
build/bin/hil-monitor --dds-config "$dds" --rig main --exit-on-end-of-run --quiet \
  --start-timeout 30 --report-json out/monitor.json > out/monitor.txt 2>&1 &
monitor_pid=$!
# Ctrl-C or a kill of this script stops the monitor too. SIGTERM, since a background job of a
# script starts with SIGINT ignored, and one sent before the monitor set up its handling is lost.
trap 'kill -TERM "$monitor_pid" 2>/dev/null || true' INT TERM
rig_status=0
build/bin/hil-rig --rig-name main --plant rwp --link pty \
  --dut-cmd "build/bin/hil-fw --device {tty}" --duration "$duration" --initial-angle-deg 5 \
  --dds-config "$dds" --wait-for-monitor 10 --report-json out/rig.json || rig_status=$?
# A rig that failed at start-up (a bad option or preset) sends no end of run: stop the monitor.
if [ "$rig_status" -ne 0 ]; then kill -TERM "$monitor_pid" 2>/dev/null || true; fi
monitor_status=0
wait "$monitor_pid" || monitor_status=$?
echo
cat out/monitor.txt
echo
echo "JSON reports: out/rig.json, out/monitor.json"
exit $((rig_status != 0 ? rig_status : monitor_status))
