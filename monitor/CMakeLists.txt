# monitor: DDS telemetry path (library hil_monitor, executable hil-monitor).

# idlc's C generator only (no cyclonedds-cxx on Debian): telemetry.c is C99 and is compiled as C.
# idlc_generate makes an INTERFACE library whose sources land in the target linking it; linking it
# PRIVATE to the static hil_monitor keeps the generated code (and telemetry.h) inside hil_monitor.
idlc_generate(TARGET hil_telemetry_idl FILES ${CMAKE_CURRENT_SOURCE_DIR}/idl/telemetry.idl
                                           ${CMAKE_CURRENT_SOURCE_DIR}/idl/rig_topics.idl)

add_library(hil_monitor STATIC
  src/csv_recorder.cpp
  src/dds_config.cpp
  src/deadline_checks.cpp
  src/deadline_checks_config.cpp
  src/live_view.cpp
  src/port_table.cpp
  src/rig_directory.cpp
  src/rig_topics_codec.cpp
  src/rig_topics_reader.cpp
  src/rig_topics_writer.cpp
  src/rig_statistics.cpp
  src/sequence_tracker.cpp
  src/telemetry_codec.cpp
  src/telemetry_dds.cpp
  src/telemetry_monitor.cpp
  src/telemetry_publisher.cpp
  src/telemetry_subscriber.cpp
)
target_include_directories(hil_monitor PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                       PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(hil_monitor
  PUBLIC nlohmann_json::nlohmann_json hil_rt  # hil_rt: the latency histogram
         hil_codec  # hil/link/ports.hpp: the port tables (port_table.hpp)
  PRIVATE hil_telemetry_idl CycloneDDS::ddsc fmt::fmt tomlplusplus::tomlplusplus)
target_link_libraries(hil_monitor PRIVATE hil_rt_config)  # checks config errors (issue 12)
hil_warnings(hil_monitor)

add_executable(hil-monitor app/hil_monitor_main.cpp)
target_link_libraries(hil-monitor PRIVATE hil_monitor hil_rt CLI11::CLI11 fmt::fmt)
hil_warnings(hil-monitor)
