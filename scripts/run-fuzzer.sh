#!/usr/bin/env bash
# Runs one libFuzzer harness for a bounded time on top of its seed corpus:
#   scripts/run-fuzzer.sh BUILD-FUZZ/bin/fuzz_x tests/fuzz [SECONDS]
# SECONDS: the argument, else $HIL_FUZZ_SECONDS, else 20. New inputs go to a scratch corpus (the
# committed seeds stay as they are); a crash, sanitizer report, leak or finding fails the run and
# leaves the input in BUILD-FUZZ/artifacts/fuzz_x/. Prints the exec count and coverage.
set -euo pipefail
bin=$1
src=$2
seconds=${3:-${HIL_FUZZ_SECONDS:-20}}
name=$(basename "$bin")
seeds=$src/corpus/$name
[ -x "$bin" ] || { echo "run-fuzzer: $bin not built (scripts/build-fuzz.sh)" >&2; exit 1; }
[ -n "$(ls -A "$seeds" 2>/dev/null)" ] || { echo "run-fuzzer: no seed corpus in $seeds" >&2; exit 1; }
artifacts=$(dirname "$(dirname "$bin")")/artifacts/$name
mkdir -p "$artifacts"
scratch=$(mktemp -d)
log=$(mktemp)
trap 'rm -rf "$scratch" "$log"' EXIT
args=(-max_total_time="$seconds" -print_final_stats=1 -artifact_prefix="$artifacts/"
  -rss_limit_mb=2048 -timeout=10)
[ -f "$src/$name.dict" ] && args+=(-dict="$src/$name.dict")
rc=0
"$bin" "${args[@]}" "$scratch" "$seeds" >"$log" 2>&1 || rc=$?
execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
last=$(grep -E '^#[0-9]+' "$log" | tail -1 || true)
if [ "$rc" -ne 0 ]; then
  tail -60 "$log"
  echo "run-fuzzer: $name FAILED (exit $rc) after ${execs:-?} execs; input in $artifacts/" >&2
  exit 1
fi
summary="run-fuzzer: $name: ${execs:-?} execs in $seconds s; last: $last"
echo "$summary"
# One file per harness (two run at once under ctest -j2), for scripts/run-tests.sh to print: ctest
# shows a passing test's output only with -V.
summary_dir=$(dirname "$(dirname "$bin")")/fuzz-summary
mkdir -p "$summary_dir"
echo "$summary" >"$summary_dir/$name.txt"
