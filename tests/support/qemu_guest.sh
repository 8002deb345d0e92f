#!/usr/bin/env bash
# Shared by the qemu guest harnesses (tests/can_qemu, tests/systemd_qemu); sourced, not run.
# Debian's kernels taken with apt-get download (never installed on the host), the uncompressed
# vmlinux for a faster PVH boot, and a busybox initramfs with a closure of kernel modules.
# The caller defines die() and log() and sets $work.

# $@ Debian packages the harness needs on the host: installs the missing ones (as root) or fails.
qemu_guest_need_packages() {
  local p missing=()
  for p in "$@"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  ((${#missing[@]})) || return 0
  [ "$(id -u)" -eq 0 ] || die "missing packages ${missing[*]} (run scripts/install-deps.sh as root)"
  log "installing ${missing[*]}"
  apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${missing[@]}" \
    || die "apt-get install ${missing[*]} failed"
}

# The versioned package behind a meta package: generic -> linux-image-amd64's dependency, rt ->
# linux-image-rt-amd64's.
qemu_guest_kernel_pkg() {
  local meta=linux-image-amd64
  [ "$1" = rt ] && meta=linux-image-rt-amd64
  apt-cache depends "$meta" 2>/dev/null | awk '/Depends: linux-image-[0-9]/ {print $2; exit}'
}

# $1 flavour (generic|rt) -> sets kdir, kver, kimage (downloads and extracts once under $work).
qemu_guest_prepare_kernel() {
  local flavour=$1 pkg deb
  mkdir -p "$work/debs"
  pkg="$(qemu_guest_kernel_pkg "$flavour")"
  if [ -z "$pkg" ]; then
    apt-get update -qq || true
    pkg="$(qemu_guest_kernel_pkg "$flavour")"
  fi
  [ -n "$pkg" ] || die "cannot resolve the $flavour kernel package (apt-cache depends linux-image-${flavour/generic/}amd64)"
  deb="$(ls "$work/debs/${pkg}_"*.deb 2>/dev/null | head -1 || true)"
  if [ -z "$deb" ]; then
    log "downloading $pkg"
    (cd "$work/debs" && apt-get download "$pkg" >/dev/null 2>&1) || die "apt-get download $pkg failed"
    deb="$(ls "$work/debs/${pkg}_"*.deb | head -1)"
  fi
  kdir="$work/kernel-$flavour"
  if [ ! -f "$kdir/.extracted-$(basename "$deb")" ]; then
    rm -rf "$kdir" && mkdir -p "$kdir"
    dpkg-deb -x "$deb" "$kdir" || die "dpkg-deb -x $deb failed"
    touch "$kdir/.extracted-$(basename "$deb")"
  fi
  kver="$(ls "$kdir/lib/modules" | head -1)"
  [ -n "$kver" ] || die "no modules in $deb"
  local vmlinuz="$kdir/boot/vmlinuz-$kver"
  [ -f "$vmlinuz" ] || die "no $vmlinuz in $deb"
  # The uncompressed ELF vmlinux boots through PVH and saves the in-emulator decompression.
  kimage="$kdir/vmlinux-$kver"
  if [ ! -s "$kimage" ]; then
    local off
    off="$(LC_ALL=C grep -obUaP '\xfd7zXZ\x00' "$vmlinuz" | head -1 | cut -d: -f1 || true)"
    if [ -n "$off" ]; then
      tail -c +"$((off + 1))" "$vmlinuz" | xz -dc --single-stream > "$kimage" 2>/dev/null || true
    fi
    if ! head -c 4 "$kimage" 2>/dev/null | grep -q ELF; then
      log "no xz-compressed ELF in $vmlinuz: booting the bzImage"
      cp "$vmlinuz" "$kimage"
    fi
  fi
}

# $1 root, $2.. module names: copies them and what they depend on (modules.dep of $kdir/$kver)
# into $1/lib/modules/$kver and runs depmod there. Built-in modules are skipped.
qemu_guest_install_modules() {
  local root=$1; shift
  local mods="$kdir/lib/modules/$kver"
  [ -f "$mods/modules.dep" ] || depmod -b "$kdir" "$kver" || die "depmod on $kdir failed"
  local m path list=()
  for m in "$@"; do
    path="$(modinfo -b "$kdir" -k "$kver" -n "$m" 2>/dev/null || true)"
    if [ -z "$path" ] || [ "$path" = "(builtin)" ]; then continue; fi
    list+=("${path#"$kdir"}")
  done
  local closure rel p
  closure="$( (for p in "${list[@]}"; do
      rel="${p#/lib/modules/$kver/}"
      echo "$rel"
      grep "^$rel:" "$mods/modules.dep" | cut -d: -f2 | tr ' ' '\n'
    done) | sort -u | grep . )"
  for rel in $closure; do install -D -m 0644 "$mods/$rel" "$root/lib/modules/$kver/$rel"; done
  cp "$mods"/modules.{order,builtin,builtin.modinfo} "$root/lib/modules/$kver/" 2>/dev/null || true
  depmod -b "$root" "$kver" || die "depmod for $root failed"
}

# $1 root: a busybox with all its applets in $1/bin.
qemu_guest_install_busybox() {
  local root=$1 a
  mkdir -p "$root"/{bin,sbin,etc,proc,sys,dev,tmp,lib,usr/bin,run}
  cp /bin/busybox "$root/bin/busybox"
  for a in $("$root/bin/busybox" --list); do
    [ -e "$root/bin/$a" ] || ln -s busybox "$root/bin/$a"
  done
}
