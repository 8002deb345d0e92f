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

# visit_frame dispatch: a generic handler or a missing one does not compile (the output must name
# the reason; a complete visitor is the control).
set(HIL_VISIT_PROBE ${CMAKE_CXX_COMPILER} -std=c++20 -fsyntax-only
    -I${PROJECT_SOURCE_DIR}/dut_link/codec/include)
add_test(NAME CodecVisit.CompleteHandlersCompile
         COMMAND ${HIL_VISIT_PROBE} ${CMAKE_CURRENT_SOURCE_DIR}/compile_fail/complete_handlers.cpp)
add_test(NAME CodecVisit.GenericHandlerDoesNotCompile
         COMMAND ${HIL_VISIT_PROBE} ${CMAKE_CURRENT_SOURCE_DIR}/compile_fail/generic_handler.cpp)
set_tests_properties(CodecVisit.GenericHandlerDoesNotCompile PROPERTIES
                     PASS_REGULAR_EXPRESSION "no generic \\(auto\\) handler")
add_test(NAME CodecVisit.MissingHandlerDoesNotCompile
         COMMAND ${HIL_VISIT_PROBE} ${CMAKE_CURRENT_SOURCE_DIR}/compile_fail/missing_handler.cpp)
set_tests_properties(CodecVisit.MissingHandlerDoesNotCompile PROPERTIES
                     PASS_REGULAR_EXPRESSION "invoke_result.*ActuatorFrame")
set_tests_properties(CodecVisit.CompleteHandlersCompile CodecVisit.GenericHandlerDoesNotCompile
                     CodecVisit.MissingHandlerDoesNotCompile PROPERTIES LABELS dut_link)
