include(GoogleTest)
# Each component's tests live in their own folder.
add_subdirectory(support)
add_subdirectory(rt)
add_subdirectory(plant_emulator)
add_subdirectory(model_tools)
add_subdirectory(dut_link)
add_subdirectory(monitor)
add_subdirectory(firmware)
add_subdirectory(rig)
add_subdirectory(e2e)
add_subdirectory(systemd)
add_subdirectory(soak)
# The fuzzers' bounded runs (a clang build of their own, tests/fuzz/CMakeLists.txt); sanitizer
# builds leave them out (the fuzz build is an ASan + UBSan build already).
if(HIL_SANITIZE STREQUAL "")
  add_subdirectory(fuzz)
endif()
# The qemu guests run the normal build's binaries (a static, sanitizer-free verdict tool among
# them); sanitizer builds leave them out.
# On by default, so the README's test command (and CI) runs them; about 2.5 minutes, plus the
# kernel packages' download the first time. -DHIL_QEMU_TESTS=OFF leaves them out.
option(HIL_QEMU_TESTS "run the SocketCAN and systemd tests inside qemu guests" ON)
if(HIL_SANITIZE STREQUAL "" AND HIL_QEMU_TESTS)
  add_subdirectory(can_qemu)
  add_subdirectory(systemd_qemu)
endif()
