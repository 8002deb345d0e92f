# tests for dut_link (hil_codec, hil_link)
add_executable(test_dut_link
  test_can_bus_load.cpp
  test_can_codec.cpp
  test_can_dbc.cpp
  test_cobs.cpp
  test_crc16.cpp
  test_decoder_property.cpp
  test_frame_codec.cpp
  test_frame_decoder.cpp
  test_framed_link.cpp
  test_serial_port.cpp
)
target_link_libraries(test_dut_link PRIVATE hil_link hil_test_process GTest::gtest_main)
target_compile_definitions(test_dut_link PRIVATE HIL_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
hil_warnings(test_dut_link)
gtest_discover_tests(test_dut_link DISCOVERY_TIMEOUT 30 PROPERTIES LABELS dut_link)

# hil-link-bench: frames/s through encode + decode per frame type.
find_package(benchmark REQUIRED)
add_executable(hil-link-bench bench_frame_codec.cpp)
target_link_libraries(hil-link-bench PRIVATE hil_codec benchmark::benchmark)
hil_warnings(hil-link-bench)
# Smoke run so the bench cannot rot; the figures come from running it by hand.
add_test(NAME hil_link_bench_smoke
         COMMAND hil-link-bench --benchmark_min_time=0.01 --benchmark_filter=EncodeDecode)
set_tests_properties(hil_link_bench_smoke PROPERTIES LABELS dut_link)

# The pure codec builds freestanding: no heap, exceptions or libc I/O in its objects.
add_test(NAME CodecFreestanding.NoHeapNoThrowNoIo
         COMMAND ${CMAKE_COMMAND} -DNM=${CMAKE_NM}
                 "-DOBJECTS=$<TARGET_OBJECTS:hil_codec_freestanding>"
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/check_codec_symbols.cmake)
set_tests_properties(CodecFreestanding.NoHeapNoThrowNoIo PROPERTIES LABELS dut_link)
