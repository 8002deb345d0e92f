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
target_link_libraries(replay_dut PRIVATE hil_rig_core hil_link hil_plant_registry hil_rt)
hil_warnings(replay_dut)

# The Cortex-M images (firmware/mcu, issue 16): the replay of the core on both builds, the images
# in the loop under qemu (real processes: hil-rig, hil-mcu, qemu-system-arm), and the budget
# check failing over a budget. Serial: each closed-loop run is real time on a 2-core machine.
add_test(NAME Mcu.ReplayGivesHilFwsActuatorsBitForBit
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_mcu_replay.sh
                 $<TARGET_FILE_DIR:hil-rig> ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR}/test-artifacts)
foreach(case rwp_lqr_5deg rwp_swing_up cart robot_paper_falls rwp_m4f link_faults rig_silent)
  add_test(NAME Mcu.InTheLoop.${case}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_mcu_in_the_loop.sh
                   $<TARGET_FILE_DIR:hil-rig> ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR}/test-artifacts
                   ${case})
  set_tests_properties(Mcu.InTheLoop.${case} PROPERTIES TIMEOUT 180 RUN_SERIAL TRUE
                       LABELS "process;qemu")
endforeach()
set_tests_properties(Mcu.ReplayGivesHilFwsActuatorsBitForBit PROPERTIES TIMEOUT 300
                     RUN_SERIAL TRUE LABELS "process;qemu")
find_package(Python3 REQUIRED COMPONENTS Interpreter)
set(budget_args --elf ${CMAKE_BINARY_DIR}/share/hil-rig/mcu/lm3s6965evb/rwp_lqr.elf
  --map ${CMAKE_BINARY_DIR}/share/hil-rig/mcu/lm3s6965evb/rwp_lqr.map
  --callgraph-dir ${CMAKE_BINARY_DIR}/firmware/mcu_build/CMakeFiles --ram 16384 --stack 4096)
add_test(NAME Mcu.ImageBudgetPassesAtItsBudget
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_SOURCE_DIR}/firmware/mcu/tools/image_budget.py
                 ${budget_args} --flash 65536 --report ${CMAKE_CURRENT_BINARY_DIR}/budget-ok.txt)
add_test(NAME Mcu.ImageBudgetFailsOverAFlashBudget
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_SOURCE_DIR}/firmware/mcu/tools/image_budget.py
                 ${budget_args} --flash 8192 --report ${CMAKE_CURRENT_BINARY_DIR}/budget-over.txt)
set_tests_properties(Mcu.ImageBudgetFailsOverAFlashBudget PROPERTIES
                     PASS_REGULAR_EXPRESSION "ERROR: flash [0-9]+ bytes over the budget of 8192")
