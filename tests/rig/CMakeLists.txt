add_executable(test_rig_loop_no_alloc test_rig_loop_no_alloc.cpp)
target_link_libraries(test_rig_loop_no_alloc PRIVATE hil_rig_core hil_test_alloc_counter
  hil_test_lock_counter GTest::gtest_main)
target_compile_definitions(test_rig_loop_no_alloc PRIVATE HIL_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
hil_warnings(test_rig_loop_no_alloc)
gtest_discover_tests(test_rig_loop_no_alloc DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 60)

add_executable(test_dut_process test_dut_process.cpp)
target_link_libraries(test_dut_process PRIVATE hil_rig_core hil_test_process GTest::gtest_main)
hil_warnings(test_dut_process)
gtest_discover_tests(test_dut_process DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 60)

add_executable(test_event_log test_event_log.cpp)
target_link_libraries(test_event_log PRIVATE hil_rig_core hil_test_alloc_counter GTest::gtest_main)
hil_warnings(test_event_log)
gtest_discover_tests(test_event_log DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 30)

# RigLoop cycle by cycle on a fake clock, fake DUT link and fake plant (no thread, no wall clock).
add_executable(test_rig_loop test_rig_loop.cpp)
target_link_libraries(test_rig_loop PRIVATE hil_rig_core hil_test_fakes GTest::gtest_main)
hil_warnings(test_rig_loop)
gtest_discover_tests(test_rig_loop DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 60)

add_executable(test_rig_judging test_rig_judging.cpp)
target_link_libraries(test_rig_judging PRIVATE hil_rig_core GTest::gtest_main)
target_compile_definitions(test_rig_judging PRIVATE HIL_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
hil_warnings(test_rig_judging)
gtest_discover_tests(test_rig_judging DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 60)

# --pty-link never deletes what the user put at the path (issue 15).
add_executable(test_pty_link test_pty_link.cpp)
target_compile_definitions(test_pty_link PRIVATE HIL_RIG_EXE="$<TARGET_FILE:hil-rig>")
add_dependencies(test_pty_link hil-rig)
target_link_libraries(test_pty_link PRIVATE hil_rig_core hil_test_process GTest::gtest_main)
hil_warnings(test_pty_link)
gtest_discover_tests(test_pty_link DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 60)

# Each rig-side fault kind, bit for bit on a fake link and plain arrays (issue 14).
add_executable(test_fault_injection test_fault_injection.cpp)
target_link_libraries(test_fault_injection PRIVATE hil_rig_core hil_test_fakes GTest::gtest_main)
hil_warnings(test_fault_injection)
gtest_discover_tests(test_fault_injection DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 60)

# Scenario files, criteria and verdicts (issue 14).
add_executable(test_scenario test_scenario.cpp)
target_link_libraries(test_scenario PRIVATE hil_rig_core GTest::gtest_main)
hil_warnings(test_scenario)
gtest_discover_tests(test_scenario DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 60)
