cmake_minimum_required(VERSION 3.25)
project(hil_rig VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_C_STANDARD 99)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

# HIL_SANITIZE: "" (none), "address" (ASan + UBSan) or "thread" (TSan).
set(HIL_SANITIZE "" CACHE STRING "Sanitizer build: '', 'address' or 'thread'")
if(HIL_SANITIZE STREQUAL "address")
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
elseif(HIL_SANITIZE STREQUAL "thread")
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
elseif(NOT HIL_SANITIZE STREQUAL "")
  message(FATAL_ERROR "HIL_SANITIZE must be '', 'address' or 'thread', got '${HIL_SANITIZE}'")
endif()

# HIL_FUZZ: the libFuzzer harnesses of tests/fuzz instead of the tests (a separate build dir,
# configured with clang by scripts/build-fuzz.sh; the normal build's ctest drives it, see
# docs/testing.md). Every library is instrumented for coverage and built with ASan + UBSan.
option(HIL_FUZZ "build the libFuzzer harnesses (tests/fuzz); needs clang" OFF)
if(HIL_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang" OR HIL_SANITIZE)
    message(FATAL_ERROR "HIL_FUZZ needs CXX=clang++ and no HIL_SANITIZE (it sets its own)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
    -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

list(APPEND CMAKE_MODULE_PATH ${CMAKE_SOURCE_DIR}/cmake)
include(HilWarnings)

find_package(Threads REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(fmt REQUIRED)
find_package(spdlog REQUIRED)
find_package(CycloneDDS 0.10 REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(GTest REQUIRED)

add_subdirectory(rt)
add_subdirectory(plant_emulator)
add_subdirectory(model_tools)
add_subdirectory(dut_link)
add_subdirectory(monitor)
add_subdirectory(firmware)
add_subdirectory(rig)
add_subdirectory(soak)

if(HIL_FUZZ)
  add_subdirectory(tests/fuzz)
else()
  enable_testing()
  add_subdirectory(tests)
endif()

include(HilInstall)
