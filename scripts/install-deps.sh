#!/usr/bin/env bash
# Installs the Debian 12 packages the rig needs to build, test and run. Safe to run again.
set -euo pipefail
packages=(
  cmake ninja-build g++ pkg-config clang-format
  libeigen3-dev libspdlog-dev libfmt-dev
  cyclonedds-dev cyclonedds-tools
  libtomlplusplus-dev libcli11-dev nlohmann-json3-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  rt-tests strace libsystemd-dev systemd gnuplot-nox
  qemu-system-x86 busybox-static can-utils iproute2 python3-can kmod xz-utils cpio
  # the fuzzers (tests/fuzz, scripts/build-fuzz.sh): clang with libFuzzer and the sanitizers
  clang libclang-rt-14-dev
  # the report tests (tests/rig): JUnit schema check and the headless render of the HTML report
  libxml2-utils chromium fonts-dejavu-core
  # the identification cross-check (tests/model_tools): an independent least squares
  python3-numpy
  # the Cortex-M firmware images (firmware/mcu) and their emulated boards (tests/firmware)
  gcc-arm-none-eabi libnewlib-arm-none-eabi libstdc++-arm-none-eabi-newlib qemu-system-arm
  # the systemd guest (tests/systemd_qemu): a Debian 12 root file system as an ext4 image
  mmdebstrap e2fsprogs
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  SUDO=""
  [ "$(id -u)" -eq 0 ] || SUDO="sudo"
  echo "installing: ${missing[*]}"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
