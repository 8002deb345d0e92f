# plant_emulator: the simulated plants (reaction-wheel pendulum first) the rig steps at 10 kHz.
add_library(hil_plant
  src/config_text.cpp
  src/h_bridge.cpp
  src/plant_factory.cpp
  src/quadrature_encoder.cpp
  src/reaction_wheel_pendulum.cpp
  src/rwp_config.cpp
  src/rwp_linear_model.cpp
)
add_library(hil::plant ALIAS hil_plant)
target_include_directories(hil_plant PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# Eigen types appear in public headers; TOML parsing is an implementation detail.
target_link_libraries(hil_plant PUBLIC Eigen3::Eigen PRIVATE tomlplusplus::tomlplusplus)
hil_warnings(hil_plant)
