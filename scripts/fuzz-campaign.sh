#!/usr/bin/env bash
# The long once-only fuzz runs (docs/testing.md): every harness in BUILD-FUZZ/bin to
# $HIL_FUZZ_RUNS executions (default 10 M) with a fresh random seed, two at a time (one per core
# on a 2-core machine), keeping the grown corpora and logs in CORPUS-DIR:
#   scripts/fuzz-campaign.sh [BUILD-FUZZ] [CORPUS-DIR] [HARNESS...]
# Build first with scripts/build-fuzz.sh. Exit status: 0 when every run ended without a finding.
set -euo pipefail
build=$(realpath -m "${1:-$(dirname "$0")/../build-fuzz}")
out=$(realpath -m "${2:-$build/campaign}")
shift $(($# < 2 ? $# : 2))
# Relative paths above are the caller's; the seeds (tests/fuzz) are found from the repository root.
cd "$(dirname "$0")/.."
if [ $# -gt 0 ]; then
  harnesses=("$@")
else
  mapfile -t harnesses < <(cd "$build/bin" && ls fuzz_*)
fi
mkdir -p "$out"
export HIL_FUZZ_RUNS=${HIL_FUZZ_RUNS:-10000000} HIL_FUZZ_SEED=${HIL_FUZZ_SEED:-0}
export HIL_FUZZ_CORPUS=$out
jobs=${HIL_FUZZ_JOBS:-2}
printf '%s\n' "${harnesses[@]}" |
  xargs -P "$jobs" -I{} scripts/run-fuzzer.sh "$build/bin/{}" tests/fuzz
