# plant_emulator: the simulated plants (reaction-wheel pendulum, Bytronics cart-pendulum,
# two-wheeled robot) and their parts (motor, H-bridge, encoder, IMU, ADC, backlash) the rig steps
# at 10 kHz.
add_library(hil_plant
  src/cart_pendulum.cpp
  src/cart_pendulum_config.cpp
  src/config_schema.cpp
  src/dc_motor.cpp
  src/gaussian_noise.cpp
  src/h_bridge.cpp
  src/mpu6050_imu.cpp
  src/plant_ports.cpp
  src/potentiometer_adc.cpp
  src/quadrature_encoder.cpp
  src/reaction_wheel_pendulum.cpp
  src/rwp_config.cpp
  src/rwp_linear_model.cpp
  src/two_wheeled_robot.cpp
  src/two_wheeled_robot_config.cpp
)
add_library(hil::plant ALIAS hil_plant)
target_include_directories(hil_plant PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# Eigen types appear in public headers; TOML parsing is an implementation detail.
# hil_link only for its header hil/link/ports.hpp (the declared ports).
target_link_libraries(hil_plant PUBLIC Eigen3::Eigen hil_link PRIVATE tomlplusplus::tomlplusplus)
target_link_libraries(hil_plant PUBLIC hil_rt_config)  # ConfigError, TOML readers
hil_warnings(hil_plant)

add_subdirectory(registry)

# hil-plant-bench: one plant step (incl. sensors) per plant, and the same equations hand-written.
find_package(benchmark REQUIRED)
add_executable(hil-plant-bench bench/plant_bench.cpp)
target_link_libraries(hil-plant-bench PRIVATE hil_plant benchmark::benchmark)
hil_warnings(hil-plant-bench)
