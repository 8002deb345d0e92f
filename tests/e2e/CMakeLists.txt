# End-to-end tests with real processes (rig, firmware, monitor).
add_executable(test_e2e_closed_loop test_closed_loop.cpp test_link_peers.cpp test_loop_thread_syscalls.cpp
  test_bench_timing.cpp test_every_plant.cpp)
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

# hil-monitor end to end: 30 s streams at 1 and 10 kHz, deadline checks against faulty firmware,
# SIGKILL/restart of the monitor, two rigs in network namespaces (needs root, else skipped), a
# SIGKILLed rig reported lost, two rigs with one name refused. About 2.7 min; label "long". RUN_SERIAL: the 10 kHz stream must not compete with parallel tests.
add_executable(test_e2e_monitor test_monitor_e2e.cpp)
target_link_libraries(test_e2e_monitor PRIVATE hil_test_process hil_rt nlohmann_json::nlohmann_json
  GTest::gtest_main)
target_compile_definitions(test_e2e_monitor PRIVATE
  HIL_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  HIL_RIG="$<TARGET_FILE:hil-rig>"
  HIL_FW="$<TARGET_FILE:hil-fw>"
  HIL_MONITOR="$<TARGET_FILE:hil-monitor>")
add_dependencies(test_e2e_monitor hil-rig hil-fw hil-monitor)
hil_warnings(test_e2e_monitor)
gtest_discover_tests(test_e2e_monitor DISCOVERY_TIMEOUT 30
  PROPERTIES TIMEOUT 400 RUN_SERIAL TRUE LABELS "long;e2e;monitor;dds;process")

# Every float option of every binary refuses NaN and +-inf naming the option; no program waits
# forever for a missing peer; a bad output path stops a program at start-up (issue 15).
add_executable(test_e2e_unattended test_float_options.cpp test_unattended.cpp)
target_link_libraries(test_e2e_unattended PRIVATE hil_test_process nlohmann_json::nlohmann_json
                                          GTest::gtest_main)
target_compile_definitions(test_e2e_unattended PRIVATE
  HIL_BINARY_DIR="${CMAKE_BINARY_DIR}"
  HIL_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  HIL_RIG="$<TARGET_FILE:hil-rig>"
  HIL_FW="$<TARGET_FILE:hil-fw>"
  HIL_MONITOR="$<TARGET_FILE:hil-monitor>"
  HIL_SOAK="$<TARGET_FILE:hil-soak>"
  HIL_MODEL="$<TARGET_FILE:hil-model>")
add_dependencies(test_e2e_unattended hil-rig hil-fw hil-monitor hil-soak hil-model)
hil_warnings(test_e2e_unattended)
gtest_discover_tests(test_e2e_unattended DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 300 LABELS "process")

# The scenario library against the reference firmware in one suite (JUnit validated, pages in
# headless Chromium, a bad file runs nothing), and the mutation matrix (issue 14).
add_test(NAME Scenarios.LibraryPassesAgainstTheReferenceFirmware
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_scenario_library.sh
                 $<TARGET_FILE:hil-rig> ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR}/test-artifacts)
add_test(NAME Scenarios.MutantFirmwaresFailExactlyTheScenariosMeantToCatchThem
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_mutations.sh
                 $<TARGET_FILE:hil-rig> ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR}/test-artifacts)
set_tests_properties(Scenarios.LibraryPassesAgainstTheReferenceFirmware
                     Scenarios.MutantFirmwaresFailExactlyTheScenariosMeantToCatchThem
                     PROPERTIES TIMEOUT 1500 RUN_SERIAL TRUE)

# Seed 001's identification experiment on the rig, identified and compared with the true
# linearisation (issue 17; scripts/identify-seed001.sh).
add_test(NAME Identification.Seed001ExperimentOnTheRigFindsTheTruePoles
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_seed001_identification.sh
                 $<TARGET_FILE_DIR:hil-rig> ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR}/test-artifacts)
set_tests_properties(Identification.Seed001ExperimentOnTheRigFindsTheTruePoles
                     PROPERTIES TIMEOUT 300 RUN_SERIAL TRUE)

# hil-rig selftest against a loopback plug on a pty: echo, a corrupting plug, no plug, bad options.
add_test(NAME Selftest.LoopbackPlugOnAPty
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_selftest.sh
                 $<TARGET_FILE:hil-rig> ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR}/test-artifacts)
set_tests_properties(Selftest.LoopbackPlugOnAPty PROPERTIES TIMEOUT 120 LABELS "process")
