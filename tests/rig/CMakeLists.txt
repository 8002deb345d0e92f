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

target_link_libraries(hil_rig_core PUBLIC hil_rt hil_plant hil_plant_registry hil_link hil_monitor
  nlohmann_json::nlohmann_json spdlog::spdlog fmt::fmt CLI11::CLI11)
