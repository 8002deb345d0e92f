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

# link_down with hang_up: a real pty hang-up and the DUT's return (needs CAP_SYS_ADMIN: root).
add_executable(test_pty_hangup test_pty_hangup.cpp)
target_link_libraries(test_pty_hangup PRIVATE hil_rig_core GTest::gtest_main)
hil_warnings(test_pty_hangup)
gtest_discover_tests(test_pty_hangup DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 60)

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

# The report renderers (issue 14): JUnit XML, the HTML pages and their SVG plots.
add_library(hil_test_run_reports STATIC example_run_reports.cpp)
target_link_libraries(hil_test_run_reports PUBLIC hil_rig_core)
hil_warnings(hil_test_run_reports)

add_executable(test_run_report test_run_report.cpp)
target_link_libraries(test_run_report PRIVATE hil_test_run_reports GTest::gtest_main)
hil_warnings(test_run_report)
gtest_discover_tests(test_run_report DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 60)

# The example report as files, for the checks that need them.
add_executable(write_example_report write_example_report.cpp)
target_link_libraries(write_example_report PRIVATE hil_test_run_reports)
hil_warnings(write_example_report)

# The JUnit file against the vendored schema (xmllint), and the HTML page in headless Chromium
# (screenshot in build/test-artifacts/run-report.png). Both fail, never skip, without the tools
# (scripts/install-deps.sh installs them).
add_test(NAME RunReport.JunitSchema
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_junit_schema.sh
                 $<TARGET_FILE:write_example_report> ${CMAKE_CURRENT_SOURCE_DIR}/data/junit.xsd
                 ${CMAKE_BINARY_DIR}/test-artifacts)
add_test(NAME RunReport.HeadlessChromium
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_html_render.sh
                 $<TARGET_FILE:write_example_report> ${CMAKE_BINARY_DIR}/test-artifacts)
set_tests_properties(RunReport.JunitSchema PROPERTIES TIMEOUT 60)
set_tests_properties(RunReport.HeadlessChromium PROPERTIES TIMEOUT 300)

add_executable(test_run_trace test_run_trace.cpp)
target_link_libraries(test_run_trace PRIVATE hil_rig_core hil_test_fakes GTest::gtest_main)
hil_warnings(test_run_trace)
gtest_discover_tests(test_run_trace DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 60)
