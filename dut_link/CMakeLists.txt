# hil_link: DUT wire protocol v1 (frames, COBS, CRC-16, stream decoder) and the serial transport.
add_library(hil_link
  src/cobs.cpp
  src/frame_codec.cpp
  src/framed_link.cpp
  src/frames.cpp
  src/serial_port.cpp
)
target_include_directories(hil_link PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
hil_warnings(hil_link)
