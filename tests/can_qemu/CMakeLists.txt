# The CAN tests on real SocketCAN inside qemu guests (Debian generic + PREEMPT_RT kernels).
# hil-can-check: the guest-side verdicts, static (the guest has only busybox and the rig's libs).
add_executable(hil-can-check hil_can_check.cpp)
target_link_libraries(hil-can-check PRIVATE hil_codec nlohmann_json::nlohmann_json Threads::Threads)
# The candump reader (CanFrameLog::parse_line) without the rest of hil_link, whose spdlog has no
# static library.
target_sources(hil-can-check PRIVATE ${CMAKE_SOURCE_DIR}/dut_link/transport/src/can_frame_log.cpp)
target_include_directories(hil-can-check PRIVATE ${CMAKE_SOURCE_DIR}/dut_link/transport/include
  ${CMAKE_SOURCE_DIR}/rt/include)
target_link_options(hil-can-check PRIVATE -static)
hil_warnings(hil-can-check)

# Boots both kernels and runs rig + firmware over vcan, over two emulated SJA1000 boards, under
# injected errors and a flood, and compares candump -l with the rig's --can-log; then the
# cart-pendulum (classic CAN) and the two-wheeled robot (CAN FD) in closed loop. About 100 s for
# both kernels beside another build (TIMEOUT leaves room for a slower CI host). Needs root for
# apt-get on a fresh machine (CI); fails, never skips, when qemu cannot boot.
add_test(NAME can_qemu
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_can_qemu.sh
                 --bin-dir ${CMAKE_RUNTIME_OUTPUT_DIRECTORY} --work ${CMAKE_BINARY_DIR}/can_qemu)
set_tests_properties(can_qemu PROPERTIES LABELS "can;qemu" TIMEOUT 900 RUN_SERIAL TRUE)
