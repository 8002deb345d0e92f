# dut_link: the DUT wire protocol v2 in two libraries.
#   hil_codec: the pure codec (frames, COBS, CRC-16, serial frame codec, CAN id/payload mapping,
#              declared ports). No Linux header, no heap, no exceptions: builds for a microcontroller.
#   hil_link:  the transports (serial port, framed link, SocketCAN link, CAN log, bus load).
set(HIL_CODEC_SOURCES
  ${CMAKE_CURRENT_SOURCE_DIR}/codec/src/can_codec.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/codec/src/cobs.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/codec/src/frame_codec.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/codec/src/frames.cpp
)

add_library(hil_codec ${HIL_CODEC_SOURCES})
target_include_directories(hil_codec PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/codec/include)
# Private: users of the codec (the rig, hil-fw) keep exceptions and RTTI.
target_compile_options(hil_codec PRIVATE -fno-exceptions -fno-rtti)
hil_warnings(hil_codec)
# The same sources with the flags of a freestanding build; tests/dut_link checks their symbols.
add_library(hil_codec_freestanding OBJECT ${HIL_CODEC_SOURCES})
target_include_directories(hil_codec_freestanding PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/codec/include)
target_compile_options(hil_codec_freestanding PRIVATE
  -ffreestanding -fno-exceptions -fno-rtti -fno-threadsafe-statics -fno-asynchronous-unwind-tables)
hil_warnings(hil_codec_freestanding)

add_library(hil_link
  transport/src/can_bus_load.cpp
  transport/src/can_frame_log.cpp
  transport/src/can_link.cpp
  transport/src/framed_link.cpp
  transport/src/make_link.cpp
  transport/src/serial_port.cpp
)
target_include_directories(hil_link PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/transport/include)
# hil_rt: the SPSC queue of the CAN log (header-only) and the writer thread.
target_link_libraries(hil_link PUBLIC hil_codec hil_rt)
hil_warnings(hil_link)
