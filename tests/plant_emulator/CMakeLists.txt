# tests for plant_emulator
add_executable(test_plant_emulator
  all_plants_test.cpp
  allocation_counter.cpp
  cart_pendulum_test.cpp
  h_bridge_test.cpp
  parts_test.cpp
  plant_ports_test.cpp
  port_table_doc_test.cpp
  registry_test.cpp
  quadrature_encoder_test.cpp
  rwp_backlash_test.cpp
  rwp_config_test.cpp
  rwp_conservation_test.cpp
  disturbance_test.cpp
  parameter_change_test.cpp
  rwp_integration_test.cpp
  rwp_interface_test.cpp
  rwp_linearisation_test.cpp
  rwp_realtime_test.cpp
  snapshot_test.cpp
  two_wheeled_robot_test.cpp
  two_wheeled_robot_yaw_test.cpp
)
target_link_libraries(test_plant_emulator PRIVATE hil_plant hil_plant_registry GTest::gtest GTest::gtest_main)
# Presets and docs are read from the source tree.
target_compile_definitions(test_plant_emulator PRIVATE HIL_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../..")
hil_warnings(test_plant_emulator)
gtest_discover_tests(test_plant_emulator)
