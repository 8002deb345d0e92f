# tests for model_tools (library + the hil-model executable)
add_executable(test_model_tools
  c2d_lqr_test.cpp
  robot_discrete_pid_test.cpp
  closed_loop_sim_test.cpp
  hil_model_process_test.cpp
  identification_test.cpp
  linearize_test.cpp
  response_test.cpp
  transfer_function_test.cpp
)
target_link_libraries(test_model_tools PRIVATE hil_model nlohmann_json::nlohmann_json GTest::gtest
  GTest::gtest_main)
target_compile_definitions(test_model_tools PRIVATE
  HIL_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../.."
  HIL_MODEL_EXE="$<TARGET_FILE:hil-model>")
add_dependencies(test_model_tools hil-model)
hil_warnings(test_model_tools)
gtest_discover_tests(test_model_tools)

# The ARX estimate against an independent least squares: Debian's python3-numpy, so Debian's
# python3 (not a python3 earlier on PATH).
add_test(NAME ModelTools.ArxAgainstNumpyLeastSquares
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/arx_against_numpy.py $<TARGET_FILE:hil-model>
          ${CMAKE_CURRENT_BINARY_DIR}/arx_numpy)
