# hil_rig_core: the rig's parts (loop task, DUT process, telemetry pump, report); hil-rig: the process.
add_library(hil_rig_core
  src/rig_event.cpp
  src/event_log.cpp
  src/rig_loop.cpp
  src/fault_timeline.cpp
  src/faulty_link.cpp
  src/criteria.cpp
  src/run_trace.cpp
  src/scenario.cpp
  src/scenario_run.cpp
  src/verdict.cpp
  src/suite_runner.cpp
  src/dut_process.cpp
  src/telemetry_pump.cpp
  src/rig_report.cpp
  src/bench_timing.cpp
  src/bench_timing_cli.cpp
  src/link_selftest.cpp
  src/link_selftest_cli.cpp
  src/can_report.cpp
  src/link_load.cpp
  src/rig_app.cpp
  src/rig_loop_wiring.cpp
  src/rig_options.cpp
  src/pty_link.cpp
  src/pty_hangup.cpp
  src/cycle_counter_task.cpp
  src/systemd_notifier.cpp
  src/markup_escape.cpp
  src/run_report_view.cpp
  src/histogram_json.cpp
  src/svg_plot.cpp
  src/junit_report.cpp
  src/html_report.cpp)
target_include_directories(hil_rig_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(hil_rig_core PUBLIC hil_rt hil_rt_config hil_plant hil_plant_registry hil_link hil_monitor
  nlohmann_json::nlohmann_json spdlog::spdlog fmt::fmt CLI11::CLI11)
# sd_notify (READY / WATCHDOG / STOPPING) for Type=notify units: see docs/deployment.md.
find_package(PkgConfig REQUIRED)
pkg_check_modules(SYSTEMD REQUIRED IMPORTED_TARGET libsystemd)
target_link_libraries(hil_rig_core PRIVATE PkgConfig::SYSTEMD)
hil_warnings(hil_rig_core)

add_executable(hil-rig src/hil_rig_main.cpp)
target_link_libraries(hil-rig PRIVATE hil_rig_core hil_rt_config CLI11::CLI11)
hil_warnings(hil-rig)
