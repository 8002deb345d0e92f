# Each Cortex-M image's generated configuration against the registry's (one source per image).
include(${CMAKE_SOURCE_DIR}/firmware/mcu/images.cmake)
set(mcu_config_tests "")
foreach(image IN LISTS HIL_MCU_IMAGES)
  cmake_parse_arguments(img "" "plant;controller" "" ${HIL_MCU_${image}})
  set(IMAGE ${image})
  set(PLANT ${img_plant})
  set(CONTROLLER ${img_controller})
  set(HEADER ${CMAKE_BINARY_DIR}/firmware/mcu_config/${image}/hil_mcu_image_config.hpp)
  configure_file(mcu_image_config_test.cpp.in mcu_image_config_${image}_test.cpp @ONLY)
  list(APPEND mcu_config_tests ${CMAKE_CURRENT_BINARY_DIR}/mcu_image_config_${image}_test.cpp)
endforeach()

add_executable(test_firmware test_rwp_lqr_controller.cpp test_controller_interface.cpp
  test_firmware_app.cpp ${mcu_config_tests})
target_link_libraries(test_firmware PRIVATE hil_fw_core hil_plant hil_plant_registry
  GTest::gtest_main)
add_dependencies(test_firmware hil_mcu_config_headers)
hil_warnings(test_firmware)
gtest_discover_tests(test_firmware DISCOVERY_TIMEOUT 30)

# The replay test of the controller core on both builds (hil-fw and the Cortex-M images).
add_executable(replay_dut replay_dut.cpp)
target_link_libraries(replay_dut PRIVATE hil_link hil_plant_registry hil_rt)
hil_warnings(replay_dut)
