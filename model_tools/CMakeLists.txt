# model_tools: offline tools over the plants (linearise, discretise, LQR, transfer functions,
# closed-loop simulation with the firmware controllers) and the hil-model executable.
add_library(hil_model
  src/c2d.cpp
  src/closed_loop_sim.cpp
  src/dlqr.cpp
  src/linearize.cpp
  src/state_space.cpp
  src/transfer_function.cpp
)
target_include_directories(hil_model PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(hil_model PUBLIC hil_plant hil_plant_registry hil_fw_core Eigen3::Eigen)
hil_warnings(hil_model)

add_executable(hil-model
  src/hil_model_main.cpp
  src/cli_common.cpp
)
target_link_libraries(hil-model PRIVATE hil_model CLI11::CLI11 nlohmann_json::nlohmann_json fmt::fmt)
hil_warnings(hil-model)
