# hil_soak_core: soak record, analysis, report and runner; hil-soak: the tool (docs/soak.md).
add_library(hil_soak_core
  src/soak_config.cpp
  src/linear_fit.cpp
  src/soak_record.cpp
  src/soak_analysis.cpp
  src/trend_plot.cpp
  src/soak_runner.cpp)
target_include_directories(hil_soak_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(hil_soak_core PUBLIC nlohmann_json::nlohmann_json fmt::fmt
  PRIVATE tomlplusplus::tomlplusplus hil_rt hil_link)  # hil_rt: StopSignals; hil_link: link names, bauds
hil_warnings(hil_soak_core)

add_executable(hil-soak app/hil_soak_main.cpp)
target_link_libraries(hil-soak PRIVATE hil_soak_core CLI11::CLI11 fmt::fmt)
hil_warnings(hil-soak)
# The child-process spawner (issue 12).
target_link_libraries(hil_soak_core PRIVATE hil_rt)
target_link_libraries(hil_soak_core PUBLIC hil_rt_config)  # SoakConfigError = rt::ConfigError
