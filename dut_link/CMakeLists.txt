# hil_link: DUT wire protocol v1 (frames, COBS, CRC-16, stream decoder) and the serial transport.
add_library(hil_link
  src/can_bus_load.cpp
  src/can_codec.cpp
  src/can_frame_log.cpp
  src/can_link.cpp
  src/cobs.cpp
  src/frame_codec.cpp
  src/framed_link.cpp
  src/frames.cpp
  src/make_link.cpp
  src/serial_port.cpp
)
target_include_directories(hil_link PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# hil_rt: the SPSC queue of the CAN log (header-only) and the writer thread.
target_link_libraries(hil_link PUBLIC hil_rt)
hil_warnings(hil_link)
