#!/usr/bin/env bash
# README command 2: installs dependencies, builds, runs every test under ctest.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh
ctest --test-dir build --output-on-failure -j2 "$@"
# The fuzzers' bounded runs (ctest Fuzz.*): exec count and coverage of each.
cat build-fuzz/fuzz-summary/*.txt 2>/dev/null || true
