# Environment tests: dynamics against environments.md, MuJoCo reference trajectories, wrappers,
# the external-env bridge (a standard-library Python child), datasets and CSV errors.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
# Resolve launcher shims (pyenv and the like take seconds to start) to the real interpreter.
execute_process(COMMAND ${Python3_EXECUTABLE} -c "import sys; print(sys.executable)"
  OUTPUT_VARIABLE safepilco_python OUTPUT_STRIP_TRAILING_WHITESPACE)
if(NOT safepilco_python)
  set(safepilco_python ${Python3_EXECUTABLE})
endif()

function(safepilco_envs_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE safepilco::envs GTest::gtest_main safepilco::warnings)
  target_compile_definitions(${name} PRIVATE
    SAFEPILCO_ENVS_TEST_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
    SAFEPILCO_PYTHON="${safepilco_python}")
  gtest_discover_tests(${name} TEST_PREFIX "envs." DISCOVERY_TIMEOUT 60)
endfunction()

safepilco_envs_test(envs_classic_test classic_test.cc random_test.cc)
safepilco_envs_test(envs_mujoco_test mujoco_test.cc)
safepilco_envs_test(envs_wrappers_test wrappers_test.cc episode_driver_test.cc registry_test.cc)
safepilco_envs_test(envs_data_test dataset_test.cc csv_test.cc input_file_test.cc)
safepilco_envs_test(envs_external_test external_env_test.cc)
