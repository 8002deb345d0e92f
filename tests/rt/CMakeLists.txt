add_executable(test_rt test_spsc_queue.cpp test_latency_histogram.cpp test_periodic_loop.cpp
  test_rt_log.cpp test_cyclic_executor.cpp test_cyclictest_format.cpp test_stop_signals.cpp
  test_angle.cpp)
target_link_libraries(test_rt PRIVATE hil_rt hil_test_alloc_counter hil_test_fakes GTest::gtest_main)
target_compile_definitions(test_rt PRIVATE HIL_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
hil_warnings(test_rt)
gtest_discover_tests(test_rt DISCOVERY_TIMEOUT 30)
# The child-process spawner (issue 12).
add_executable(test_child_process test_child_process.cpp)
target_link_libraries(test_child_process PRIVATE hil_rt hil_test_process GTest::gtest_main)
hil_warnings(test_child_process)
gtest_discover_tests(test_child_process DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 60 LABELS "process")
# Configuration diagnostics: one wording, strict TOML readers, CLI11 --config errors (issue 12).
add_executable(test_toml_config test_toml_config.cpp)
target_link_libraries(test_toml_config PRIVATE hil_rt_config CLI11::CLI11 GTest::gtest_main)
hil_warnings(test_toml_config)
gtest_discover_tests(test_toml_config DISCOVERY_TIMEOUT 30)
