#!/usr/bin/env bash
# Installs the build into a fresh DESTDIR (units, binaries at their ExecStart paths, configs) and
# prints its path. Used by the systemd tests.  usage: install_units.sh BUILD_DIR
set -euo pipefail
build=$1
root=$(mktemp -d /tmp/hil-units.XXXXXX)
# One install at a time: cmake --install rewrites BUILD/install_manifest.txt, and ctest runs the
# systemd tests side by side.
DESTDIR=$root flock "$build/.install-units.lock" cmake --install "$build" >/dev/null
# systemd-analyze --root resolves every unit inside the root: give it the host's own units
# (sysinit.target, the journald namespace sockets, ...) next to ours.
mkdir -p "$root/usr/lib/systemd"
cp -a /usr/lib/systemd/system "$root/usr/lib/systemd/"
# ... and the shell hil-soak@'s ExecCondition= names (verify checks that it is executable).
install -D -m 0755 "$(readlink -f /bin/sh)" "$root/bin/sh"
echo "$root"
