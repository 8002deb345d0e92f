#!/bin/sh
# /init of the initramfs: loads the modules the root disk and the share need (Debian builds them
# as modules), mounts the ext4 root from virtio-blk and hands PID 1 to systemd.
export PATH=/bin:/sbin:/usr/bin
mount -t proc proc /proc
mount -t sysfs sys /sys
mount -t devtmpfs dev /dev
# crc32c: ext4 needs it (a softdep, which busybox modprobe does not follow).
for m in virtio_pci virtio_blk crc32c_generic ext4 9pnet_virtio 9p; do
  modprobe "$m" 2>/dev/null || echo "HIL guest: modprobe $m failed (built in?)"
done
i=0
while [ ! -b /dev/vda ] && [ "$i" -lt 100 ]; do sleep 0.1; i=$((i + 1)); done
mkdir -p /newroot
if ! mount -t ext4 -o rw /dev/vda /newroot; then
  echo "HIL-SYSTEMD-QEMU: FAIL cannot mount the root disk /dev/vda"
  echo "partitions:"; cat /proc/partitions
  echo "virtio devices: $(ls /sys/bus/virtio/devices 2>&1)"; lsmod
  dmesg | tail -25
  poweroff -f
fi
umount /proc /sys /dev
exec switch_root /newroot /lib/systemd/systemd
