#!/usr/bin/env bash
# hil-rig selftest against a loopback plug on a pty (tests/e2e/pty_wire.py loopback): every frame back
# (exit 0, its round trip and burst reported, the JSON written), a plug that flips one byte in
# every 10th frame (exit 1, the bad CRCs counted), no plug (exit 5 within the timeouts, with the
# hint), SIGINT while waiting (exit 130 at once), and bad options refused before anything is opened (exit 2).
#   check_selftest.sh HIL_RIG SOURCE_DIR ARTIFACT_DIR
set -euo pipefail
rig=$1 src=$2 art=$3/selftest
rm -rf "$art"
mkdir -p "$art"
pids=()
trap 'kill "${pids[@]}" 2>/dev/null || true' EXIT
plug() {  # plug MODE [N]: starts a loopback, sets $tty to its device
  python3 "$src/tests/e2e/pty_wire.py" loopback "$@" >"$art/plug.$1" &
  pids+=($!)
  for _ in $(seq 50); do [ -s "$art/plug.$1" ] && break; sleep 0.1; done
  tty=$(head -1 "$art/plug.$1")
  [ -e "$tty" ] || { echo "FAIL: no pty from pty_wire.py loopback $*" >&2; exit 1; }
}
expect_rc() {  # expect_rc WANT NAME COMMAND...
  local want=$1 name=$2 rc=0
  shift 2
  "$@" >"$art/$name.out" 2>&1 || rc=$?
  cat "$art/$name.out"
  [ "$rc" -eq "$want" ] || { echo "FAIL: $name exited $rc (want $want)" >&2; exit 1; }
}

plug echo
expect_rc 0 good "$rig" selftest --device "$tty" --count 300 --burst 100 --report-json "$art/good.json"
grep -q "echo          : 300 of 300 frames back unchanged (lost 0, changed 0, decode errors 0" "$art/good.out"
grep -q "burst         : 100 of 100 frames back" "$art/good.out"
grep -q "round trip    : p50" "$art/good.out"
python3 - "$art/good.json" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
assert j["echoed"] == 300 and j["lost"] == 0 and j["exit_code"] == 0, j
assert j["round_trip_ns"]["count"] == 300 and 0 < j["round_trip_ns"]["p50"] <= j["round_trip_ns"]["max"], j
assert j["pty"] is True and j["burst_echoed"] == 100, j
PY

plug corrupt 10
expect_rc 1 corrupt "$rig" selftest --device "$tty" --count 100 --burst 0
grep -q "echo          : 90 of 100 frames back unchanged (lost 10, changed 0, decode errors 10" "$art/corrupt.out"

plug silent
start=$(date +%s%N)
expect_rc 5 silent "$rig" selftest --device "$tty" --count 100 --timeout-ms 50
grep -q "NO ECHO: is TX wired to RX?" "$art/silent.out"
ms=$(( ($(date +%s%N) - start) / 1000000 ))
[ "$ms" -lt 3000 ] || { echo "FAIL: no echo took $ms ms to report (10 frames x 50 ms)" >&2; exit 1; }

# Ctrl-C while it waits for an echo that never comes: exit 130 at once, not after the timeout.
start=$(date +%s%N)
rc=0
"$rig" selftest --device "$tty" --timeout-ms 20000 >"$art/interrupted.out" 2>&1 &
pid=$!
sleep 0.5
kill -INT $pid
wait $pid || rc=$?
ms=$(( ($(date +%s%N) - start) / 1000000 ))
[ "$rc" -eq 130 ] || { cat "$art/interrupted.out"; echo "FAIL: SIGINT exited $rc (want 130)" >&2; exit 1; }
[ "$ms" -lt 3000 ] || { echo "FAIL: SIGINT took $ms ms" >&2; exit 1; }

expect_rc 2 no_device "$rig" selftest
grep -q -- "--device: missing" "$art/no_device.out"
expect_rc 2 bad_timeout "$rig" selftest --device "$tty" --timeout-ms nan
expect_rc 2 bad_baud "$rig" selftest --device "$tty" --baud 12345
[ ! -e "$art/never.json" ]
expect_rc 2 bad_count "$rig" selftest --device "$tty" --count 0 --report-json "$art/never.json"
[ ! -e "$art/never.json" ] || { echo "FAIL: a refused run wrote its report" >&2; exit 1; }
echo "selftest: loopback passes, a corrupting plug fails, no plug is exit 5, bad options exit 2"
