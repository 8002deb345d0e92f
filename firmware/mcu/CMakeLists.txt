# The Cortex-M4F images for qemu-system-arm's mps2-an386 board, cross-built with
# cmake/arm-none-eabi.cmake. The host build runs this as an external project (firmware/
# CMakeLists.txt) after generating each image's configuration header; HIL_MCU_CONFIG_DIR names
# the folder with one sub-folder per image.
cmake_minimum_required(VERSION 3.25)
project(hil_mcu LANGUAGES C CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE MinSizeRel)
endif()
include(${CMAKE_CURRENT_SOURCE_DIR}/images.cmake)
set(HIL_MCU_CONFIG_DIR "" CACHE PATH "folder of the generated per-image configuration headers")
set(HIL_MCU_OUTPUT_DIR "${CMAKE_BINARY_DIR}/images" CACHE PATH "where the .elf images go")
find_package(Python3 REQUIRED COMPONENTS Interpreter)

set(repo ${CMAKE_CURRENT_SOURCE_DIR}/../..)
add_compile_options(-ffunction-sections -fdata-sections -fno-exceptions
  $<$<COMPILE_LANGUAGE:CXX>:-fno-rtti> $<$<COMPILE_LANGUAGE:CXX>:-fno-threadsafe-statics>
  $<$<COMPILE_LANGUAGE:CXX>:-fno-use-cxa-atexit>
  -fstack-usage -fcallgraph-info=su
  -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion -Wno-psabi -Werror)
add_link_options(-nostartfiles --specs=nano.specs -Wl,--gc-sections -Wl,--no-warn-rwx-segments)
file(GLOB core_sources ${repo}/firmware/core/src/*.cpp)

# One image: the firmware (app/main.cpp) with one image's generated configuration, for a board.
function(add_image board name config_name sensor_trigger)
  set(target ${board}_${name})
  add_executable(${target} app/main.cpp)
  set_target_properties(${target} PROPERTIES OUTPUT_NAME ${name} SUFFIX ".elf"
    RUNTIME_OUTPUT_DIRECTORY ${HIL_MCU_OUTPUT_DIR}/${board})
  target_include_directories(${target} PRIVATE app ${HIL_MCU_CONFIG_DIR}/${config_name})
  target_compile_definitions(${target} PRIVATE HIL_MCU_SENSOR_TRIGGER=${sensor_trigger})
  # --whole-archive: startup.cpp's vector table is referenced by nobody but the hardware.
  target_link_libraries(${target} PRIVATE -Wl,--whole-archive mcu_board_${board}
    -Wl,--no-whole-archive mcu_portable_${board} m)
  set(out ${HIL_MCU_OUTPUT_DIR}/${board}/${name})
  target_link_options(${target} PRIVATE -L${CMAKE_BINARY_DIR}/${board}
    -T${CMAKE_BINARY_DIR}/${board}/sections.ld -Wl,-Map=${out}.map)
  set_property(TARGET ${target} APPEND PROPERTY LINK_DEPENDS
    ${CMAKE_BINARY_DIR}/${board}/sections.ld ${CMAKE_BINARY_DIR}/${board}/memory.ld)
  # Prints text/data/bss and the worst static stack; fails over the budget or if malloc linked.
  add_custom_command(TARGET ${target} POST_BUILD
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tools/image_budget.py
      --elf ${out}.elf --map ${out}.map
      --callgraph-dir ${CMAKE_BINARY_DIR}/CMakeFiles/mcu_portable_${board}.dir
        ${CMAKE_BINARY_DIR}/CMakeFiles/mcu_board_${board}.dir
        ${CMAKE_BINARY_DIR}/CMakeFiles/${target}.dir
      --flash ${HIL_MCU_FLASH_BUDGET} --ram ${HIL_MCU_RAM_BUDGET} --stack ${HIL_MCU_STACK_SIZE}
      --report ${out}.budget.txt
    VERBATIM)
endfunction()

# One board: the portable code (codec, controllers, the protocol side) and the board's start-up,
# SysTick and UART compiled with its CPU flags, and every image for it.
function(add_board board)
  cmake_parse_arguments(arg "" "" "CPU_FLAGS;IMAGES" ${ARGN})
  set(cpu_flags ${arg_CPU_FLAGS})
  add_library(mcu_portable_${board} STATIC
    ${repo}/dut_link/codec/src/cobs.cpp ${repo}/dut_link/codec/src/frame_codec.cpp
    ${repo}/dut_link/codec/src/frames.cpp ${core_sources})
  target_include_directories(mcu_portable_${board} PUBLIC ${repo}/dut_link/codec/include
    ${repo}/firmware/core/include ${repo}/rt/include)
  add_library(mcu_board_${board} STATIC board/common/startup.cpp board/common/systick.cpp)
  target_include_directories(mcu_board_${board} PUBLIC board/common board/${board})
  target_link_libraries(mcu_board_${board} PUBLIC mcu_portable_${board})
  foreach(lib mcu_portable_${board} mcu_board_${board})
    target_compile_options(${lib} PUBLIC ${cpu_flags})
    target_link_options(${lib} INTERFACE ${cpu_flags})
  endforeach()
  configure_file(board/${board}/memory.ld.in ${CMAKE_BINARY_DIR}/${board}/memory.ld @ONLY)
  configure_file(board/common/sections.ld.in ${CMAKE_BINARY_DIR}/${board}/sections.ld @ONLY)
  foreach(image IN LISTS arg_IMAGES)
    add_image(${board} ${image} ${image} 0)
    add_image(${board} ${image}_sensor_trigger ${image} 1)
  endforeach()
endfunction()

# The rig's board: every image. The Cortex-M4F board: the RWP LQR image, the port's second target
# (its CMSDK UART is too slow under qemu for the rig's default sensor rate; docs/firmware.md).
add_board(lm3s6965evb CPU_FLAGS -mcpu=cortex-m3 -mthumb -mfloat-abi=soft
  IMAGES ${HIL_MCU_IMAGES})
add_board(mps2_an386 CPU_FLAGS -mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16
  IMAGES rwp_lqr)
