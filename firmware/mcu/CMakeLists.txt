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
set(cpu_flags -mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16)
add_compile_options(${cpu_flags} -ffunction-sections -fdata-sections -fno-exceptions
  $<$<COMPILE_LANGUAGE:CXX>:-fno-rtti> $<$<COMPILE_LANGUAGE:CXX>:-fno-threadsafe-statics>
  $<$<COMPILE_LANGUAGE:CXX>:-fno-use-cxa-atexit>
  -fstack-usage -fcallgraph-info=su
  -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion -Wno-psabi -Werror)
add_link_options(${cpu_flags} -nostartfiles --specs=nano.specs -Wl,--gc-sections
  -Wl,--no-warn-rwx-segments)

# The portable code, compiled for the target: the codec, the controllers, the protocol side.
file(GLOB core_sources ${repo}/firmware/core/src/*.cpp)
add_library(mcu_portable STATIC
  ${repo}/dut_link/codec/src/cobs.cpp ${repo}/dut_link/codec/src/frame_codec.cpp
  ${repo}/dut_link/codec/src/frames.cpp ${core_sources})
target_include_directories(mcu_portable PUBLIC ${repo}/dut_link/codec/include
  ${repo}/firmware/core/include ${repo}/rt/include)
# The board: start-up, SysTick, the UART driver.
add_library(mcu_board STATIC board/startup.cpp board/systick.cpp board/cmsdk_uart.cpp)
target_include_directories(mcu_board PUBLIC board)
target_link_libraries(mcu_board PUBLIC mcu_portable)

configure_file(board/mps2_an386.ld.in ${CMAKE_BINARY_DIR}/mps2_an386.ld @ONLY)

function(add_image name config_name sensor_trigger)
  add_executable(${name} app/main.cpp)
  set_target_properties(${name} PROPERTIES SUFFIX ".elf"
    RUNTIME_OUTPUT_DIRECTORY ${HIL_MCU_OUTPUT_DIR})
  target_include_directories(${name} PRIVATE app ${HIL_MCU_CONFIG_DIR}/${config_name})
  target_compile_definitions(${name} PRIVATE HIL_MCU_SENSOR_TRIGGER=${sensor_trigger})
  # --whole-archive: startup.cpp's vector table is referenced by nobody but the hardware.
  target_link_libraries(${name} PRIVATE -Wl,--whole-archive mcu_board -Wl,--no-whole-archive
    mcu_portable m)
  target_link_options(${name} PRIVATE -T${CMAKE_BINARY_DIR}/mps2_an386.ld
    -Wl,-Map=$<TARGET_FILE_DIR:${name}>/${name}.map)
  set_property(TARGET ${name} APPEND PROPERTY LINK_DEPENDS ${CMAKE_BINARY_DIR}/mps2_an386.ld)
  # Prints text/data/bss and the worst static stack; fails over the budget or if malloc linked.
  add_custom_command(TARGET ${name} POST_BUILD
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tools/image_budget.py
      --elf $<TARGET_FILE:${name}> --map $<TARGET_FILE_DIR:${name}>/${name}.map
      --callgraph-dir ${CMAKE_BINARY_DIR}/CMakeFiles/mcu_portable.dir
        ${CMAKE_BINARY_DIR}/CMakeFiles/mcu_board.dir ${CMAKE_BINARY_DIR}/CMakeFiles/${name}.dir
      --flash ${HIL_MCU_FLASH_BUDGET}
      --ram ${HIL_MCU_RAM_BUDGET} --stack ${HIL_MCU_STACK_SIZE}
      --report $<TARGET_FILE_DIR:${name}>/${name}.budget.txt
    VERBATIM)
endfunction()

foreach(image IN LISTS HIL_MCU_IMAGES)
  add_image(${image} ${image} 0)
  add_image(${image}_replay ${image} 1)
endforeach()
