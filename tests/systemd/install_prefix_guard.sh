#!/usr/bin/env bash
# `cmake --install --prefix OTHER` on a build configured for another prefix must refuse before it
# installs anything: the units and configurations would name the configured prefix.
#   usage: install_prefix_guard.sh BUILD_DIR
set -euo pipefail
build=$1
root=$(mktemp -d /tmp/hil-prefix-guard.XXXXXX)
trap 'rm -rf "$root"' EXIT
configured=$(sed -n 's/^CMAKE_INSTALL_PREFIX:PATH=//p' "$build/CMakeCache.txt")
other=/opt/hil-prefix-guard-other
[ "$configured" != "$other" ] || { echo "FAIL: the build is configured for $other itself"; exit 1; }
set +e
out=$(DESTDIR=$root flock "$build/.install-units.lock" cmake --install "$build" --prefix "$other" 2>&1)
rc=$?
set -e
printf '%s\n' "$out" | tail -5
[ "$rc" -ne 0 ] || { echo "FAIL: cmake --install --prefix $other succeeded"; exit 1; }
printf '%s\n' "$out" | grep -q "configured for prefix $configured" ||
  { echo "FAIL: the error does not name the configured prefix $configured"; exit 1; }
left=$(find "$root" -mindepth 1 | head -5)
[ -z "$left" ] || { echo "FAIL: files were installed before the refusal:"; echo "$left"; exit 1; }
# The same install with the configured prefix goes through (the guard is not a blanket refusal).
DESTDIR=$root flock "$build/.install-units.lock" cmake --install "$build" --prefix "$configured" >/dev/null
[ -x "$root$configured/bin/hil-rig" ] || { echo "FAIL: no $configured/bin/hil-rig after the install"; exit 1; }
echo "PASS: --prefix $other refused with nothing installed; --prefix $configured installs"
