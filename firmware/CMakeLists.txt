# hil_fw_core: the portable controller (what runs on the microcontroller); no Linux in it.
add_library(hil_fw_core core/src/rwp_lqr_controller.cpp core/src/cart_pendulum_controller.cpp
  core/src/complementary_filter.cpp core/src/tustin_pid.cpp core/src/robot_balance_controller.cpp
  core/src/robot_lqr_controller.cpp core/src/rwp_swing_up_controller.cpp)
target_include_directories(hil_fw_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/core/include)
hil_warnings(hil_fw_core)

# hil-fw: the host build, the core behind a Linux serial-link HAL; the plant registry picks the
# controller and configures it from the plant's preset.
add_executable(hil-fw linux/hil_fw_main.cpp)
target_link_libraries(hil-fw PRIVATE hil_fw_core hil_plant_registry hil_link hil_rt CLI11::CLI11 fmt::fmt)
hil_warnings(hil-fw)
