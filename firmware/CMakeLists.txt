# hil_fw_core: the portable controller and the DUT side of the protocol (what runs on the
# microcontroller); no Linux in it.
add_library(hil_fw_core core/src/rwp_lqr_controller.cpp core/src/cart_pendulum_controller.cpp
  core/src/complementary_filter.cpp core/src/tustin_pid.cpp core/src/robot_balance_controller.cpp
  core/src/robot_lqr_controller.cpp core/src/rwp_swing_up_controller.cpp core/src/firmware_app.cpp)
target_include_directories(hil_fw_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/core/include)
target_link_libraries(hil_fw_core PUBLIC hil_codec)
hil_warnings(hil_fw_core)

# hil-fw: the host build, the core behind a Linux serial-link HAL; the plant registry picks the
# controller and configures it from the plant's preset.
add_executable(hil-fw linux/hil_fw_main.cpp)
target_link_libraries(hil-fw PRIVATE hil_fw_core hil_plant_registry hil_link hil_rt CLI11::CLI11 fmt::fmt)
hil_warnings(hil-fw)

# The Cortex-M images (firmware/mcu, docs/firmware.md): hil-mcu-config writes each image's
# configuration header from the plant registry, then the cross build makes the images into
# <build>/share/hil-rig/mcu, where hil-mcu (the qemu launcher) finds them, as installed.
add_executable(hil-mcu-config mcu/config_gen/hil_mcu_config_main.cpp)
target_link_libraries(hil-mcu-config PRIVATE hil_fw_core hil_plant_registry hil_rt CLI11::CLI11)
hil_warnings(hil-mcu-config)

include(${CMAKE_CURRENT_SOURCE_DIR}/mcu/images.cmake)
set(HIL_MCU_CONFIG_DIR ${CMAKE_BINARY_DIR}/firmware/mcu_config)
set(HIL_MCU_IMAGE_DIR ${CMAKE_BINARY_DIR}/share/hil-rig/mcu)
set(mcu_headers "")
foreach(image IN LISTS HIL_MCU_IMAGES)
  cmake_parse_arguments(img "" "plant;controller" "" ${HIL_MCU_${image}})
  set(header ${HIL_MCU_CONFIG_DIR}/${image}/hil_mcu_image_config.hpp)
  add_custom_command(OUTPUT ${header}
    COMMAND hil-mcu-config --image ${image} --plant ${img_plant} --controller ${img_controller}
      --out ${header}
    DEPENDS hil-mcu-config ${CMAKE_SOURCE_DIR}/config/plants
    COMMENT "hil-mcu-config: ${image}" VERBATIM)
  list(APPEND mcu_headers ${header})
endforeach()
add_custom_target(hil_mcu_config_headers DEPENDS ${mcu_headers})

include(ExternalProject)
file(GLOB_RECURSE mcu_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/mcu/*
  ${CMAKE_CURRENT_SOURCE_DIR}/core/*.?pp ${CMAKE_SOURCE_DIR}/dut_link/codec/*.?pp
  ${CMAKE_SOURCE_DIR}/rt/include/hil/rt/spsc_queue.hpp)
ExternalProject_Add(hil_mcu_images
  SOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/mcu
  BINARY_DIR ${CMAKE_BINARY_DIR}/firmware/mcu_build
  CMAKE_ARGS -DCMAKE_TOOLCHAIN_FILE=${CMAKE_SOURCE_DIR}/cmake/arm-none-eabi.cmake
    -DCMAKE_BUILD_TYPE=MinSizeRel -DHIL_MCU_CONFIG_DIR=${HIL_MCU_CONFIG_DIR}
    -DHIL_MCU_OUTPUT_DIR=${HIL_MCU_IMAGE_DIR}
  BUILD_ALWAYS OFF
  INSTALL_COMMAND ""
  DEPENDS hil_mcu_config_headers
  BUILD_BYPRODUCTS ${HIL_MCU_IMAGE_DIR}/lm3s6965evb/rwp_lqr.elf)
# Rebuild the images when a source of theirs changes (an external project does not track them).
ExternalProject_Add_StepDependencies(hil_mcu_images build ${mcu_sources} ${mcu_headers})

# hil-mcu, the qemu launcher, beside the other programs (hil-rig puts its folder first on a DUT
# command's PATH); cmake/HilInstall.cmake installs it with the images.
configure_file(mcu/hil-mcu ${CMAKE_BINARY_DIR}/bin/hil-mcu COPYONLY)
