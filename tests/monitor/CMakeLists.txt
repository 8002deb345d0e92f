# tests for monitor

# Unit tests, no DDS.
add_executable(test_monitor
  test_csv_recorder.cpp
  test_deadline_checks.cpp
  test_port_table.cpp
  test_rig_directory.cpp
  test_sequence_tracker.cpp
  test_telemetry_monitor.cpp
)
target_compile_definitions(test_monitor PRIVATE HIL_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
target_link_libraries(test_monitor PRIVATE hil_monitor hil_test_alloc_counter GTest::gtest_main
  hil_plant_registry)  # test_port_table: the registry plants' tables
hil_warnings(test_monitor)
gtest_discover_tests(test_monitor DISCOVERY_TIMEOUT 30 PROPERTIES LABELS monitor)

# ctest's working directory is the build directory: every path is passed in absolute.
set(HIL_DDS_LOOPBACK_CONFIG ${CMAKE_SOURCE_DIR}/config/dds-loopback.xml)

# In-process DDS (publisher and subscriber in one process) and the config helper.
add_executable(test_monitor_dds test_dds_config.cpp test_rig_topics_roundtrip.cpp
  test_telemetry_roundtrip.cpp)
target_compile_definitions(test_monitor_dds PRIVATE
  HIL_DDS_LOOPBACK_CONFIG="${HIL_DDS_LOOPBACK_CONFIG}")
target_link_libraries(test_monitor_dds PRIVATE hil_monitor GTest::gtest_main)
hil_warnings(test_monitor_dds)
gtest_discover_tests(test_monitor_dds DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 60 LABELS "monitor;dds")

# Test tool: publishes N samples at a fixed rate (used by test_monitor_process).
add_executable(hil-telemetry-burst hil_telemetry_burst.cpp)
target_link_libraries(hil-telemetry-burst PRIVATE hil_monitor CLI11::CLI11 fmt::fmt)
hil_warnings(hil-telemetry-burst)

# hil-monitor as a process: errors, exit codes, signals.
add_executable(test_monitor_process test_monitor_process.cpp)
target_compile_definitions(test_monitor_process PRIVATE
  HIL_MONITOR_EXE="$<TARGET_FILE:hil-monitor>"
  HIL_DDS_LOOPBACK_CONFIG="${HIL_DDS_LOOPBACK_CONFIG}")
add_dependencies(test_monitor_process hil-monitor)
target_link_libraries(test_monitor_process PRIVATE
  hil_test_process nlohmann_json::nlohmann_json fmt::fmt GTest::gtest_main)
hil_warnings(test_monitor_process)
gtest_discover_tests(test_monitor_process DISCOVERY_TIMEOUT 30
  PROPERTIES TIMEOUT 60 LABELS "monitor;dds;process")

# hil-monitor + hil-telemetry-burst: no sample lost at 1 kHz and 10 kHz. RUN_SERIAL: on a 2-core
# machine parallel tests can starve the 10 kHz stream for longer than the DDS histories cover.
add_executable(test_monitor_burst test_monitor_burst.cpp)
target_compile_definitions(test_monitor_burst PRIVATE
  HIL_MONITOR_EXE="$<TARGET_FILE:hil-monitor>"
  HIL_TELEMETRY_BURST_EXE="$<TARGET_FILE:hil-telemetry-burst>"
  HIL_DDS_LOOPBACK_CONFIG="${HIL_DDS_LOOPBACK_CONFIG}")
add_dependencies(test_monitor_burst hil-monitor hil-telemetry-burst)
target_link_libraries(test_monitor_burst PRIVATE
  hil_test_process nlohmann_json::nlohmann_json fmt::fmt GTest::gtest_main)
hil_warnings(test_monitor_burst)
gtest_discover_tests(test_monitor_burst DISCOVERY_TIMEOUT 30
  PROPERTIES TIMEOUT 120 RUN_SERIAL TRUE LABELS "monitor;dds;process")

# What a held telemetry sample costs the writer's heap (hil-rig's --heap-reserve-mib default).
add_executable(test_writer_history_memory test_writer_history_memory.cpp)
target_compile_definitions(test_writer_history_memory PRIVATE
  HIL_MONITOR_EXE="$<TARGET_FILE:hil-monitor>"
  HIL_DDS_LOOPBACK_CONFIG="${HIL_DDS_LOOPBACK_CONFIG}")
add_dependencies(test_writer_history_memory hil-monitor)
target_link_libraries(test_writer_history_memory PRIVATE hil_monitor hil_test_process fmt::fmt
  GTest::gtest_main)
hil_warnings(test_writer_history_memory)
gtest_discover_tests(test_writer_history_memory DISCOVERY_TIMEOUT 30
  PROPERTIES TIMEOUT 90 LABELS "monitor;dds;process")
