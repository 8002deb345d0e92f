# hil-soak: trend fit, record parsing, analysis and thresholds (unit tests), and a short soak run
# end to end with real processes.
add_executable(test_soak test_linear_fit.cpp test_soak_record.cpp test_soak_analysis.cpp
  test_soak_config.cpp)
target_link_libraries(test_soak PRIVATE hil_soak_core hil_test_process GTest::gtest_main)
target_compile_definitions(test_soak PRIVATE HIL_SOAK_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
  HIL_SOAK_CI_CONFIG="${CMAKE_SOURCE_DIR}/config/soak-ci.toml"
  HIL_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
hil_warnings(test_soak)
gtest_discover_tests(test_soak DISCOVERY_TIMEOUT 30)

add_executable(test_soak_e2e test_soak_e2e.cpp)
target_link_libraries(test_soak_e2e PRIVATE hil_test_process nlohmann_json::nlohmann_json GTest::gtest_main)
target_compile_definitions(test_soak_e2e PRIVATE
  HIL_SOAK="$<TARGET_FILE:hil-soak>"
  HIL_SOAK_SHORT_CONFIG="${CMAKE_CURRENT_SOURCE_DIR}/soak-short.toml"
  HIL_SOAK_LEAK_CONFIG="${CMAKE_CURRENT_SOURCE_DIR}/soak-leak.toml"
  HIL_SOAK_RIG_FAILS_CONFIG="${CMAKE_CURRENT_SOURCE_DIR}/soak-rig-fails.toml"
  HIL_SOAK_RIG_DURATION_CONFIG="${CMAKE_CURRENT_SOURCE_DIR}/soak-rig-duration.toml"
  HIL_SOAK_MONITOR_FAILS_CONFIG="${CMAKE_CURRENT_SOURCE_DIR}/soak-monitor-fails.toml"
  HIL_SOAK_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
add_dependencies(test_soak_e2e hil-soak hil-rig hil-fw hil-monitor)
hil_warnings(test_soak_e2e)
gtest_discover_tests(test_soak_e2e DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 300 RUN_SERIAL TRUE)

# hil-soak over a serial link (a null-modem pair of ptys instead of a USB-UART and a board).
add_test(NAME SoakEndToEnd.OverASerialLink
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_soak_serial.sh
                 $<TARGET_FILE:hil-soak> ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR}/test-artifacts)
set_tests_properties(SoakEndToEnd.OverASerialLink PROPERTIES TIMEOUT 180 RUN_SERIAL TRUE)
