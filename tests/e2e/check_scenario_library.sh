#!/usr/bin/env bash
# The shipped scenario library (config/scenarios) against the reference firmware, as one suite:
# every scenario passes (the negative ones by their must_fall criterion), the JUnit file validates
# against the vendored schema, the suite and a run page render in headless Chromium (screenshots
# kept under ARTIFACT_DIR/scenario-library). Then a suite with one bad file runs nothing (exit 2).
#   check_scenario_library.sh HIL_RIG SOURCE_DIR ARTIFACT_DIR
set -euo pipefail
rig=$1 src=$2 art=$3/scenario-library
command -v xmllint >/dev/null || { echo "FAIL: xmllint not found (scripts/install-deps.sh)" >&2; exit 1; }
rm -rf "$art"  # this test's own artefacts from an earlier run
mkdir -p "$art"
out=$art/suite
rc=0
"$rig" test "$src/config/scenarios" --out "$out" --name scenario-library || rc=$?
# A scenario that failed its criteria (exit 1) or could not be judged (exit 3: the host overloaded
# the rig) runs once more, alone, and must pass then. The reference hil-fw is a Linux process on a
# shared 2-core VM, and a stall of it (26 and 188 ms seen; an MCU has none) can push a limit cycle
# over its tolerance (the motor-2 robot: 0.35-0.49 deg, 1.16 deg once in CI, 2026-12-18). Both
# results and the first run's DUT latency are printed; a defect fails both runs. Other exit codes
# (2, 5, 6, 130) are not retried.
retried=$art/retried
if [ "$rc" -eq 1 ] || [ "$rc" -eq 3 ]; then
  mkdir -p "$retried"
  python3 - "$out" >"$art/failed.txt" <<'PY'
import json, pathlib, sys
out = pathlib.Path(sys.argv[1])
for run in json.load(open(out / "suite.json"))["runs"]:
    if run["verdict"]["exit_code"] in (1, 3):
        lat = json.load(open(out / run["report"]))["dut_latency"]
        print(run["file"], pathlib.Path(run["report"]).stem, lat["max_us"], lat["p99_us"])
PY
  rc=0
  while read -r file name max_us p99_us; do
    echo "RETRY: $name failed or was not judged (its DUT latency p99 $p99_us us, max $max_us us); running it once more"
    again=0
    "$rig" --scenario "$file" --report-json "$retried/$name.json" </dev/null >"$retried/$name.log" 2>&1 || again=$?
    grep -E "criterion|verdict|DUT latency" "$retried/$name.log" || true
    [ "$again" -eq 0 ] || { echo "FAIL: $name failed again (exit $again)" >&2; rc=1; }
  done <"$art/failed.txt"
  [ -s "$art/failed.txt" ] || rc=1
fi
[ "$rc" -eq 0 ] || { echo "FAIL: the library suite exited $rc (want 0, or 1/3 with every such scenario passing once more)" >&2; exit 1; }
files=$(find "$src/config/scenarios" -name '*.toml' | wc -l)
total=$(python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['total'])" "$out/suite.json")
[ "$files" -eq "$total" ] || { echo "FAIL: $total runs for $files scenario files" >&2; exit 1; }
# Every negative scenario passed by its must_fall criterion, not by having none.
python3 - "$out" <<'PY'
import json, pathlib, sys
out = pathlib.Path(sys.argv[1])
negatives = 0
retried = out.parent / "retried"
for run in json.load(open(out / "suite.json"))["runs"]:
    again = retried / run["report"]
    r = json.load(open(again if run["verdict"]["exit_code"] in (1, 3) else out / run["report"]))
    kinds = {c["kind"]: c for c in r["criteria"]}
    assert r["criteria"], f"{run['scenario']}: no criteria"
    assert all(c["passed"] is not False for c in r["criteria"]), run["scenario"]
    if "must_fall" in kinds:
        negatives += 1
        assert kinds["must_fall"]["passed"] is True, run["scenario"]
    if run["scenario"] == "fault_link_hangup":
        # The pty really hung up: the rig's master saw the DUT close and come back.
        inj, link = r["injected_link_faults"], r["link"]
        assert inj["hangups"] == 1 and inj["hangup_failures"] == 0, inj
        assert link["hangups"] >= 1 and link["reconnects"] >= 1, link
assert negatives >= 3, f"only {negatives} negative scenarios"
print(f"{negatives} negative scenarios failed as intended (must_fall passed)")
PY
xmllint --noout --schema "$src/tests/rig/data/junit.xsd" "$out/junit.xml"
[ "$(grep -c '<testcase ' "$out/junit.xml")" -eq "$files" ] ||
  { echo "FAIL: junit.xml has not one testcase per scenario" >&2; exit 1; }
check=$src/tests/support/check_page_in_chromium.sh
bash "$check" "$out/index.html" "$art/suite-index.png" 0
page=$(ls "$out"/*fault_sensor_offset*.html | head -1)
bash "$check" "$page" "$art/run-sensor-offset.png" 9 events

# A suite with a bad file: refused before anything runs.
bad=$art/bad-input
mkdir -p "$bad"
cp "$src/config/scenarios/rwp/lqr_5deg.toml" "$bad/a_good.toml"
printf '[scenario]\nplant = "rwp"\nduration_s = 5\n[[event]]\nkind = "sensor_gain"\nat_s = 1\nchannel = "pendulum_angle"\ngain = nan\n' >"$bad/b_bad.toml"
rc=0
"$rig" test "$bad" --out "$art/bad-out" 2>"$art/bad.log" || rc=$?
[ "$rc" -eq 2 ] || { echo "FAIL: a suite with a bad file exited $rc (want 2)" >&2; exit 1; }
grep -q "b_bad.toml: event\[0\].gain = nan: out of range; allowed \[-100, 100\]" "$art/bad.log" ||
  { cat "$art/bad.log" >&2; echo "FAIL: the error does not name file, key and range" >&2; exit 1; }
[ ! -e "$art/bad-out" ] || { echo "FAIL: something ran or was written for a bad suite" >&2; exit 1; }
echo "scenario library: $files scenarios passed; junit.xml valid; pages render; a bad file runs nothing"
