# systemd deployment: unit files, exposure score, sd_notify protocol of hil-rig, rig config files.
find_program(SYSTEMD_ANALYZE systemd-analyze)
if(SYSTEMD_ANALYZE)
  add_test(NAME systemd_units_verify
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/verify_units.sh ${CMAKE_BINARY_DIR})
  # systemd-analyze security's exposure, offline on the installed units (docs/deployment.md).
  add_test(NAME systemd_rig_security_exposure
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/security_exposure.sh ${CMAKE_BINARY_DIR} 1.8 hil-rig@test.service)
  add_test(NAME systemd_monitor_security_exposure
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/security_exposure.sh ${CMAKE_BINARY_DIR} 1.0 hil-monitor@test.service)
  add_test(NAME systemd_soak_security_exposure
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/security_exposure.sh ${CMAKE_BINARY_DIR} 1.8 hil-soak@test.service)
  # cmake --install --prefix other than the configured one is refused before anything is installed.
  add_test(NAME systemd_install_prefix_guard
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install_prefix_guard.sh ${CMAKE_BINARY_DIR})
  set_tests_properties(systemd_units_verify systemd_rig_security_exposure systemd_monitor_security_exposure
                       systemd_soak_security_exposure systemd_install_prefix_guard PROPERTIES TIMEOUT 120)
else()
  message(WARNING "systemd-analyze not found: unit tests skipped (apt-get install systemd)")
endif()

add_executable(test_systemd_notify test_systemd_notify.cpp)
target_link_libraries(test_systemd_notify PRIVATE hil_test_process nlohmann_json::nlohmann_json
                                          GTest::gtest_main)
target_compile_definitions(test_systemd_notify PRIVATE
  HIL_RIG="$<TARGET_FILE:hil-rig>"
  HIL_FW="$<TARGET_FILE:hil-fw>")
add_dependencies(test_systemd_notify hil-rig hil-fw)
hil_warnings(test_systemd_notify)
gtest_discover_tests(test_systemd_notify DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 120 RUN_SERIAL TRUE)
