#!/usr/bin/env bash
# The systemd units under a real systemd: boots Debian's kernel under qemu-system-x86_64 (TCG)
# with a Debian 12 root file system (mmdebstrap, cached by its package list) on virtio-blk, the
# project installed into it by `cmake --install`, and systemd 252 as PID 1. guest_checks.sh runs
# there as a oneshot unit and checks READY, the watchdog, restarts, the sandbox and the soak guard
# (docs/deployment.md, "Under a real systemd").
#
#   run_systemd_qemu.sh --build BUILD_DIR --work DIR
#
# Verdict: qemu's exit code through isa-debug-exit (guest writes 0 -> qemu exits 1 = pass) AND the
# line "HIL-SYSTEMD-QEMU: ALL DONE" on the console. Anything missing (packages, kernel, boot)
# fails loudly: this script never skips.
set -euo pipefail

here="$(cd "$(dirname "$0")" && pwd)"
build=""
work=""
while (($#)); do
  case "$1" in
    --build) build="$2"; shift 2 ;;
    --work) work="$2"; shift 2 ;;
    *) echo "run_systemd_qemu.sh: unknown argument $1" >&2; exit 2 ;;
  esac
done
[ -n "$build" ] && [ -n "$work" ] || { echo "usage: run_systemd_qemu.sh --build DIR --work DIR" >&2; exit 2; }
die() { echo "run_systemd_qemu.sh: FAIL: $*" >&2; exit 1; }
log() { echo "run_systemd_qemu.sh: $*"; }
t_start=$(date +%s)
build="$(cd "$build" && pwd)"
mkdir -p "$work"
work="$(cd "$work" && pwd)"

# --- host packages -----------------------------------------------------------------------------
# shellcheck source=../support/qemu_guest.sh
. "$here/../support/qemu_guest.sh"
qemu_guest_need_packages qemu-system-x86 busybox-static mmdebstrap e2fsprogs kmod xz-utils cpio
[ "$(id -u)" -eq 0 ] || die "mmdebstrap and the image's file ownership need root"
programs=(hil-rig hil-fw hil-monitor hil-soak)
for b in "${programs[@]}"; do [ -x "$build/bin/$b" ] || die "$build/bin/$b not built"; done
prefix=$(sed -n 's/^CMAKE_INSTALL_PREFIX:PATH=//p' "$build/CMakeCache.txt")
[ -n "$prefix" ] || die "no CMAKE_INSTALL_PREFIX in $build/CMakeCache.txt"

# --- the root file system ----------------------------------------------------------------------
# The Debian packages that own the libraries the programs load (ldd), plus systemd and dbus.
runtime_packages() {
  local lib real pkg
  for lib in $(ldd "${programs[@]/#/$build/bin/}" | awk '$2 == "=>" && $3 ~ /^\// {print $3}' | sort -u); do
    real=$(readlink -f "$lib")
    pkg=$(dpkg -S "$lib" 2>/dev/null || dpkg -S "$real" 2>/dev/null || dpkg -S "/usr$lib" 2>/dev/null ||
      dpkg -S "/usr$real" 2>/dev/null || true)
    [ -n "$pkg" ] || die "no Debian package owns $lib (needed by the programs)"
    echo "${pkg%%:*}"
  done
}
packages=$( (echo systemd-sysv dbus procps; runtime_packages) | tr ' ' '\n' | sed 's/:amd64$//' | sort -u | tr '\n' ' ')
key=$(printf 'bookworm essential force-unsafe-io %s' "$packages" | sha256sum | cut -c1-16)
base="$work/rootfs-$key.tar"
if [ -s "$base" ]; then
  log "root file system from the cache ($base)"
else
  rm -f "$work"/rootfs-*.tar
  log "mmdebstrap: Debian 12 with $packages"
  t0=$(date +%s)
  mmdebstrap --quiet --format=tar --variant=essential --dpkgopt=force-unsafe-io --include="${packages// /,}" \
    bookworm "$base.tmp" > "$work/mmdebstrap.log" 2>&1 || { tail -30 "$work/mmdebstrap.log"; die "mmdebstrap failed"; }
  mv "$base.tmp" "$base"
  log "mmdebstrap: $(($(date +%s) - t0)) s, $(du -h "$base" | cut -f1)"
fi

root="$work/root"
rm -rf "$root" && mkdir -p "$root"
tar -C "$root" -xf "$base"
DESTDIR="$root" cmake --install "$build" > "$work/install.log" || die "cmake --install failed (see $work/install.log)"
confdir="$root$prefix/etc/hil-rig"
[ "$prefix" = /usr ] && confdir="$root/etc/hil-rig"
[ -d "$confdir" ] || die "no $confdir after cmake --install"

# The rigs the checks start. a: the rig of rig-example.toml, slowed for an emulated CPU (1 kHz
# plant, 200 sensor frames/s), its DUT command recording its environment first. b: the same with
# its loop on CPU 0. caps: a with the --policy deadline drop-in (CAP_SYS_NICE), its DUT recording
# its capabilities. stall15 / stall3: the loop stalls 1.5 s / 3 s one second after it starts.
# badwrite: a report outside ReadWritePaths=. baddev: a serial device outside DeviceAllow=.
# c: a 10 kHz rig with its loop on a's CPU that stalls 1.5 s after 5 s (a measurement).
rig_config() {  # $1 instance, $2 cpu, $3 DUT command prefix, then extra lines
  local name=$1 cpu=$2 pre=$3; shift 3
  {
    printf '%s\n' 'plant = "rwp"' 'initial-angle-deg = 5.0' 'plant-rate-hz = 1000.0' \
      'sensor-rate-hz = 200.0' 'telemetry-rate-hz = 50.0' 'dut-timeout-ms = 50.0' \
      'on-dut-silent = "zero"' "dds-config = \"$prefix/share/hil-rig/dds-loopback.xml\"" \
      'priority = 80' "cpu = $cpu" 'publisher-priority = 10' \
      "report-json = \"/var/lib/hil-rig/$name-last-report.json\""
    [ "$*" = "" ] || printf '%s\n' "$@"
    if ! printf '%s\n' "$@" | grep -q '^link ='; then
      printf '%s\n' 'link = "pty"' "dut-cmd = \"$pre exec $prefix/bin/hil-fw --device {tty}\""
    fi
  } > "$confdir/$name.toml"
}
rig_config a 1 "env > /var/lib/hil-rig/a-dut-env.txt;"
rig_config b 0 ""
rig_config caps 1 "grep ^Cap /proc/self/status > /var/lib/hil-rig/caps-dut-caps.txt;"
rig_config stall15 1 "" 'debug-stall-after = 1.0' 'debug-stall-for = 1.5'
rig_config stall3 1 "" 'debug-stall-after = 1.0' 'debug-stall-for = 3.0'
rig_config c 1 "" 'debug-stall-after = 5.0' 'debug-stall-for = 1.5'
sed -i 's|^plant-rate-hz = .*|plant-rate-hz = 10000.0|' "$confdir/c.toml"
rig_config badwrite 1 ""
sed -i 's|^report-json = .*|report-json = "/srv/hil-open/badwrite.json"|' "$confdir/badwrite.toml"
rig_config baddev 1 "" 'link = "serial"' 'device = "/dev/hil-test-rtc"' 'baud = 921600'
mkdir -p "$root/etc/systemd/system/hil-rig@caps.service.d"
cat > "$root/etc/systemd/system/hil-rig@caps.service.d/deadline.conf" <<'CONF'
# The --policy deadline drop-in of docs/deployment.md (the capability only; the test rig keeps
# SCHED_FIFO).
[Service]
AmbientCapabilities=CAP_SYS_NICE
CapabilityBoundingSet=CAP_SYS_NICE
CONF

# The test driver, a writable folder outside ReadWritePaths= and a device node outside
# DeviceAllow= that user hil may open (the RTC's numbers, mode 0666).
install -D -m 0755 "$here/guest_checks.sh" "$root/opt/hil-test/guest_checks.sh"
sed -i "s|@PREFIX@|$prefix|g" "$root/opt/hil-test/guest_checks.sh"
install -D -m 0644 "$here/hil-guest-checks.service" "$root/etc/systemd/system/hil-guest-checks.service"
mkdir -p "$root/etc/systemd/system/multi-user.target.wants" "$root/srv/hil-open"
chmod 0777 "$root/srv/hil-open"
ln -sf /etc/systemd/system/hil-guest-checks.service "$root/etc/systemd/system/multi-user.target.wants/"
cat > "$root/etc/systemd/system/hil-test-rtc.service" <<'UNIT'
[Unit]
Description=HIL test: a 0666 node of the RTC outside every DeviceAllow=
Before=hil-guest-checks.service
[Service]
Type=oneshot
ExecStart=/bin/sh -c 'mknod -m 0666 /dev/hil-test-rtc c $(cat /sys/class/rtc/rtc0/dev | tr ":" " ")'
[Install]
WantedBy=multi-user.target
UNIT
ln -sf /etc/systemd/system/hil-test-rtc.service "$root/etc/systemd/system/multi-user.target.wants/"
# Not a first boot (systemd-firstboot would prompt on the console), no login prompt.
echo 0123456789abcdef0123456789abcdef > "$root/etc/machine-id"
echo hil-guest > "$root/etc/hostname"
ln -sf /dev/null "$root/etc/systemd/system/systemd-firstboot.service"
ln -sf /dev/null "$root/etc/systemd/system/serial-getty@ttyS0.service"
ln -sf /dev/null "$root/etc/systemd/system/getty@tty1.service"

image="$work/root.ext4"
size_mb=$(($(du -sm "$root" | cut -f1) + 512))
rm -f "$image"
mkfs.ext4 -q -F -L hilroot -d "$root" "$image" "${size_mb}M" || die "mkfs.ext4 -d failed"

# --- kernel and initramfs ----------------------------------------------------------------------
qemu_guest_prepare_kernel generic
initramfs="$work/initramfs"
rm -rf "$initramfs" && mkdir -p "$initramfs"
qemu_guest_install_busybox "$initramfs"
qemu_guest_install_modules "$initramfs" virtio_pci virtio_blk crc32c_generic ext4 9pnet_virtio 9p
install -m 0755 "$here/guest_init.sh" "$initramfs/init"
initrd="$work/initramfs.cpio"
(cd "$initramfs" && find . | cpio -o -H newc --quiet > "$initrd") || die "cpio failed"

# --- boot ----------------------------------------------------------------------------------------
share="$work/share"
rm -rf "$share" && mkdir -p "$share"
console="$work/console.log"
log "booting $kver with systemd as PID 1 (2 vCPUs, TCG), console in $console"
t0=$(date +%s)
set +e
timeout 900 qemu-system-x86_64 -accel tcg -smp 2 -m 2048 -nographic -no-reboot \
  -kernel "$kimage" -initrd "$initrd" \
  -append "console=ttyS0 panic=-1 quiet loglevel=3 systemd.show_status=0" \
  -drive "file=$image,if=virtio,format=raw,cache=unsafe" \
  -virtfs "local,path=$share,mount_tag=host0,security_model=none,id=host0" \
  -device isa-debug-exit,iobase=0xf4,iosize=0x01 \
  -nic none </dev/null >"$console" 2>&1
rc=$?
set -e
t1=$(date +%s)
grep -a "^HIL-SYSTEMD-QEMU:" "$console" || true
[ "$rc" -ne 124 ] || { tail -40 "$console"; die "qemu timed out after 900 s"; }
if ! grep -aq "HIL-SYSTEMD-QEMU: ALL DONE" "$console"; then
  tail -60 "$console"
  die "no completion line from the guest (qemu exit $rc): it did not boot or the checks crashed"
fi
log "guest run $((t1 - t0)) s, total $(($(date +%s) - t_start)) s; outputs in $share/out"
[ "$rc" -eq 1 ] || die "checks failed in the guest (qemu exit $rc); see above and $share/out"
log "PASS"
