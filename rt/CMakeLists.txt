# hil_rt: the real-time runtime (periodic loop, thread configuration, lock-free queues, statistics).
add_library(hil_rt src/thread_config.cpp src/periodic_loop.cpp src/cyclic_executor.cpp src/rt_log.cpp
  src/rt_log_drain.cpp src/cyclictest_format.cpp)
# Heap reserve for long runs (issue 7, docs/soak.md).
target_sources(hil_rt PRIVATE src/heap_reserve.cpp)
# The one latency histogram (issue 12).
target_sources(hil_rt PRIVATE src/latency_histogram.cpp)
# SIGINT/SIGTERM handling of every hil process (issue 12).
target_sources(hil_rt PRIVATE src/stop_signals.cpp)
target_include_directories(hil_rt PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(hil_rt PUBLIC Threads::Threads PRIVATE spdlog::spdlog fmt::fmt)
hil_warnings(hil_rt)
# One child-process spawner for every binary and test (issue 12).
target_sources(hil_rt PRIVATE src/child_process.cpp src/proc_stat.cpp)
# Outputs named by options, opened at start-up (issue 15).
target_sources(hil_rt PRIVATE src/output_file.cpp)
# hil_rt_config: one wording for configuration errors and strict TOML readers (issue 12).
add_library(hil_rt_config src/config_error.cpp src/toml_config.cpp src/csv_columns.cpp)
target_include_directories(hil_rt_config PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(hil_rt_config PUBLIC tomlplusplus::tomlplusplus)
hil_warnings(hil_rt_config)
