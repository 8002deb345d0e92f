# The systemd units under systemd 252 as PID 1 in a qemu guest (Debian 12 root file system built
# with mmdebstrap, Debian's kernel): READY, the watchdog's margin and restarts, the start limit,
# SIGTERM, the DUT child's capabilities and environment, the sandbox, two rigs side by side and
# the soak guard (guest_checks.sh). Needs root (mmdebstrap, apt-get on a fresh machine); fails,
# never skips.
add_test(NAME systemd_qemu
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_systemd_qemu.sh
                 --build ${CMAKE_BINARY_DIR} --work ${CMAKE_BINARY_DIR}/systemd_qemu)
set_tests_properties(systemd_qemu PROPERTIES LABELS "systemd;qemu" TIMEOUT 1200 RUN_SERIAL TRUE)
