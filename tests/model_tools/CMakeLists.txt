# tests for model_tools (library + the hil-model executable)
add_executable(test_model_tools
  c2d_lqr_test.cpp
  robot_discrete_pid_test.cpp
  closed_loop_sim_test.cpp
  hil_model_process_test.cpp
  linearize_test.cpp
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
