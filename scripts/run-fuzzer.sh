#!/usr/bin/env bash
# Runs one libFuzzer harness on top of its seed corpus, for a bounded time or exec count:
#   scripts/run-fuzzer.sh BUILD-FUZZ/bin/fuzz_x tests/fuzz [SECONDS]
# SECONDS: the argument, else $HIL_FUZZ_SECONDS, else 20. HIL_FUZZ_RUNS=N runs N executions
# instead (the long once-only runs, scripts/fuzz-campaign.sh). New inputs go to a scratch corpus,
# or to $HIL_FUZZ_CORPUS/fuzz_x when that is set (kept, with the run's log: an earlier log there
# is renamed fuzz_x.N.log, never overwritten); the committed seeds
# stay as they are. A crash, sanitizer report, leak or finding fails the run and leaves the input
# in BUILD-FUZZ/artifacts/fuzz_x/. Prints the exec count and coverage.
# The mutation seed is $HIL_FUZZ_SEED, else 1: a CI run then repeats the local run of the same
# commit (up to the exec count the machine reaches in SECONDS), so a red CI is reproducible and a
# green local run predicts CI. HIL_FUZZ_SEED=0 draws a fresh seed (exploratory runs).
# HIL_FUZZ_MAX_LEN=N caps the input size (below).
set -euo pipefail
bin=$1
src=$2
seconds=${3:-${HIL_FUZZ_SECONDS:-20}}
seed=${HIL_FUZZ_SEED:-1}
runs=${HIL_FUZZ_RUNS:-}
name=$(basename "$bin")
seeds=$src/corpus/$name
[ -x "$bin" ] || { echo "run-fuzzer: $bin not built (scripts/build-fuzz.sh)" >&2; exit 1; }
[ -n "$(ls -A "$seeds" 2>/dev/null)" ] || { echo "run-fuzzer: no seed corpus in $seeds" >&2; exit 1; }
artifacts=$(dirname "$(dirname "$bin")")/artifacts/$name
mkdir -p "$artifacts"
if [ -n "${HIL_FUZZ_CORPUS:-}" ]; then
  corpus=$HIL_FUZZ_CORPUS/$name
  log=$HIL_FUZZ_CORPUS/$name.log
  mkdir -p "$corpus"
  # A rerun keeps the earlier runs' logs (name.1.log, name.2.log, ...): their exec counts add up
  # when runs are joined by their corpus.
  if [ -e "$log" ]; then
    n=1
    while [ -e "$HIL_FUZZ_CORPUS/$name.$n.log" ]; do n=$((n + 1)); done
    mv "$log" "$HIL_FUZZ_CORPUS/$name.$n.log"
  fi
else
  corpus=$(mktemp -d)
  log=$(mktemp)
  trap 'rm -rf "$corpus" "$log"' EXIT
fi
if [ -n "$runs" ]; then
  bound=(-runs="$runs")
  what="$runs runs"
else
  bound=(-max_total_time="$seconds")
  what="$seconds s"
fi
# -timeout: one input running 60 s is a finding. It is wall time; 10 s was too short on a virtual
# machine, where a host-side stall of 12-15 s stopped two long runs at once on inputs that take
# milliseconds.
args=("${bound[@]}" -print_final_stats=1 -artifact_prefix="$artifacts/" -rss_limit_mb=2048
  -timeout=60 -seed="$seed")
[ -f "$src/$name.dict" ] && args+=(-dict="$src/$name.dict")
# HIL_FUZZ_MAX_LEN caps the input size (libFuzzer's -max_len, else 4096 once the corpus grows):
# a harness that judges a sequence slows by 5-6x as its inputs grow to 4096 bytes, with no new
# coverage past the first few hundred.
[ -n "${HIL_FUZZ_MAX_LEN:-}" ] && args+=(-max_len="$HIL_FUZZ_MAX_LEN")
rc=0
start=$(date +%s)
"$bin" "${args[@]}" "$corpus" "$seeds" >"$log" 2>&1 || rc=$?
elapsed=$(($(date +%s) - start))
execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
used_seed=$(sed -n 's/^INFO: Seed: *//p' "$log" | head -1)
last=$(grep -E '^#[0-9]+' "$log" | tail -1 || true)
if [ "$rc" -ne 0 ]; then
  tail -60 "$log"
  echo "run-fuzzer: $name FAILED (exit $rc) after ${execs:-?} execs; input in $artifacts/" >&2
  exit 1
fi
summary="run-fuzzer: $name: ${execs:-?} execs in ${elapsed} s (bound $what, seed ${used_seed:-$seed}); last: $last"
echo "$summary"
# One file per harness (two run at once under ctest -j2), for scripts/run-tests.sh to print: ctest
# shows a passing test's output only with -V.
summary_dir=$(dirname "$(dirname "$bin")")/fuzz-summary
mkdir -p "$summary_dir"
echo "$summary" >"$summary_dir/$name.txt"
