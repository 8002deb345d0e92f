#!/usr/bin/env bash
# The CAN tests on real Linux SocketCAN: boots Debian's kernels (generic and PREEMPT_RT) under
# qemu-system-x86_64 (TCG) with a busybox initramfs and runs guest_run.sh inside (docs/can.md).
#
#   run_can_qemu.sh --bin-dir BUILD/bin --work DIR [--kernels "generic rt"] [--source DIR] [--icount SHIFT|off]
#
# Verdict: qemu's exit code through isa-debug-exit (guest writes 0 -> qemu exits 1 = pass) AND
# the completion line "HIL-CAN-QEMU: ALL DONE" on the console; then python-can reads the logs on
# the host. Anything missing (packages, kernel, boot) fails loudly: this script never skips.
set -euo pipefail

here="$(cd "$(dirname "$0")" && pwd)"
source_dir="$(cd "$here/../.." && pwd)"
bin_dir=""
work=""
kernels="generic rt"
icount_shift=2
while (($#)); do
  case "$1" in
    --bin-dir) bin_dir="$2"; shift 2 ;;
    --work) work="$2"; shift 2 ;;
    --kernels) kernels="$2"; shift 2 ;;
    --source) source_dir="$2"; shift 2 ;;
    --icount) icount_shift="$2"; shift 2 ;;
    *) echo "run_can_qemu.sh: unknown argument $1" >&2; exit 2 ;;
  esac
done
[ -n "$bin_dir" ] && [ -n "$work" ] || { echo "usage: run_can_qemu.sh --bin-dir DIR --work DIR" >&2; exit 2; }
die() { echo "run_can_qemu.sh: FAIL: $*" >&2; exit 1; }
log() { echo "run_can_qemu.sh: $*"; }
t_start=$(date +%s)

# --- host packages -----------------------------------------------------------------------------
# shellcheck source=../support/qemu_guest.sh
. "$here/../support/qemu_guest.sh"
qemu_guest_need_packages qemu-system-x86 busybox-static can-utils iproute2 python3-can kmod xz-utils cpio
for b in hil-rig hil-fw hil-can-check; do [ -x "$bin_dir/$b" ] || die "$bin_dir/$b not built"; done

mkdir -p "$work/debs"
work="$(cd "$work" && pwd)"

# --- initramfs ---------------------------------------------------------------------------------
copy_with_libs() {  # copies binaries and every library ldd names (and the loader) into $root
  local root=$1; shift
  local f lib
  for f in "$@"; do
    install -D -m 0755 "$f" "$root/usr/bin/$(basename "$f")"
    if ldd "$f" >/dev/null 2>&1; then
      for lib in $(ldd "$f" | awk '$2 == "=>" && $3 ~ /^\// {print $3} $1 ~ /^\// {print $1}'); do
        [ -f "$lib" ] && install -D -m 0755 "$(readlink -f "$lib")" "$root$lib"
      done
    fi
  done
}

build_initramfs() {  # $1 flavour (uses kdir, kver) -> sets initrd
  local flavour=$1 root="$work/initramfs-$flavour"
  initrd="$work/initramfs-$flavour.cpio"
  rm -rf "$root" && mkdir -p "$root/share"
  qemu_guest_install_busybox "$root"
  rm -f "$root/bin/ip"  # iproute2's ip sets CAN bitrates, busybox's cannot
  copy_with_libs "$root" "$(command -v ip)" "$(command -v candump)" "$(command -v cangen)" \
    "$(command -v cansend)" "$(command -v canplayer)" "$bin_dir/hil-rig" "$bin_dir/hil-fw"
  ln -sf /usr/bin/ip "$root/bin/ip"
  # hil-rig and hil-fw run from the shared folder; their libraries (ldd) are in the initramfs.
  rm -f "$root/usr/bin/hil-rig" "$root/usr/bin/hil-fw"
  # Kernel modules: the CAN stack, the SJA1000 / Kvaser PCI driver, 9p over virtio, and what
  # they depend on.
  qemu_guest_install_modules "$root" can can-raw can-bcm can-gw can-dev vcan sja1000 kvaser_pci \
    9p 9pnet_virtio virtio_pci
  install -m 0755 "$here/guest_init.sh" "$root/init"
  (cd "$root" && find . | cpio -o -H newc --quiet > "$initrd") || die "cpio failed"
}

# --- shared folder -----------------------------------------------------------------------------
share="$work/share"
rm -rf "$share" && mkdir -p "$share"
install -m 0755 "$bin_dir/hil-rig" "$bin_dir/hil-fw" "$bin_dir/hil-can-check" "$here/guest_run.sh" "$share/"
install -m 0644 "$here/rwp_qemu.toml" "$here/cart_qemu.toml" "$here/robot_qemu.toml" "$share/"

python_check() {  # $1 out dir: python-can reads both logs of the vcan scenario (Debian's python3-can, so
                  # /usr/bin/python3 rather than whatever python3 comes first in PATH)
  /usr/bin/python3 - "$1" <<'EOF'
import glob, sys
import can
out = sys.argv[1]
rig = list(can.CanutilsLogReader(out + "/s1_rig_can.log"))
dump_files = glob.glob(out + "/s1_candump/candump-*.log")
if not dump_files:
    sys.exit("python-can check: no candump log in " + out)
dump = [m for m in can.CanutilsLogReader(dump_files[0]) if 0x100 <= m.arbitration_id < 0x120 and not m.is_error_frame]
rig = [m for m in rig if not m.is_error_frame]
if not rig:
    sys.exit("python-can check: empty rig log")
by_id = {}
for m in dump:
    by_id.setdefault(m.arbitration_id, []).append(m)
for m in rig:
    lst = by_id.get(m.arbitration_id)
    if not lst or bytes(lst.pop(0).data) != bytes(m.data):
        sys.exit(f"python-can check: message {m} differs from candump")
last = max(m.timestamp for m in rig)
extra = [m for lst in by_id.values() for m in lst]
if any(m.timestamp < last - 0.05 for m in extra):
    sys.exit("python-can check: candump has messages the rig did not log")
print(f"python-can check: ok, {len(rig)} messages read by can.CanutilsLogReader agree with candump -l")
EOF
}

# --- the guest's clock ---------------------------------------------------------------------------
# Under plain TCG the guest's clocks follow the host's wall clock, so every host stall (another
# job on a shared CI machine) is a stall of the rig's loop inside the guest, and the pendulum can
# fall. With -icount the guest's time is its instruction count (2^shift ns per instruction) and,
# with sleep=off, jumps ahead when every vCPU is idle: guest timing no longer depends on the
# host's load, only on the work the guest does. "--icount off" gives the wall-clock behaviour.
# shift=2 (4 ns per instruction, a 250 MIPS guest): the two-wheeled robot's plant (motor 2, its
# stiff back-emf mode sub-stepped ~107 times per 1 ms step) takes ~0.51 ms of each 1 ms cycle
# there; at shift=3 it took more than the cycle, the loop skipped half its periods and the robot
# fell. The guest's virtual speed costs no wall time: the host runs the same instructions.
# qemu 7.2 with -icount hangs bringing up a second CPU ("x86: Booting SMP configuration"), so an
# icount guest has one vCPU (the rig's loop and the firmware then share it, as on a single-core
# controller host).
if [ "$icount_shift" = off ]; then
  clock_args=(-smp 2)
else
  clock_args=(-icount "shift=$icount_shift,sleep=off" -smp 1)
fi

# --- boot each kernel --------------------------------------------------------------------------
overall=0
for flavour in $kernels; do
  qemu_guest_prepare_kernel "$flavour"
  build_initramfs "$flavour"
  out="$share/out-$flavour"
  mkdir -p "$out"
  console="$work/console-$flavour.log"
  log "booting $flavour kernel $kver ($(basename "$kimage")), console in $console"
  t0=$(date +%s)
  set +e
  timeout 400 qemu-system-x86_64 -accel tcg "${clock_args[@]}" -m 768 -nographic -no-reboot \
    -kernel "$kimage" -initrd "$initrd" \
    -append "console=ttyS0 panic=-1 quiet loglevel=4 hil_flavour=$flavour" \
    -virtfs "local,path=$share,mount_tag=host0,security_model=none,id=host0" \
    -device isa-debug-exit,iobase=0xf4,iosize=0x01 \
    -object can-bus,id=canbus0 \
    -device kvaser_pci,canbus=canbus0 -device kvaser_pci,canbus=canbus0 \
    -nic none </dev/null >"$console" 2>&1
  rc=$?
  set -e
  t1=$(date +%s)
  grep -E "^(HIL|hil-can-check|=== )" "$console" | sed "s/^/[$flavour] /" || true
  if [ "$rc" -eq 124 ]; then
    tail -40 "$console"
    die "$flavour: qemu timed out after 400 s"
  fi
  if ! grep -q "HIL-CAN-QEMU: ALL DONE" "$console"; then
    tail -60 "$console"
    die "$flavour: no completion line from the guest (qemu exit $rc): it did not boot or crashed"
  fi
  if [ "$rc" -ne 1 ]; then
    grep -E "FAIL" "$console" | head -20 || true
    log "$flavour: guest reported failure (qemu exit $rc) after $((t1 - t0)) s"
    overall=1
    continue
  fi
  python_check "$out" || { log "$flavour: python-can check failed"; overall=1; continue; }
  log "$flavour: PASS in $((t1 - t0)) s"
done
log "total $(( $(date +%s) - t_start )) s"
[ "$overall" -eq 0 ] || die "some guest tests failed (see above)"
log "all kernels passed: $kernels"
