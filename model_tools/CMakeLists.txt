# model_tools: offline tools over the plants (linearise, discretise, LQR, transfer functions,
# closed-loop simulation with the firmware controllers, ARX/ARMAX identification) and the hil-model
# executable.
add_library(hil_model
  src/c2d.cpp
  src/closed_loop_sim.cpp
  src/dlqr.cpp
  src/linearize.cpp
  src/response.cpp
  src/state_space.cpp
  src/transfer_function.cpp
  src/io_data.cpp
  src/polynomial_model.cpp
  src/arx.cpp
  src/armax.cpp
  src/model_criteria.cpp
  src/identification.cpp
)
target_include_directories(hil_model PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(hil_model PUBLIC hil_plant hil_plant_registry hil_fw_core hil_rt_config
  Eigen3::Eigen)
hil_warnings(hil_model)

add_executable(hil-model
  src/hil_model_main.cpp
  src/cli_common.cpp
  src/response_command.cpp
  src/identify_command.cpp
)
target_link_libraries(hil-model PRIVATE hil_model CLI11::CLI11 nlohmann_json::nlohmann_json fmt::fmt)
hil_warnings(hil-model)

# Identification cost beside a bare QR solve (docs/identification.md).
find_package(benchmark REQUIRED)
add_executable(hil-identify-bench bench/identify_bench.cpp)
target_link_libraries(hil-identify-bench PRIVATE hil_model benchmark::benchmark)
hil_warnings(hil-identify-bench)
