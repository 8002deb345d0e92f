#!/usr/bin/env bash
# Benchmark of the monitor path: telemetry latency rig -> monitor (p50/p99/max: receive time at the
# monitor's dds_take minus the sample's rig_time_ns, same host, same CLOCK_MONOTONIC) and the CPU
# used by hil-monitor (getrusage, user + system, % of one CPU over its run) at 1 kHz and 10 kHz
# telemetry, with the reference firmware closing the loop.
#   scripts/bench-monitor.sh [SECONDS per rate, default 20] [extra hil-monitor options...]
# Prints one line per rate; the reports stay in out/bench-monitor/.
set -euo pipefail
cd "$(dirname "$0")/.."
bin=${BIN_DIR:-build/bin}
secs=${1:-20}
shift || true
out=out/bench-monitor
mkdir -p "$out"
for rate in 1000 10000; do
  name="bench-$$-$rate"
  "$bin/hil-monitor" --dds-config config/dds-loopback.xml --rig "$name" --exit-on-end-of-run \
    --idle-timeout 10 --quiet --report-json "$out/monitor-$rate.json" "$@" >"$out/monitor-$rate.log" 2>&1 &
  mon=$!
  "$bin/hil-rig" --rig-name "$name" --link pty --dut-cmd "$bin/hil-fw --link {tty}" \
    --duration "$secs" --telemetry-rate-hz "$rate" --dds-config config/dds-loopback.xml \
    --wait-for-monitor 20 --quiet --report-json "$out/rig-$rate.json" >"$out/rig-$rate.log" 2>&1
  wait "$mon"
  python3 - "$out/monitor-$rate.json" "$name" "$rate" <<'PY'
import json, sys
m = json.load(open(sys.argv[1])); r = m["rigs"][sys.argv[2]]; l = r["latency_ns"]
print(f"{int(sys.argv[3]):>6} Hz: {r['samples_received']} samples, gaps {r['gap_events']} "
      f"({r['missing_samples']} missing), latency rig->monitor p50 {l['p50']/1e3:.1f} us, "
      f"p99 {l['p99']/1e3:.1f} us, max {l['max']/1e3:.1f} us; hil-monitor CPU "
      f"{m['cpu']['percent_of_one_cpu']:.1f} % of one CPU")
PY
done
