# libFuzzer harnesses, one per parser of outside input (docs/testing.md, "Fuzzing").
#
# Two roles:
#  - HIL_FUZZ=ON (a clang build dir, build-fuzz, made by scripts/build-fuzz.sh): builds the
#    harnesses with -fsanitize=fuzzer,address,undefined (the libraries are instrumented by the
#    top-level CMakeLists.txt).
#  - the normal gcc build: registers the ctests that drive it. Fuzz.build (a fixture) runs
#    scripts/build-fuzz.sh, then Fuzz.<harness> runs each harness for HIL_FUZZ_SECONDS (default
#    20; CI 60) on top of its seed corpus via scripts/run-fuzzer.sh, which prints the exec count
#    and fails on any crash, sanitizer report or finding.
set(HIL_FUZZ_HARNESSES
  fuzz_stream_decoder
  fuzz_can_codec
  fuzz_candump
  fuzz_toml_rwp
  fuzz_toml_cart
  fuzz_toml_robot
  fuzz_toml_deadline_checks
  fuzz_dds_deadline_checks
  fuzz_toml_soak
  fuzz_toml_rig
  fuzz_toml_scenario
  fuzz_cyclictest
  fuzz_soak_record
  fuzz_monitor_log_line
)

if(HIL_FUZZ)
  add_custom_target(fuzzers)
  foreach(h IN LISTS HIL_FUZZ_HARNESSES)
    add_executable(${h} ${h}.cpp)
    target_link_options(${h} PRIVATE -fsanitize=fuzzer)
    hil_warnings(${h})
    add_dependencies(fuzzers ${h})
  endforeach()
  target_link_libraries(fuzz_stream_decoder PRIVATE hil_codec)
  target_link_libraries(fuzz_can_codec PRIVATE hil_codec)
  target_link_libraries(fuzz_candump PRIVATE hil_link)
  foreach(h fuzz_toml_rwp fuzz_toml_cart fuzz_toml_robot)
    target_link_libraries(${h} PRIVATE hil_plant)
  endforeach()
  target_link_libraries(fuzz_toml_deadline_checks PRIVATE hil_monitor)
  target_link_libraries(fuzz_dds_deadline_checks PRIVATE hil_monitor)
  target_link_libraries(fuzz_toml_soak PRIVATE hil_soak_core)
  target_link_libraries(fuzz_toml_rig PRIVATE hil_rig_core hil_rt_config CLI11::CLI11)
  target_link_libraries(fuzz_toml_scenario PRIVATE hil_rig_core hil_rt_config)
  target_link_libraries(fuzz_cyclictest PRIVATE hil_rt)
  target_link_libraries(fuzz_soak_record PRIVATE hil_soak_core)
  target_link_libraries(fuzz_monitor_log_line PRIVATE hil_soak_core)
  return()
endif()


set(fuzz_dir ${CMAKE_BINARY_DIR}-fuzz)  # build/ -> build-fuzz/
add_test(NAME Fuzz.build COMMAND ${CMAKE_SOURCE_DIR}/scripts/build-fuzz.sh ${fuzz_dir})
set_tests_properties(Fuzz.build PROPERTIES FIXTURES_SETUP fuzz_build TIMEOUT 3600 RUN_SERIAL ON)
foreach(h IN LISTS HIL_FUZZ_HARNESSES)
  add_test(NAME Fuzz.${h}
    COMMAND ${CMAKE_SOURCE_DIR}/scripts/run-fuzzer.sh ${fuzz_dir}/bin/${h} ${CMAKE_CURRENT_SOURCE_DIR})
  # One core each (libFuzzer runs one job): two run side by side under ctest -j2, beside other
  # tests; the timing-sensitive tests are RUN_SERIAL themselves.
  set_tests_properties(Fuzz.${h} PROPERTIES FIXTURES_REQUIRED fuzz_build TIMEOUT 600 LABELS fuzz)
endforeach()
