# End-to-end tests with real processes (rig, firmware, monitor).
add_executable(test_e2e_closed_loop test_closed_loop.cpp test_loop_thread_syscalls.cpp
  test_bench_timing.cpp)
target_link_libraries(test_e2e_closed_loop PRIVATE hil_test_process hil_rt nlohmann_json::nlohmann_json
  GTest::gtest_main)
target_compile_definitions(test_e2e_closed_loop PRIVATE
  HIL_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  HIL_RIG="$<TARGET_FILE:hil-rig>"
  HIL_FW="$<TARGET_FILE:hil-fw>"
  HIL_MONITOR="$<TARGET_FILE:hil-monitor>")
add_dependencies(test_e2e_closed_loop hil-rig hil-fw hil-monitor)
hil_warnings(test_e2e_closed_loop)
gtest_discover_tests(test_e2e_closed_loop DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 120 RUN_SERIAL TRUE)
