#!/usr/bin/env bash
# systemd-analyze verify on every installed unit, inside a DESTDIR root so ExecStart= binaries
# exist where the units say. Fails on any diagnostic about our units.
set -euo pipefail
build=$1
prefix=$(sed -n 's/^CMAKE_INSTALL_PREFIX:PATH=//p' "$build/CMakeCache.txt")
root=$("$(dirname "$0")/install_units.sh" "$build")
trap 'rm -rf "$root"' EXIT
unitdir=$root$prefix/lib/systemd/system
units=(hil-rig@test.service hil-monitor@test.service hil-soak@test.service hil-soak@test.timer)
# Instances are verified through their templates (the config files need not exist for verify).
status=0
for u in "${units[@]}"; do
  template=${u/@test/@}
  [ -f "$unitdir/$template" ] || { echo "missing unit $unitdir/$template"; exit 1; }
  out=$(systemd-analyze verify --man=no --root="$root" "$unitdir/$template:$u" 2>&1) || status=1
  # verify also reports problems of unrelated host units it loads; keep only ours.
  ours=$(printf '%s\n' "$out" | grep -E 'hil-' || true)
  if [ -n "$ours" ]; then
    echo "$u:"; printf '%s\n' "$ours"; status=1
  else
    echo "$u: ok"
  fi
done
exit $status
