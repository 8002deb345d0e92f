#!/usr/bin/env bash
# Prints systemd-analyze security for a unit (default hil-rig@test.service; offline, on the
# installed unit) and fails when the overall exposure is above the limit (default 1.8).
set -euo pipefail
build=$1
limit=${2:-1.8}
unit=${3:-hil-rig@test.service}
prefix=$(sed -n 's/^CMAKE_INSTALL_PREFIX:PATH=//p' "$build/CMakeCache.txt")
root=$("$(dirname "$0")/install_units.sh" "$build")
trap 'rm -rf "$root"' EXIT
template=${unit/@*./@.}
out=$(systemd-analyze security --offline=yes --root="$root" --threshold=100 --no-pager \
  "$root$prefix/lib/systemd/system/$template:$unit" 2>&1 || true)
printf '%s\n' "$out"
score=$(printf '%s\n' "$out" | sed -n 's/.*Overall exposure level for .*: \([0-9.]*\) .*/\1/p' | head -1)
[ -n "$score" ] || { echo "FAIL: no exposure level in the output"; exit 1; }
echo "exposure of $unit: $score (limit $limit)"
awk -v s="$score" -v l="$limit" 'BEGIN { exit !(s <= l) }' || { echo "FAIL: $score > $limit"; exit 1; }
