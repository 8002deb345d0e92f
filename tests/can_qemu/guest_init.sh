#!/bin/sh
# PID 1 of the qemu guest: mounts, loads the CAN modules, runs /share/guest_run.sh, prints the
# completion line and hands the verdict to qemu through isa-debug-exit (0 -> qemu exits 1).
export PATH=/bin:/sbin:/usr/bin
mount -t proc proc /proc
mount -t sysfs sys /sys
mount -t devtmpfs dev /dev
mount -t tmpfs tmp /tmp
flavour=$(sed -n 's/.*hil_flavour=\([a-z]*\).*/\1/p' /proc/cmdline)
echo "HIL guest: kernel $(uname -r) ($flavour), $(nproc) CPUs, preempt: $(uname -v)"
verdict=1
for m in virtio_pci 9pnet_virtio 9p can can_raw can_bcm can_gw can_dev vcan sja1000 kvaser_pci; do
  modprobe "$m" 2>/dev/null || echo "HIL guest: modprobe $m failed (built in?)"
done
if mount -t 9p -o trans=virtio,version=9p2000.L,msize=262144 host0 /share; then
  mkdir -p "/share/out-$flavour"
  sh /share/guest_run.sh "$flavour" 2>&1
  verdict=$?
else
  echo "HIL guest: FAIL cannot mount the 9p share"
fi
sync
echo "HIL-CAN-QEMU: ALL DONE verdict=$verdict"
if [ "$verdict" -eq 0 ]; then printf '\000' > /tmp/v; else printf '\001' > /tmp/v; fi
dd if=/tmp/v of=/dev/port bs=1 seek=244 count=1 2>/dev/null
# isa-debug-exit missing: power off (qemu then exits 0, which the harness treats as failure).
poweroff -f
