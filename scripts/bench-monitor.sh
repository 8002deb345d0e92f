#!/usr/bin/env bash
# Benchmark of the monitor path: telemetry latency rig -> monitor (p50/p99/max: receive time at the
# monitor's dds_take minus the sample's rig_time_ns, same host, same CLOCK_MONOTONIC) and the CPU
# used by hil-monitor (getrusage, user + system, % of one CPU over its run) at 1 kHz and 10 kHz
# telemetry, with the reference firmware closing the loop.
# Reference in the same run: the same monitor fed by hil-telemetry-burst, a bare publisher (one
# dds_write per sample from its own timer, no rig loop, no queue), at the same rate. The ratios
# rig / bare say what the rig's path (loop queue, publisher thread's polling) adds to DDS itself.
#   scripts/bench-monitor.sh [SECONDS per rate, default 20] [extra hil-monitor options...]
# Prints two lines per rate and the ratios; the reports stay in out/bench-monitor/.
set -euo pipefail
cd "$(dirname "$0")/.."
bin=${BIN_DIR:-build/bin}
secs=${1:-20}
shift || true
out=out/bench-monitor
mkdir -p "$out"
summary() {  # monitor report, rig name, rate, label
  python3 - "$@" <<'PY'
import json, sys
m = json.load(open(sys.argv[1])); r = m["rigs"][sys.argv[2]]; l = r["latency_ns"]
print(f"{int(sys.argv[3]):>6} Hz {sys.argv[4]:<5}: {r['samples_received']} samples, gaps {r['gap_events']} "
      f"({r['missing_samples']} missing), latency rig->monitor p50 {l['p50']/1e3:.1f} us, "
      f"p99 {l['p99']/1e3:.1f} us, max {l['max']/1e3:.1f} us; hil-monitor CPU "
      f"{m['cpu']['percent_of_one_cpu']:.1f} % of one CPU")
PY
}
for rate in 1000 10000; do
  name="bench-$$-$rate"
  "$bin/hil-monitor" --dds-config config/dds-loopback.xml --rig "$name" --exit-on-end-of-run \
    --idle-timeout 10 --quiet --report-json "$out/monitor-$rate.json" "$@" >"$out/monitor-$rate.log" 2>&1 &
  mon=$!
  "$bin/hil-rig" --rig-name "$name" --link pty --dut-cmd "$bin/hil-fw --device {tty}" \
    --duration "$secs" --telemetry-rate-hz "$rate" --dds-config config/dds-loopback.xml \
    --wait-for-monitor 20 --publisher-priority 10 --quiet --report-json "$out/rig-$rate.json" >"$out/rig-$rate.log" 2>&1
  wait "$mon"
  summary "$out/monitor-$rate.json" "$name" "$rate" rig

  bare="bare-$$-$rate"
  "$bin/hil-monitor" --dds-config config/dds-loopback.xml --rig "$bare" --exit-on-end-of-run \
    --idle-timeout 10 --quiet \
    --report-json "$out/monitor-bare-$rate.json" "$@" >"$out/monitor-bare-$rate.log" 2>&1 &
  mon=$!
  "$bin/hil-telemetry-burst" --dds-config config/dds-loopback.xml --rig "$bare" \
    --count "$((rate * secs))" --rate-hz "$rate" --match-timeout 20 >"$out/burst-$rate.log" 2>&1
  wait "$mon"
  summary "$out/monitor-bare-$rate.json" "$bare" "$rate" bare
  python3 - "$out/monitor-$rate.json" "$name" "$out/monitor-bare-$rate.json" "$bare" <<'PY'
import json, sys
rig = json.load(open(sys.argv[1]))["rigs"][sys.argv[2]]["latency_ns"]
bare = json.load(open(sys.argv[3]))["rigs"][sys.argv[4]]["latency_ns"]
print("         ratio rig/bare: " + ", ".join(f"{k} {rig[k] / bare[k]:.2f}" for k in ("p50", "p99", "max")))
PY
done
