add_executable(test_rt test_spsc_queue.cpp test_latency_histogram.cpp test_periodic_loop.cpp
  test_rt_log.cpp test_cyclic_executor.cpp test_cyclictest_format.cpp test_stop_signals.cpp)
target_link_libraries(test_rt PRIVATE hil_rt hil_test_alloc_counter GTest::gtest_main)
target_compile_definitions(test_rt PRIVATE HIL_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
hil_warnings(test_rt)
gtest_discover_tests(test_rt DISCOVERY_TIMEOUT 30)
